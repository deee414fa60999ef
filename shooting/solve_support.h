#ifndef LT3B_SHOOTING_SOLVE_SUPPORT_H_
#define LT3B_SHOOTING_SOLVE_SUPPORT_H_

// Pieces that single and multiple shooting share inside shooting/; not part of the public API.

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>

namespace lt3b::shooting::internal {

inline double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Stops Ceres once |residual| = sqrt(2 cost) <= tolerance: Ceres has no absolute threshold on the
// cost.
class ResidualCallback : public ceres::IterationCallback {
 public:
  explicit ResidualCallback(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return std::sqrt(2.0 * s.cost) <= tolerance_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                 : ceres::SOLVER_CONTINUE;
  }

 private:
  double tolerance_;
};

}  // namespace lt3b::shooting::internal

#endif  // LT3B_SHOOTING_SOLVE_SUPPORT_H_
