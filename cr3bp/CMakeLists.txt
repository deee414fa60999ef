# The built-in cases: cases/*.toml embedded as text (cr3bp/builtin_cases.h). CMake configures
# again when one of them changes.
set(LT3B_BUILTIN_CASES 10N 5N 2N)
set(LT3B_BUILTIN_CASE_ENTRIES "")
foreach(name IN LISTS LT3B_BUILTIN_CASES)
  set(file ${PROJECT_SOURCE_DIR}/cases/${name}.toml)
  file(READ ${file} text)
  string(APPEND LT3B_BUILTIN_CASE_ENTRIES "      {\"${name}\", R\"lt3b_case(${text})lt3b_case\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
list(LENGTH LT3B_BUILTIN_CASES LT3B_BUILTIN_CASE_COUNT)
configure_file(builtin_cases.cc.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_cases.cc @ONLY)

lt3b_add_stage(cr3bp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_cases.cc
  case.cc
  case_toml.cc
  dynamics.cc
  events.cc
  file_io.cc
  halo.cc
  halo_run.cc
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
