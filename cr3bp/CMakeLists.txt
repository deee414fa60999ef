lt3b_add_stage(cr3bp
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
# The headers include Eigen, nlohmann/json and Boost.Odeint (integrator.h); toml++ only the sources.
target_link_libraries(lt3b_cr3bp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers
  PRIVATE tomlplusplus::tomlplusplus)
