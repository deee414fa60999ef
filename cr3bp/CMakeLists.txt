add_library(lt3b_cr3bp STATIC
  case.cc
  case_toml.cc
  dynamics.cc
  events.cc
  file_io.cc
  halo.cc
  integrator.cc
  json_io.cc
  lagrange.cc
  propagation_status.cc
  state.cc
  units.cc
)
target_include_directories(lt3b_cr3bp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lt3b_cr3bp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE lt3b_warnings tomlplusplus::tomlplusplus)
