#ifndef LT3B_SHOOTING_MULTIPLE_SHOOTING_H_
#define LT3B_SHOOTING_MULTIPLE_SHOOTING_H_

// Multiple shooting of the minimum-time problem (METHOD.md §2) with Ceres, for the long
// multi-revolution transfers where single shooting from a rough guess is fragile
// (shooting/README.md, "Multiple shooting").
//
// [0, tf] is cut into K segments at t_k = k tf / K. Unknowns: the unit costate z at t = 0 (8, as
// ShootingSolver), tf, and the state-costate Y_k (14) at each interior node, its costate in the
// scale of z (the whole extremal scaled by 1 / |[1, lambda]|, so that the cost multiplier is
// z[0]). Residuals: the continuity defects y_k(t_{k+1}) - Y_{k+1} (14 each), r(tf) - rf, v(tf) - vf
// and lm(tf) (7), H(0) and |z|^2 - 1: 14 (K - 1) + 9, as many as unknowns.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "cr3bp/trajectory.h"
#include "indirect/min_time_system.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

// The residuals of one segment and their exact Jacobian. The segment starts at the case's initial
// state with the costate z.tail<7>() (parameters z, tf), or at a node Y_k (parameters Y_k, tf), and
// lasts fraction * tf. It ends at the next node (one more parameter, Y_{k+1}; residuals
// y(end) - Y_{k+1}, 14) or at the target (residuals r - rf, v - vf, lm: 7). The Jacobian: the STM
// from the start, the flow f(y(end)) times fraction for tf (the system is autonomous, so only the
// duration depends on tf), -I for the next node. Evaluate returns false, as Ceres expects of an
// infeasible point, when tf <= 0, |lv| = 0 at the start, the propagation does not reach the end or
// the deadline has passed (the propagation is cut off at it, as ShootingCostFunction's).
class SegmentCostFunction : public ceres::CostFunction {
 public:
  enum class Start { kInitialState, kNode };
  enum class End { kNode, kTarget };

  using Clock = std::chrono::steady_clock;
  SegmentCostFunction(const ShootingProblem& problem,
                      const cr3bp::IntegratorOptions& propagation,
                      Start start,
                      End end,
                      double fraction,
                      Clock::time_point deadline = Clock::time_point::max());

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

 private:
  ShootingProblem problem_;
  indirect::MinTimePropagator propagator_;  // multiplier 0: H is completed by z[0] elsewhere
  Start start_;
  End end_;
  double fraction_;
  Clock::time_point deadline_;
};

// H(0) and |z|^2 - 1 on z alone: H(0) is linear in z with gradient [1, x'(0)] (as in
// ShootingCostFunction) and the norm row is 2 z^T.
class StartConditionsCostFunction : public ceres::SizedCostFunction<2, kUnitCostateSize> {
 public:
  explicit StartConditionsCostFunction(const ShootingProblem& problem);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

 private:
  ShootingProblem problem_;
  indirect::MinTimeSystem system_;  // multiplier 0
};

// The interior nodes Y_1..Y_{K-1} (unit scale) of a first guess: each node's state is the guide's
// at the same fraction of its duration (cubic Hermite between its samples), its costate that of
// the extremal over the previous segment restarted from the previous node's state (from z at
// t = 0). The states stay on the guide, which a rough costate's extremal leaves within a
// revolution; the costates are the extremal's, which the adjoint along the guide is not.
// Returns false when a segment does not propagate or the guide has fewer than 2 samples.
bool InitialNodes(const ShootingProblem& problem,
                  const cr3bp::IntegratorOptions& propagation,
                  const UnitCostate& z,
                  double tf,
                  const cr3bp::Trajectory& guide,
                  int segments,
                  std::vector<indirect::StateCostate>* nodes);

class MultipleShootingSolver {
 public:
  struct Options {
    // K: 1 is single shooting in this formulation.
    int segments = 4;
    // The propagations, tolerances, Ceres trust region, stopping rules, the converged check and
    // max_wall_s, with the same meaning as in single shooting; residual_tolerance applies to the
    // whole residual vector, defects included. The wall-clock guard covers the guess and the
    // multiple-shooting solve (status kTimedOut unless the last point converged, and then no
    // finish); the re-integration has the same allowance again, and a finish is a single-shooting
    // solve with its own, as SolveTighter's solves are.
    ShootingSolver::Options shooting;
    // The normal equations of the block-banded Jacobian, sparse (SuiteSparse, else Eigen's).
    // DENSE_QR is accepted for comparison (shooting/README.md measures both).
    ceres::LinearSolverType linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    // The segments' residual blocks are evaluated in parallel by Ceres.
    int num_threads = 2;
    // A converged multiple-shooting point still carries node defects of order the residual
    // tolerance, which the single re-integration amplifies by the arc's sensitivity; single
    // shooting from that point removes them (shooting/README.md).
    bool finish_with_single_shooting = true;

    bool IsValid(std::string* error) const;
  };

  // The one summary of single and multiple shooting, with its `multiple` details set; its
  // iterations and times include the single-shooting finish.
  using Summary = ShootingSummary;

  MultipleShootingSolver(const ShootingProblem& problem, const Options& options);

  // From lambda (cost multiplier 1), tf_guess and the guide's states (InitialNodes).
  IndirectSolution Solve(const indirect::Costate& lambda,
                         double tf_guess,
                         const cr3bp::Trajectory& guide,
                         Summary* summary) const;
  // From explicit interior nodes in the unit scale of z (segments - 1 of them).
  IndirectSolution Solve(const UnitCostate& z,
                         double tf_guess,
                         const std::vector<indirect::StateCostate>& nodes,
                         Summary* summary) const;

 private:
  ShootingProblem problem_;
  Options options_;
};

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_MULTIPLE_SHOOTING_H_
