#ifndef LT3B_SHOOTING_TOUCH_SET_H_
#define LT3B_SHOOTING_TOUCH_SET_H_

// The unknowns of the continuation on the altitude bound (altitude_continuation.h) and the
// changes of its active set:
//   w = [z (8), tf, t_1, nu_1, ..., t_K, nu_K, p],
// z the unit costate, the touches in time order, nu in z's scale (nu / z_0 with the cost
// multiplier 1).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

inline constexpr int kBoundCurveTf = kUnitCostateSize;
inline constexpr int kBoundCurveFirstTouch = kUnitCostateSize + 1;

int TouchCount(const Eigen::VectorXd& w);
std::vector<Touch> TouchesOf(const Eigen::VectorXd& w);  // nu with the cost multiplier 1

// w with the touch k removed, or with a touch (t, nu = 0) inserted in time order.
Eigen::VectorXd WithoutTouch(const Eigen::VectorXd& w, int k);
Eigen::VectorXd WithTouch(const Eigen::VectorXd& w, double t);

// A touch whose multiplier turned negative between two accepted points: the touch is dropped
// at the point of the chord where its nu vanishes, previous + fraction (current - previous).
struct MultiplierSignChange {
  int touch = 0;
  double fraction = 0.0;  // 0 when nu was not positive at previous either
};
// The first touch (in time) whose nu is negative at current; previous and current have the same
// touches.
std::optional<MultiplierSignChange> FirstNegativeMultiplier(const Eigen::VectorXd& previous,
                                                            const Eigen::VectorXd& current);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_TOUCH_SET_H_
