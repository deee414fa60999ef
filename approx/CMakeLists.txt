add_library(lt3b_approx STATIC
  approx_solver.cc
  dpso.cc
  fourier_law.cc
  optimizer.cc
  polar_propagator.cc
  polish.cc
  search_bounds.cc
  solution_io.cc
)
target_link_libraries(lt3b_approx
  PUBLIC lt3b_cr3bp Ceres::ceres Boost::headers OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE lt3b_warnings)
if(LT3B_WITH_PAGMO)
  target_sources(lt3b_approx PRIVATE pagmo_optimizer.cc)
  target_link_libraries(lt3b_approx PRIVATE Pagmo::pagmo)
  target_compile_definitions(lt3b_approx PRIVATE LT3B_WITH_PAGMO)
endif()
