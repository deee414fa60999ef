#include "shooting/touch_set.h"

namespace lt3b::shooting {

int TouchCount(const Eigen::VectorXd& w) {
  return (static_cast<int>(w.size()) - kBoundCurveFirstTouch - 1) / 2;
}

std::vector<Touch> TouchesOf(const Eigen::VectorXd& w) {
  std::vector<Touch> touches;
  for (int k = 0; k < TouchCount(w); ++k) {
    const int at = kBoundCurveFirstTouch + 2 * k;
    touches.push_back({w[at], w[at + 1] / w[0]});
  }
  return touches;
}

Eigen::VectorXd WithoutTouch(const Eigen::VectorXd& w, int k) {
  Eigen::VectorXd out(w.size() - 2);
  const int at = kBoundCurveFirstTouch + 2 * k;
  out << w.head(at), w.tail(w.size() - at - 2);
  return out;
}

Eigen::VectorXd WithTouch(const Eigen::VectorXd& w, double t) {
  int k = 0;
  while (k < TouchCount(w) && w[kBoundCurveFirstTouch + 2 * k] < t) ++k;
  const int at = kBoundCurveFirstTouch + 2 * k;
  Eigen::VectorXd out(w.size() + 2);
  out << w.head(at), t, 0.0, w.tail(w.size() - at);
  return out;
}

std::optional<MultiplierSignChange> FirstNegativeMultiplier(const Eigen::VectorXd& previous,
                                                            const Eigen::VectorXd& current) {
  for (int k = 0; k < TouchCount(current); ++k) {
    const double nu = current[kBoundCurveFirstTouch + 2 * k + 1];
    if (nu < 0.0) {
      const double nu_before = previous[kBoundCurveFirstTouch + 2 * k + 1];
      return MultiplierSignChange{k, nu_before > 0.0 ? nu_before / (nu_before - nu) : 0.0};
    }
  }
  return std::nullopt;
}

}  // namespace lt3b::shooting
