#ifndef LT3B_SHOOTING_REVOLUTION_CONTINUATION_H_
#define LT3B_SHOOTING_REVOLUTION_CONTINUATION_H_

// Across revolution counts: from a converged extremal of N revolutions, the target's polar angle
// about the Earth turned by 2 pi p (direction +1) or -2 pi p (direction -1), all its other polar
// components fixed, and p traced from 0 to 1 by pseudo-arclength continuation (shooting/
// arclength.h). At p = 1 the target is the real one again and the extremal has N + 1 (or N - 1)
// revolutions. The curve in (costates, tf, p) turns back in p on the way (a natural-parameter
// continuation stops there); the arclength one passes it.
//
// The rotated target, about the Earth's centre r_E = (-mu, 0, 0) and the z axis, by phi:
//   r(phi) = r_E + R_z(phi) (r_f - r_E),  v(phi) = R_z(phi) v_f,
// so d/dphi [r; v] = [z x (r - r_E); z x v], the column of dF/dp with dphi/dp = +-2 pi.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "shooting/arclength.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"

namespace lt3b::shooting {

struct RevolutionContinuationOptions {
  ArclengthOptions arclength;
  // The solve at the real target from the curve's end, judged by the caller's options and
  // tightened like a direct solve.
  Tightening tightening;
};

enum class RevolutionContinuationTermination {
  kNotRun,        // SolveByRevolutionContinuation was not called
  kConverged,     // the final solve at the real target converged
  kCurveStopped,  // the curve ended before p = 1 (curve.termination says why)
  kNotConverged,  // the curve reached p = 1; the final solve there did not converge
};
std::string_view ToString(RevolutionContinuationTermination termination);

struct RevolutionContinuationSummary {
  RevolutionContinuationTermination termination = RevolutionContinuationTermination::kNotRun;
  int from_n_rev = 0;
  int direction = 0;
  ArclengthSummary curve;
  ShootingSolver::Summary final_solve;  // not run unless the curve reached p = 1

  bool IsSolutionUsable() const {
    return termination == RevolutionContinuationTermination::kConverged;
  }
  std::string BriefReport() const;
  std::string FullReport() const;
};

// The record of one rotation for the extremal's file: method "rotation from N_rev K", the
// status, message and tolerances of the final solve at the real target, its iterations, and the
// wall time of the curve and that solve. The source is the caller's to name.
SolveRecord RotationRecord(const RevolutionContinuationSummary& summary);

// The target rotated by angle phi about the Earth (see above).
cr3bp::Vector6 RotatedAboutEarth(const cr3bp::Vector6& target, double mu, double phi);

// From (lambda, tf), a converged extremal of problem with from_n_rev revolutions, to the extremal
// of from_n_rev + direction revolutions (direction +1 or -1) at the same target. progress sees
// every accepted point of the curve.
IndirectSolution SolveByRevolutionContinuation(
    const ShootingProblem& problem,
    const ShootingSolver::Options& options,
    const RevolutionContinuationOptions& continuation,
    const indirect::Costate& lambda,
    double tf,
    int from_n_rev,
    int direction,
    RevolutionContinuationSummary* summary,
    const std::function<void(const ArclengthPoint&)>& progress = {});

// Two converged extremals of one count are one family when their tf agree to this: both are
// re-integrated to 1e-9, and distinct families of these cases differ by 1e-3 TU or more.
inline constexpr double kSameFamilyTf = 1e-8;

// One extremal per revolution count, and how it was reached.
struct Family {
  int n_rev = 0;  // the extremal's own count (METHOD.md §3.3)
  IndirectSolution solution;
  std::string route;      // "guide direct", "guide target continuation", "rotation from N_rev K"
  int rotated_from = -1;  // K for a rotation, -1 for a guide
  RevolutionContinuationSummary rotation;  // for a rotation
};

struct RotationFill {
  std::vector<Family> families;  // known and the new ones, by count
  std::vector<Family> failed;    // the rotations that did not converge, in the order tried
};

// Reaches every count of [first, last] that known (converged families) lacks by rotations from
// the nearest known count, one revolution at a time, nearest first, as far as the range goes;
// each new family is a start for the next. A rotation that fails is not tried again from the
// same family in the same direction. progress, when given, gets one line per rotation and per
// accepted curve point.
RotationFill FillByRotation(const ShootingProblem& problem,
                            const ShootingSolver::Options& options,
                            const RevolutionContinuationOptions& continuation,
                            std::vector<Family> known,
                            int first,
                            int last,
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_REVOLUTION_CONTINUATION_H_
