#ifndef LT3B_SHOOTING_TARGET_CURVE_H_
#define LT3B_SHOOTING_TARGET_CURVE_H_

// The curve of a homotopy on the target: the 9 shooting residuals (ShootingCostFunction) in
// w = [z, tf, p], z the unit costate, with the target moving with p. The residuals are
// y(tf) - target(p), so the p column of the Jacobian is -[d target / dp; 0 0 0]; the rest is the
// cost function's exact Jacobian. The target line (target_continuation.h) and the rotation
// across revolution counts (revolution_continuation.h) are two such curves.

#include <functional>

#include "cr3bp/integrator.h"
#include "cr3bp/state.h"
#include "shooting/arclength.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

// Index of p in w.
inline constexpr int kTargetCurveParameter = kUnitCostateSize + 1;

// target(p) and its derivative; problem.target is replaced by target(p) at each evaluation.
ArclengthProblem TargetCurve(const ShootingProblem& problem,
                             const cr3bp::IntegratorOptions& propagation,
                             std::function<cr3bp::Vector6(double)> target,
                             std::function<cr3bp::Vector6(double)> target_derivative);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_TARGET_CURVE_H_
