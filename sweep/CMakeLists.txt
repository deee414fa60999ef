add_library(lt3b_sweep STATIC
  collect.cc
  plan.cc
  runner.cc
)
target_link_libraries(lt3b_sweep
  PUBLIC lt3b_validation nlohmann_json::nlohmann_json
  PRIVATE lt3b_warnings tomlplusplus::tomlplusplus)
