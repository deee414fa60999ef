lt3b_add_stage(validation
  compare.cc
  ephemeris_transfer.cc
  families.cc
  fuel_report.cc
  fuel_run.cc
  ladder.cc
  oem_export.cc
  plot.cc
  report_io.cc
  scan.cc
)
target_link_libraries(lt3b_validation
  PUBLIC lt3b_shooting lt3b_approx lt3b_ephemeris nlohmann_json::nlohmann_json)
