lt3b_add_stage(sweep
  collect.cc
  plan.cc
  runner.cc
)
# toml++ reads the plan files in the sources only.
target_link_libraries(lt3b_sweep
  PUBLIC lt3b_validation nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)
