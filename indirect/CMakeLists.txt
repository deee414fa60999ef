add_library(lt3b_indirect STATIC
  costate_estimate.cc
  fuel_system.cc
  guess_io.cc
  altitude_bound.cc
  min_time_system.cc
  min_time_variational.cc
)
target_link_libraries(lt3b_indirect
  PUBLIC lt3b_cr3bp Ceres::ceres Boost::headers
  PRIVATE lt3b_warnings)
