lt3b_add_stage(indirect
  costate_estimate.cc
  fuel_system.cc
  guess_io.cc
  altitude_bound.cc
  min_time_system.cc
  min_time_variational.cc
)
# Ceres (Jets, the costate fit) is used by the sources only.
target_link_libraries(lt3b_indirect
  PUBLIC lt3b_cr3bp
  PRIVATE Ceres::ceres)
