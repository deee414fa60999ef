lt3b_add_stage(approx
  approx_solver.cc
  dpso.cc
  fourier_law.cc
  optimizer.cc
  polar_propagator.cc
  polish.cc
  search_bounds.cc
  solution_io.cc
)
# Ceres (Jets, the polish) and OpenMP (the swarm's evaluations) are used by the sources only.
target_link_libraries(lt3b_approx
  PUBLIC lt3b_cr3bp nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres OpenMP::OpenMP_CXX)
if(LT3B_WITH_PAGMO)
  target_sources(lt3b_approx PRIVATE pagmo_optimizer.cc)
  target_link_libraries(lt3b_approx PRIVATE Pagmo::pagmo)
  target_compile_definitions(lt3b_approx PRIVATE LT3B_WITH_PAGMO)
endif()
