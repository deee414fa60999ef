#ifndef LT3B_INDIRECT_ALTITUDE_BOUND_H_
#define LT3B_INDIRECT_ALTITUDE_BOUND_H_

// The minimum-altitude bound over the Earth as a state constraint of the minimum-time problem,
// and the interior-point conditions at the points where an extremal touches it
// (indirect/README.md, "Touch points of the altitude bound", derives them).
//
// With d = r - r_E (r_E = [-mu, 0, 0]) and R the bound's radius (Earth radius + h_min, LU):
//   S(x) = |d|^2 - R^2 >= 0,  dS/dt = 2 d.v,  d2S/dt2 = 2 (v.v + d.(g + a alpha)):
// the control first appears in the second derivative, a second-order constraint, met at isolated
// touch points t_k (perigees at R) where
//   S(x(t_k)) = 0,  dS/dt(t_k) = 0,
//   lr(t_k+) = lr(t_k-) + nu_k dS/dr = lr(t_k-) + 2 nu_k d(t_k),  nu_k >= 0,
// with the state, lv, lm and H continuous (H(t_k+) - H(t_k-) = 2 nu_k d.v = nu_k dS/dt = 0). The
// multiplier nu_k is in the costate's scale: with the cost multiplier 1, nu_k = d tf / d(R^2) at
// fixed active set, the time the touch costs per unit of R^2.

#include <Eigen/Core>

#include "indirect/min_time_system.h"

namespace lt3b::indirect {

class AltitudeBound {
 public:
  AltitudeBound(double mu, double radius) : mu_(mu), radius_(radius) {}

  double mu() const { return mu_; }
  double radius() const { return radius_; }  // R, LU

  // d = r - r_E.
  cr3bp::Vector3 FromEarth(const StateCostate& y) const { return {y[0] + mu_, y[1], y[2]}; }

  // The touch conditions in the form the shooting uses, scaled to lengths and speeds so that
  // their tolerance reads as the others' (LU, VU): |d| - R and the radial speed d.v / |d|. They
  // vanish where S and dS/dt do (|d| > 0).
  double Gap(const StateCostate& y) const { return FromEarth(y).norm() - radius_; }
  double RadialSpeed(const StateCostate& y) const;

  // Their gradients with respect to y (14, zero beyond r and v).
  StateCostate GapGradient(const StateCostate& y) const;
  StateCostate RadialSpeedGradient(const StateCostate& y) const;

  // 2 nu d: the jump of lr at a touch with multiplier nu.
  cr3bp::Vector3 Jump(const StateCostate& y, double nu) const { return 2.0 * nu * FromEarth(y); }

  // y(t_k+) from y(t_k-).
  StateCostate Apply(const StateCostate& y, double nu) const;

  // d y(t_k+) / d y(t_k-): the identity with 2 nu I in the (lr, r) block.
  Matrix14 ApplyJacobian(double nu) const;

  // d y(t_k+) / d nu: 2 d in the lr rows.
  StateCostate ApplyNuDerivative(const StateCostate& y) const;

 private:
  double mu_;
  double radius_;
};

}  // namespace lt3b::indirect

#endif  // LT3B_INDIRECT_ALTITUDE_BOUND_H_
