#ifndef LT3B_INDIRECT_FUEL_SYSTEM_H_
#define LT3B_INDIRECT_FUEL_SYSTEM_H_

// The minimum-fuel Pontryagin system: fixed tf, free final mass, throttle u in [0, 1],
// cost J = (tmax/c) lambda0 ∫ u dt, smoothed by Bertrand-Épenoy's quadratic family
//
//   J_eps = (tmax/c) lambda0 ∫ (u - eps u (1 - u)) dt,        eps in [0, 1].
//
// Same layout as the minimum-time system (indirect/min_time_system.h): y = [r, v, m, lr, lv, lm].
// With alpha = -lv/|lv|, the Hamiltonian is
//
//   H = lr.v + lv.(g + h) + (tmax/c) [ u S + lambda0 eps u (u - 1) ],
//   S = lambda0 - c |lv| / m - lm                                    (the switching function)
//
// so that u minimising H is
//
//   eps > 0:  u = clamp((lambda0 eps - S) / (2 lambda0 eps), 0, 1)
//   eps = 0:  u = 1 where S < 0, u = 0 where S > 0                   (bang-bang)
//
// and the state-costate equations are the minimum-time ones with the thrust scaled by u:
//   r' = v, v' = g + h + (u tmax/m) alpha, m' = -u tmax/c,
//   lr' = -G lv, lv' = -lr - Hv^T lv, lm' = -u tmax |lv| / m^2.
// Along any arc dS/dt = -c (lv . lv') / (|lv| m): the u terms of m' and lm' cancel, so S' is
// continuous across a switch of u (the saltation matrix below has a well-defined denominator).
//
// Why the quadratic family and not the logarithmic barrier: its throttle is a clamp of an affine
// function of S, so the eps-family's u is exactly the bang-bang u outside |S| < eps, the
// min-time extremal is an exact solution at eps = 1 and tf = tf_min (u = 1 wherever S <= -eps,
// which a costate scale makes hold everywhere: METHOD.md §5), and its derivative is elementary.
// The log barrier's u never reaches 0 or 1, so a min-time extremal (u = 1) is never an exact
// member of its family.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cr3bp/dynamics.h"
#include "cr3bp/integrator.h"
#include "cr3bp/propagation_status.h"
#include "cr3bp/units.h"
#include "indirect/min_time_system.h"

namespace lt3b::indirect {

// The Jacobian of the smoothed system with respect to y and eps: [A | df/deps], 14 x 15.
using Matrix14x15 = Eigen::Matrix<double, kStateCostateSize, kStateCostateSize + 1>;

class FuelSystem {
 public:
  // eps >= 0 (0: bang-bang); lambda0 > 0 the cost multiplier (1 in files).
  FuelSystem(const cr3bp::Engine& engine, double mu, double eps, double lambda0 = 1.0)
      : engine_(engine), mu_(mu), eps_(eps), lambda0_(lambda0) {}

  const cr3bp::Engine& engine() const { return engine_; }
  double mu() const { return mu_; }
  double eps() const { return eps_; }
  double lambda0() const { return lambda0_; }

