#ifndef LT3B_SHOOTING_SHOOT_PIPELINE_H_
#define LT3B_SHOOTING_SHOOT_PIPELINE_H_

// From a thrust history to a checked extremal: the costate estimate (indirect/), the direct
// solve, and the target continuation when the direct solve fails. `lt3b shoot`, `scan` and
// `verify` all run this one sequence.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cr3bp/trajectory.h"
#include "indirect/costate_estimate.h"
#include "shooting/multiple_shooting.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"
#include "shooting/target_continuation.h"

namespace lt3b::shooting {

struct PipelineOptions {
  indirect::EstimateOptions estimate;
  ShootingSolver::Options solver;
  // The direct solve by multiple shooting over this many segments when > 1 (shooting/README.md:
  // from the approximate guesses it does not converge yet; single shooting does).
  int segments = 1;
  // A direct solve that ends this close to the target (LU, VU, on the re-integration) without
  // meeting it is solved again from its end with the solve's integration 10 times tighter, down to
  // tightest_solve_tolerance, the check 10 times tighter still: over 10 revolutions (5 N) the
  // integrations at 1e-13 and 1e-14 differ by ~1e-9 at the end, the convergence threshold itself.
  double tighten_below = 1e-6;
  double tightest_solve_tolerance = 1e-14;
  bool continuation = true;
  ContinuationOptions continuation_options;
  // Called with one line of text as each stage ends: the progress of a long run.
  std::function<void(const std::string&)> progress;
};

struct PipelineSummary {
  indirect::CostateGuess guess;
  ShootingSolver::Summary direct;  // the direct solve's, or the equivalent of a multiple one
  std::vector<ContinuationSummary> continuations;  // those tried, in order
  SolveRecord record;  // the method that produced the returned solution, totals over all solves
  // The estimate succeeded and some solve produced an extremal to report (converged or not).
  bool has_solution = false;
};

// The extremal from guide.front() to problem.target that follows guide's thrust history; guide
// must be dense and accurate (the accepted steps of an RKF78 propagation) with n_rev
// revolutions. Failure is a status in summary.
IndirectSolution ShootFromThrustHistory(const ShootingProblem& problem,
                                        const cr3bp::Trajectory& guide,
                                        int n_rev,
                                        const PipelineOptions& options,
                                        PipelineSummary* summary);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_SHOOT_PIPELINE_H_
