#ifndef LT3B_SHOOTING_ALTITUDE_CONTINUATION_H_
#define LT3B_SHOOTING_ALTITUDE_CONTINUATION_H_

// The extremal that respects the minimum altitude over the Earth, from the unconstrained one of
// the same family, by continuation on the bound with an active set of touch points
// (indirect/altitude_bound.h; shooting/README.md, "The altitude bound").
//
// The unconstrained extremal's lowest perigee, at altitude h_0 below the bound h_min, is a touch
// with nu = 0 of the bound h_0. The curve of the multi-arc problem (ShootingCostFunction with
// touches) in the unknowns and p, the bound being h(p) = h_0 + p (h_min - h_0), is followed from
// p = 0 to p = 1 by the one pseudo-arclength continuation (shooting/arclength.h). At every
// accepted point the extremal is propagated with its perigees located: when a perigee that is not
// a touch falls below h(p), the point where it meets the bound (the chord's, between the last two
// points) starts a new stretch with that perigee added as a touch with nu = 0; when a touch's nu
// turns negative, the point where it vanishes starts one without it. The last point, at h_min, is
// solved again by ShootingSolver, whose re-integration decides converged.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "shooting/arclength.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

struct AltitudeContinuationOptions {
  // In w = [z, tf, t_1, nu_1, ..., p]; p runs over [0, 1].
  ArclengthOptions arclength = [] {
    ArclengthOptions o;
    o.initial_step = 0.05;
    o.max_step = 0.25;
    o.max_points = 200;
    return o;
  }();
  // Active-set changes before the continuation gives up.
  int max_changes = 20;
  // A perigee is below the bound when under it by more than this, km: the touches' neighbours
  // may graze it within the solve's accuracy.
  double perigee_margin_km = 1e-6;
};

enum class AltitudeContinuationTermination {
  kNotNeeded,       // the unconstrained extremal's perigees are all at or above the bound
  kReachedBound,    // a point at the case's bound; the final solve's status says converged
  kStalled,         // a stretch of the curve ended before the bound (the message says why)
  kInvalidProblem,  // no bound, or an unconstrained extremal that did not converge
  kNotRun,
};
std::string_view ToString(AltitudeContinuationTermination termination);

// One accepted point of the continuation: the bound, tf and the touches (nu with the cost
// multiplier 1).
struct AltitudePathPoint {
  double bound_km = 0.0;
  double tf = 0.0;
  std::vector<Touch> touches;
};

struct AltitudeContinuationSummary {
  AltitudeContinuationTermination termination = AltitudeContinuationTermination::kNotRun;
  std::string message = "SolveWithAltitudeBound was not called";
  double start_bound_km = 0.0;    // h_0, the unconstrained extremal's lowest perigee
  double reached_bound_km = 0.0;  // the last point's bound
  std::vector<AltitudePathPoint> path;
  // "added a touch at t = ..." / "dropped the touch at t = ...", with the bound where it happened.
  std::vector<std::string> changes;
  std::vector<ArclengthSummary> stretches;  // one per active set
  ShootingSolver::Summary final_solve;      // at the case's bound, when reached
  double wall_s = 0.0;

  bool IsSolutionUsable() const {
    return termination == AltitudeContinuationTermination::kNotNeeded ||
           (termination == AltitudeContinuationTermination::kReachedBound &&
            final_solve.status == ShootingStatus::kConverged);
  }
  std::string BriefReport() const;
  // BriefReport's figures one a line, the active-set changes and the accepted points.
  std::string FullReport() const;
};

// The extremal of problem (which must have min_altitude_km) with its active touches, from the
// unconstrained extremal of the same problem (converged, with its re-integration). Returns the
// unconstrained one unchanged when no perigee is below the bound; when the continuation stalls,
// the last point reached, re-integrated against the real bound (converged false). progress, when
// given, receives one line per accepted point and per change of the active set.
IndirectSolution SolveWithAltitudeBound(
    const ShootingProblem& problem,
    const ShootingSolver::Options& options,
    const Tightening& tightening,
    const AltitudeContinuationOptions& continuation,
    const IndirectSolution& unconstrained,
    AltitudeContinuationSummary* summary,
    const std::function<void(const std::string&)>& progress = {});

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_ALTITUDE_CONTINUATION_H_
