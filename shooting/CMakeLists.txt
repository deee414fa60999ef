add_library(lt3b_shooting STATIC
  altitude_continuation.cc
  arclength.cc
  fuel_shooting.cc
  multiple_shooting.cc
  revolution_continuation.cc
  shoot_pipeline.cc
  shooting_solver.cc
  solution_io.cc
  target_continuation.cc
  target_curve.cc
  touch_set.cc
)
target_link_libraries(lt3b_shooting
  PUBLIC lt3b_indirect Ceres::ceres
  PRIVATE lt3b_warnings)
