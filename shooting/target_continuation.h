#ifndef LT3B_SHOOTING_TARGET_CONTINUATION_H_
#define LT3B_SHOOTING_TARGET_CONTINUATION_H_

// Continuation on the target state (METHOD.md §5: more robust than continuation on thrust): from
// the end point of the guess's own extremal to the real target. The targets run along a straight
// line in the ECRF polar state, with the angle unwrapped, so that the intermediate targets keep
// the revolution count instead of cutting through the Earth as a Cartesian line between two far
// points could:
//   target(s) = P(q_0 + s (q_1 - q_0)),  s in [0, 1],
// P the polar-to-synodic map (cr3bp/state.h), q_0 the guess's end point and q_1 the target in
// polar form. The curve of the shooting residuals in (z, tf, s) is followed by the one
// pseudo-arclength continuation (shooting/arclength.h), through turning points of s, with
// dF/ds = -[dP/dq (q_1 - q_0); 0] (the residuals are y(tf) - target).

#include <optional>
#include <string>
#include <string_view>

#include "indirect/min_time_system.h"
#include "shooting/arclength.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

struct ContinuationOptions {
  // The curve in w = [z, tf, s] (z the unit costate), from s = 0 (the guess's own end point,
  // solved there first by Ceres) to s = 1 (the real target); p_target, direction and p_min are
  // set by SolveByTargetContinuation. max_wall_s guards the whole continuation: from a wild guess
  // the curve can wander for minutes.
  ArclengthOptions arclength = [] {
    ArclengthOptions o;
    o.initial_step = 0.05;
    o.max_step = 0.25;
    o.max_points = 200;
    o.max_wall_s = 600.0;
    return o;
  }();
  // The solve at s = 0 is accepted when its re-integration meets its own end point within this
  // (LU and VU): it only puts the start on the curve, where the arclength corrector then holds
  // the residuals to arclength.tolerance. (At the final solve's 1e-9 it fails on integration
  // noise alone: the 10 N N_rev 3 guide ends at 1.0e-9 LU / 2.3e-9 VU.)
  double start_tolerance = 1e-7;
  // The solve at the real target from the curve's end, tightened as a direct solve is (on 5 N it
  // ends at ~1.2e-9 VU at the solve's 1e-13 and converges at 1e-14).
  Tightening tightening;

  bool IsValid(std::string* error) const;
};

enum class ContinuationTermination {
  kNotRun,                 // SolveByTargetContinuation was not called
  kReachedTarget,          // the final solve at the real target converged
  kInvalidOptions,         // ContinuationOptions::IsValid failed
  kGuessDoesNotPropagate,  // the guess's extremal does not reach tf
  kStartNotSolved,         // the solve at the guess's own end point did not converge
  kTimedOut,               // max_wall_s was spent before the curve started
  kCurveStopped,           // the curve ended before s = 1 (curve.termination says why)
  kNotConverged,           // the curve reached s = 1; the final solve there did not converge
};
std::string_view ToString(ContinuationTermination termination);

struct ContinuationSummary {
  ContinuationTermination termination = ContinuationTermination::kNotRun;
  double s = 0.0;        // the curve's last homotopy parameter (1 at the target)
  int target_n_rev = 0;  // the revolution count the targets were unwrapped to
  int iterations = 0;    // Ceres iterations of the solves at the two ends
  double wall_s = 0.0;
  std::string message = "SolveByTargetContinuation was not called";
  ArclengthSummary curve;
  ShootingSolver::Summary last;  // of the last solve: at the target, or at the start if it failed

  bool IsSolutionUsable() const { return termination == ContinuationTermination::kReachedTarget; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

// From lambda (multiplier 1) and tf, whose extremal ends at its own point, to problem.target
// reached with n_rev revolutions, or without n_rev with the count nearest that end point's
// unwrapped angle (the line then turns the angle by less than half a revolution). Returns the
// final solve's extremal when the curve reached s = 1 (converged only if
// summary->IsSolutionUsable()), an empty one otherwise; summary says where the curve stopped.
IndirectSolution SolveByTargetContinuation(const ShootingProblem& problem,
                                           const ShootingSolver::Options& options,
                                           const ContinuationOptions& continuation,
                                           const indirect::Costate& lambda,
                                           double tf,
                                           std::optional<int> n_rev,
                                           ContinuationSummary* summary);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_TARGET_CONTINUATION_H_
