#ifndef LT3B_SHOOTING_TARGET_CONTINUATION_H_
#define LT3B_SHOOTING_TARGET_CONTINUATION_H_

// Continuation on the target state (METHOD.md §5: more robust than continuation on thrust): from
// the end point of the guess's own extremal to the real target, each step shot from the last
// solution. The targets run along a straight line in the ECRF polar state, with the angle
// unwrapped, so that the intermediate targets keep the revolution count instead of cutting
// through the Earth as a Cartesian line between two far points could.

#include <functional>
#include <optional>
#include <string>

#include "indirect/min_time_system.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

struct ContinuationOptions {
  // Step in the homotopy parameter s in [0, 1]: starts here, doubles after a converged solve up
  // to max_step, halves after a failed one; below min_step the continuation gives up.
  double initial_step = 0.05;
  double max_step = 0.25;
  double min_step = 1e-3;
  int max_solves = 100;
  // Each intermediate solve's iteration cap: a step that needs more is better halved.
  int max_iterations_per_solve = 15;
  // An intermediate solve is accepted when its re-integration meets its own target within this
  // (LU and VU): it only seeds the next one. The final solve is judged by the solver's options.
  double intermediate_tolerance = 1e-7;
  // Wall-clock guard over the whole continuation, seconds (> 0, infinite for none); each solve
  // is also held to what remains of it. From a wild guess the steps can keep halving for
  // max_solves solves of minutes each.
  double max_wall_s = 600.0;
  // The caller's cancellation (the Python module's Ctrl-C), asked before each solve: true ends the
  // continuation at the last converged solve. None by default.
  std::function<bool()> interrupt;
  // The last step, to the real target, tightened as a direct solve is (on 5 N it ends at
  // ~1.2e-9 VU at the solve's 1e-13 and converges at 1e-14).
  Tightening tightening;

  bool IsValid(std::string* error) const;
};

struct ContinuationSummary {
  bool reached_target = false;
  double s = 0.0;  // the last homotopy parameter solved (1 at the target)
  int target_n_rev = 0;  // the revolution count the targets were unwrapped to
  int solves = 0;
  int failed_solves = 0;
  int iterations = 0;  // Ceres iterations over all solves
  double wall_s = 0.0;
  std::string message = "SolveByTargetContinuation was not called";
  ShootingSolver::Summary last;  // of the last converged solve (at s)

  std::string BriefReport() const;
};

// From lambda (multiplier 1) and tf, whose extremal ends at its own point, to problem.target
// reached with n_rev revolutions, or without n_rev with the count nearest that end point's
// unwrapped angle (the line then turns the angle by less than half a revolution). The solution is
// the last converged one: at the target only if summary->reached_target.
IndirectSolution SolveByTargetContinuation(const ShootingProblem& problem,
                                           const ShootingSolver::Options& options,
                                           const ContinuationOptions& continuation,
                                           const indirect::Costate& lambda,
                                           double tf,
                                           std::optional<int> n_rev,
                                           ContinuationSummary* summary);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_TARGET_CONTINUATION_H_
