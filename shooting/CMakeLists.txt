lt3b_add_stage(shooting
  altitude_continuation.cc
  arclength.cc
  ephemeris_shooting.cc
  fuel_shooting.cc
  multiple_shooting.cc
  revolution_continuation.cc
  shoot_pipeline.cc
  shooting_solver.cc
  solution_io.cc
  solve_support.cc
  target_continuation.cc
  target_curve.cc
  thrust_continuation.cc
  touch_set.cc
)
# The cost functions in the headers derive from Ceres' (shooting_solver.h, multiple_shooting.h).
target_link_libraries(lt3b_shooting
  PUBLIC lt3b_indirect lt3b_ephemeris Ceres::ceres)
