#ifndef LT3B_SHOOTING_SOLVE_SUPPORT_H_
#define LT3B_SHOOTING_SOLVE_SUPPORT_H_

// Pieces that single and multiple shooting share inside shooting/; not part of the public API.

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <string>

#include "cr3bp/integrator.h"
#include "shooting/shooting_solver.h"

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

// ShootingSolver::Options::max_wall_s from a solve's start: infinite is no deadline.
class WallGuard {
 public:
  using Clock = std::chrono::steady_clock;
  WallGuard(Clock::time_point start, double max_wall_s)
      : start_(start), max_wall_s_(max_wall_s), limited_(std::isfinite(max_wall_s)) {}

  // The deadline of an allowance that starts at from.
  Clock::time_point DeadlineFrom(Clock::time_point from) const {
    if (!limited_) return Clock::time_point::max();
    return from +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_wall_s_));
  }
  Clock::time_point deadline() const { return DeadlineFrom(start_); }
  bool TimedOut() const { return limited_ && Seconds(start_) >= max_wall_s_; }
  // What is left of the allowance, s (infinite for none, 0 once spent).
  double Remaining() const {
    return limited_ ? std::max(0.0, max_wall_s_ - Seconds(start_)) : max_wall_s_;
  }
  std::string Message() const;

 private:
  Clock::time_point start_;
  double max_wall_s_;
  bool limited_;
};

// The propagation options cut off at deadline; false once it has passed, so that an evaluation
// cannot outlast it.
bool WithinDeadline(std::chrono::steady_clock::time_point deadline,
                    cr3bp::IntegratorOptions* options);

// The Ceres options both solvers share: the trust region, the stopping rules and the iteration
// cap of options, the solver time left by guard, silent, and callback (which must outlive the
// solve) stopping at residual_tolerance; DENSE_QR on one thread, which multiple shooting
// changes.
ceres::Solver::Options CeresOptions(const ShootingSolver::Options& options,
                                    const WallGuard& guard,
                                    ResidualCallback* callback);

// Ceres' report and iteration counts into summary, and the time since start as its solve time.
void RecordCeres(const ceres::Solver::Summary& ceres_summary,
                 std::chrono::steady_clock::time_point start,
                 ShootingSummary* summary);

// The exit of a solve that ended at a cost multiplier z0 <= 0, which is no minimum-time extremal:
// true (and summary says so) when it applies.
bool EndsAtBadMultiplier(double z0,
                         const ceres::Solver::Summary& ceres_summary,
                         std::chrono::steady_clock::time_point start,
                         ShootingSummary* summary);

}  // namespace lt3b::shooting::internal

#endif  // LT3B_SHOOTING_SOLVE_SUPPORT_H_