  // S = lambda0 - c |lv| / m - lm.
  template <typename T>
  T Switching(const T* y) const {
    using std::sqrt;
    const T* lv = y + kLv;
    const T lv_norm = sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]);
    return T(lambda0_) - engine_.c * lv_norm / y[6] - y[kLm];
  }
  double SwitchingFunction(const StateCostate& y) const { return Switching(y.data()); }

  // dS/dy (14): S depends on lv, m and lm only.
  StateCostate SwitchingGradient(const StateCostate& y) const;
  // dS/dt along the flow (the same under either throttle).
  double SwitchingRate(const StateCostate& y) const;

  // The throttle that minimises H for the switching value S at smoothing eps (> 0):
  // clamp((lambda0 eps - S) / (2 lambda0 eps), 0, 1).
  template <typename T>
  T SmoothThrottle(const T& s, const T& eps) const {
    const T u = (T(lambda0_) * eps - s) / (2.0 * T(lambda0_) * eps);
    if (u <= T(0.0)) return T(0.0);
    if (u >= T(1.0)) return T(1.0);
    return u;
  }
  // The throttle of this system at y: smoothed for eps > 0, the sign rule for eps = 0 (u = 1
  // for S <= 0).
  double Throttle(const StateCostate& y) const;

  // dy/dt at a given throttle u.
  template <typename T>
  void DerivativeAt(const T* y, const T& u, T* dy) const {
    ThrottledDerivative(y, u, engine_, mu_, dy);
  }
  // dy/dt under the smoothed throttle at smoothing eps (> 0), for Jets in y and eps.
  template <typename T>
  void SmoothDerivative(const T* y, const T& eps, T* dy) const {
    DerivativeAt(y, SmoothThrottle(Switching(y), eps), dy);
  }

  // dy/dt under this system's throttle (Throttle(y)).
  StateCostate Derivative(const StateCostate& y) const;
  // d(dy/dt)/dy at a fixed throttle u (an arc of the bang-bang problem), by Jets.
  Matrix14 JacobianAt(const StateCostate& y, double u) const;
  // [d(dy/dt)/dy | d(dy/dt)/deps] under the smoothed throttle (eps > 0), by Jets.
  Matrix14x15 SmoothJacobian(const StateCostate& y) const;

  // H above at this system's throttle. Constant along an extremal (autonomous).
  double Hamiltonian(const StateCostate& y) const;

  // The saltation matrix of a switch of u from u_before to u_after at y (S(y) = 0):
  //   I + (f_after - f_before) dS/dy^T / (dS/dy . f_before),
  // so that the STM across the switch is saltation * STM before it.
  Matrix14 Saltation(const StateCostate& y, double u_before, double u_after) const;

 private:
  cr3bp::Engine engine_;
  double mu_;
  double eps_;
  double lambda0_;
};

// A switch of the bang-bang throttle located by the integration core's events.
struct FuelSwitch {
  double t = 0.0;
  bool to_on = false;  // u goes 0 -> 1
  double s = 0.0;      // S at the located root (0 up to the location's tolerance)
  // dS/dt there (the same under either throttle): an error dS in S moves the switch by
  // dS / |dS/dt|, so a shallow crossing is where the end point is most sensitive to the
  // integration.
  double rate = 0.0;
};

struct FuelSample {
  double t = 0.0;
  StateCostate y = StateCostate::Zero();
  double u = 0.0;
  double s = 0.0;  // the switching function
};

struct FuelPropagation {
  PropagationStatus status = PropagationStatus::kReachedEnd;
  std::string detail;
  double t_end = 0.0;
  StateCostate final_state = StateCostate::Zero();
  // With the STM: d y(t_end) / d y(t0) (across switches, by their saltation matrices) and, for
  // eps > 0, d y(t_end) / d eps.
  Matrix14 stm = Matrix14::Identity();
  StateCostate d_eps = StateCostate::Zero();
  std::vector<FuelSwitch> switches;  // eps = 0 only
  // The roots of the caller's record events: (index into record_events, y there).
  std::vector<std::pair<int, StateCostate>> recorded;
  std::int64_t steps = 0;
  bool ok() const { return status == PropagationStatus::kReachedEnd; }
};

// The fuel system's propagations on the integration core, forward from t0 to t1 > t0. For
// eps > 0 one smooth propagation; for eps = 0 arcs of constant u, each ended by an event on S
// (rising on a burn, falling on a coast, located to switch_time_tolerance), the STM carried
// across each switch by its saltation matrix. samples, when given, receive every accepted step.
class FuelPropagator {
 public:
  FuelPropagator(const FuelSystem& system, const cr3bp::IntegratorOptions& options, double lu_km);

  FuelPropagation Propagate(const StateCostate& y0,
                            double t0,
                            double t1,
                            bool with_stm,
                            std::vector<FuelSample>* samples = nullptr,
                            std::span<const cr3bp::Event> record_events = {}) const;

  const FuelSystem& system() const { return system_; }
  const cr3bp::IntegratorOptions& options() const { return options_; }
  double switch_time_tolerance = 1e-13;
  // More switches than this is a chattering throttle: kNonFinite.
  int max_switches = 2000;

 private:
  FuelSystem system_;
  cr3bp::IntegratorOptions options_;
  cr3bp::Model model_;
};

}  // namespace lt3b::indirect

#endif  // LT3B_INDIRECT_FUEL_SYSTEM_H_
