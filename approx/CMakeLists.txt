add_library(lt3b_approx STATIC
  approx_solver.cc
  dpso.cc
  fourier_law.cc
  polar_propagator.cc
  polish.cc
  search_bounds.cc
  solution_io.cc
)
target_link_libraries(lt3b_approx
  PUBLIC lt3b_cr3bp Ceres::ceres Boost::headers OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE lt3b_warnings)
