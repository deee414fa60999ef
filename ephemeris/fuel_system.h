#ifndef LT3B_EPHEMERIS_FUEL_SYSTEM_H_
#define LT3B_EPHEMERIS_FUEL_SYSTEM_H_

// The minimum-fuel Pontryagin system in the ephemeris model (ephemeris/forces.h): the CR3BP's
// (indirect/fuel_system.h) with the forces of the Earth-centred inertial frame, its throttle law
// unchanged. Fixed tf, free final mass, throttle u in [0, 1], cost (tmax/c) lambda0 ∫ (u - s u (1 -
// u)) dt with the smoothing s in [0, 1] (Bertrand-Épenoy's quadratic family; the CR3BP calls it
// eps, here eps is the homotopy parameter of the forces):
//
//   S = lambda0 - c |lv| / m - lm                                  (the switching function)
//   s > 0:  u = clamp((lambda0 s - S) / (2 lambda0 s), 0, 1)
//   s = 0:  u = 1 where S <= 0, u = 0 where S > 0                  (bang-bang, the sign rule)
//
//   r' = v,  v' = g(r, t; eps) + (u tmax / m) alpha,  m' = -u tmax / c,   alpha = -lv / |lv|,
//   lr' = -G lv,  lv' = -lr,  lm' = -u tmax |lv| / m^2,
//   H = lr . v + lv . g + (tmax / c) [u S + lambda0 s u (u - 1)],
//
// the minimum-time system's flow (ephemeris/min_time_system.h) with the thrust scaled by u. S and
// u involve lv, m and lm alone, which the circling frame's map leaves unchanged (|lv| is a
// rotation's invariant): a CR3BP fuel extremal's image switches at the same instants. H is not
// constant (dH/dt = lv . dg/dt, the bodies moving), and the costates' scale is the cost
// multiplier lambda0 (1 in files), as in the CR3BP.
//
// The STM's A is the minimum-time one with the thrust's terms scaled by u, plus df/du du/dy^T on
// the smoothed throttle's ramp (du/dy = -dS/dy / (2 lambda0 s) where 0 < u < 1); bang-bang arcs
// are joined by the saltation matrix of each switch. The propagation with the STM carries psi =
// dy/deps, eps the forces' homotopy parameter, for the continuation from the CR3BP.

#include <span>
#include <vector>

#include "cr3bp/integrator.h"
#include "cr3bp/units.h"
#include "ephemeris/forces.h"
#include "ephemeris/min_time_system.h"
#include "indirect/fuel_system.h"

namespace lt3b::ephemeris {

class EphemerisFuelSystem {
 public:
  // eps the forces' homotopy parameter in [0, 1], smoothing >= 0 (0: bang-bang), lambda0 > 0.
  EphemerisFuelSystem(const cr3bp::Engine& engine,
                      const ForceModel& model,
                      double eps,
                      double smoothing,
                      double lambda0 = 1.0)
      : flow_(engine, model, eps, 0.0), law_(engine, model.mu(), smoothing, lambda0) {}

  // The throttle law: S, dS/dy, the smoothed throttle, smoothing and lambda0 (the CR3BP's).
  const indirect::FuelSystem& throttle_law() const { return law_; }
  const EphemerisMinTimeSystem& flow() const { return flow_; }
  double eps() const { return flow_.eps(); }
  double smoothing() const { return law_.eps(); }

  double Throttle(const StateCostate& y) const { return law_.Throttle(y); }
  // du/dy: -dS/dy / (2 lambda0 s) on the smoothed throttle's ramp, 0 elsewhere and bang-bang.
  StateCostate ThrottleGradient(const StateCostate& y) const;

  // dy/dt under this system's throttle, and at a given u.
  StateCostate Derivative(double t, const StateCostate& y) const;
  StateCostate DerivativeAt(double t, const StateCostate& y, double u) const;
  // d(dy/dt)/dy under this system's throttle (its ramp's gradient included), and at a fixed u.
  Matrix14 Jacobian(double t, const StateCostate& y) const;
  Matrix14 JacobianAt(double t, const StateCostate& y, double u) const;
  // d(dy/dt)/deps at fixed (t, y): the forces' alone (the throttle does not involve eps).
  StateCostate EpsDerivative(double t, const StateCostate& y) const {
    return flow_.EpsDerivative(t, y);
  }
  // H above at this system's throttle, and its explicit time rate lv . dg/dt.
  double Hamiltonian(double t, const StateCostate& y) const;
  double HamiltonianTimeRate(double t, const StateCostate& y) const {
    return flow_.HamiltonianTimeRate(t, y);
  }
  // dS/dt along the flow (the same under either throttle: the u terms of m' and lm' cancel).
  double SwitchingRate(double t, const StateCostate& y) const;
  // I + (f_after - f_before) dS/dy^T / (dS/dy . f_before) at a switch (S(y) = 0).
  Matrix14 Saltation(double t, const StateCostate& y, double u_before, double u_after) const;

 private:
  EphemerisMinTimeSystem flow_;  // multiplier 0: the flow only
  indirect::FuelSystem law_;
};

// The system's propagations on the integration core (indirect/detail/fuel_arcs.h, as the
// CR3BP's FuelPropagator), forward from t0 to t1 > t0, with the Earth's guard sphere. With the
// STM, d_eps of the result is dy(t1)/deps, eps the forces' homotopy parameter (not the
// smoothing, which the continuation here holds fixed).
class EphemerisFuelPropagator {
 public:
  EphemerisFuelPropagator(const EphemerisFuelSystem& system,
                          const cr3bp::IntegratorOptions& options,
                          double lu_km);

  indirect::FuelPropagation Propagate(const StateCostate& y0,
                                      double t0,
                                      double t1,
                                      bool with_stm,
                                      std::vector<indirect::FuelSample>* samples = nullptr,
                                      std::span<const cr3bp::Event> record_events = {}) const;

  const EphemerisFuelSystem& system() const { return system_; }
  double switch_time_tolerance = 1e-13;
  // More switches than this is a chattering throttle: kNonFinite.
  int max_switches = 2000;

 private:
  EphemerisFuelSystem system_;
  cr3bp::IntegratorOptions options_;
  cr3bp::Model model_;
};

}  // namespace lt3b::ephemeris

#endif  // LT3B_EPHEMERIS_FUEL_SYSTEM_H_
