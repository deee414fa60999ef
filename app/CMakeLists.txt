add_executable(lt3b
  main.cc
  approx_command.cc
  ephemeris_command.cc
  export_command.cc
  guess_command.cc
  follow_command.cc
  fuel_command.cc
  halo_command.cc
  ladder_command.cc
  scan_command.cc
  shoot_command.cc
  plot_command.cc
  options.cc
  stages.cc
  sweep_command.cc
  verify_command.cc
  wall_budget.cc
)
target_include_directories(lt3b PRIVATE ${PROJECT_SOURCE_DIR})  # "app/x.h"
target_link_libraries(lt3b PRIVATE lt3b_all lt3b_warnings CLI11::CLI11)
