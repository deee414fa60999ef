#ifndef LT3B_EPHEMERIS_MIN_TIME_SYSTEM_H_
#define LT3B_EPHEMERIS_MIN_TIME_SYSTEM_H_

// The minimum-time Pontryagin system in the ephemeris model (ephemeris/forces.h), the bundle of
// indirect::MinTimeSystem for the Earth-centred inertial frame: dynamics, Hamiltonian, Jacobian,
// the derivative in the homotopy parameter eps, and its propagations on the integration core.
//
// y = [r, v, m, lr, lv, lm] (14) as in indirect/min_time_system.h, r and v inertial (LU, LU/TU),
// t in TU after the epoch. With a = tmax / m and the control of that system (full thrust along
// alpha = -lv / |lv|),
//   r' = v,  v' = g(r, t) + a alpha,  m' = -tmax / c,
//   lr' = -G lv,  lv' = -lr,  lm' = -tmax |lv| / m^2,        G = dg/dr (symmetric)
//   H = lambda0 + lr.v + lv.g - tmax |lv| / m - lm tmax / c.
// There is no frame rotation, so no Coriolis terms; H is not constant, as g depends on t:
// dH/dt = dH/dt explicit = lv . dg/dt (HamiltonianTimeRate).
//
// The STM's A = d(y')/dy has the blocks of indirect/min_time_variational.h without W; T, the
// third derivative contracted with lv, sums one term per body (PointMassKDerivative). The STM
// propagation carries psi = dy/deps beside Phi: psi' = A psi + df/deps, f's explicit dependence
// on eps through the Moon's place and the Sun's GM (ephemeris/forces.h).

#include <Eigen/Core>
#include <array>
#include <span>

#include "cr3bp/integrator.h"
#include "cr3bp/trajectory.h"
#include "cr3bp/units.h"
#include "ephemeris/forces.h"
#include "indirect/min_time_system.h"

namespace lt3b::ephemeris {

using indirect::Matrix14;
using indirect::StateCostate;

// The STM propagation's vector: y, Phi (column-major), psi.
inline constexpr int kEpsStmSize = indirect::kStateCostateSize * (2 + indirect::kStateCostateSize);

class EphemerisMinTimeSystem {
 public:
  // lambda0 the cost multiplier, as in indirect::MinTimeSystem.
  EphemerisMinTimeSystem(const cr3bp::Engine& engine,
                         const ForceModel& model,
                         double eps,
                         double lambda0 = 1.0)
      : engine_(engine), model_(model), eps_(eps), lambda0_(lambda0) {}

  // dy/dt; false (and dy non-finite) where the model has no bodies (outside its table).
  bool Derivative(double t, const double* y, double* dy) const;
  StateCostate Derivative(double t, const StateCostate& y) const;
  // dy/dt, dPhi/dt and dpsi/dt on the kEpsStmSize layout.
  bool StmDerivative(double t, const double* y, double* dy) const;
  // A = d(dy/dt)/dy in closed form.
  Matrix14 Jacobian(double t, const StateCostate& y) const;
  // d(dy/dt)/deps at fixed y and t.
  StateCostate EpsDerivative(double t, const StateCostate& y) const;
  double Hamiltonian(double t, const StateCostate& y) const;

  // The same flow with the thrust scaled by a throttle u in [0, 1] (the arcs of the minimum-fuel
  // system, ephemeris/fuel_system.h): v' = g + u a alpha, m' = -u tmax / c, lm' = -u tmax |lv| /
  // m^2. du_dy, when not null, is the gradient of a throttle that depends on y (the smoothed
  // one's ramp): A gains df/du du/dy^T.
  bool DerivativeAt(double t, const double* y, double u, double* dy) const;
  bool StmDerivativeAt(
      double t, const double* y, double u, const StateCostate* du_dy, double* dy) const;
  Matrix14 JacobianAt(double t, const StateCostate& y, double u, const StateCostate* du_dy) const;
  // df/du at fixed (t, y): [0, a alpha, -tmax / c, 0, 0, -tmax |lv| / m^2].
  StateCostate ThrottleDerivative(double t, const StateCostate& y) const;
  // The terms of H that do not involve the thrust: lr . v + lv . g.
  double GravityWork(double t, const StateCostate& y) const;
  // The explicit dH/dt = lv . dg/dt, the bodies moving: d g / d r_b = k_b (K(d_b) - K(r_b)).
  double HamiltonianTimeRate(double t, const StateCostate& y) const;

  const cr3bp::Engine& engine() const { return engine_; }
  const ForceModel& model() const { return model_; }
  double eps() const { return eps_; }
  double lambda0() const { return lambda0_; }

 private:
  Bodies BodiesOrNan(double t, bool* ok) const;

  cr3bp::Engine engine_;
  ForceModel model_;
  double eps_;
  double lambda0_;
};

// The STM propagation: Phi = dy(t1)/dy(t0) and psi = dy(t1)/deps.
struct EpsPropagation : indirect::Propagation {
  StateCostate d_eps = StateCostate::Zero();
};

// The system's propagations on the integration core, with the Earth's guard sphere; samples
// (inertial states, mass, thrust direction) at t0 and every accepted step, or, with stop times
// (monotone from t0 toward t1), at those alone, where the steps land exactly.
class EphemerisPropagator {
 public:
  EphemerisPropagator(const EphemerisMinTimeSystem& system,
                      const cr3bp::IntegratorOptions& options,
                      double lu_km);

  indirect::Propagation Propagate(const StateCostate& y0,
                                  double t0,
                                  double t1,
                                  cr3bp::Trajectory* samples = nullptr,
                                  std::span<const double> stop_times = {}) const;
  EpsPropagation PropagateWithStm(const StateCostate& y0, double t0, double t1) const;

  const EphemerisMinTimeSystem& system() const { return system_; }

 private:
  EphemerisMinTimeSystem system_;
  cr3bp::IntegratorOptions options_;
  cr3bp::Model model_;
};

// The CR3BP's own image in the Earth-centred inertial frame, which the model at eps = 0 is: the
// synodic frame turning at 1 rad/TU about C0's z from C0's x at t = 0 (the circling Moon of
// ForceModel), R(t) = C0 Rz(t), q = rho + mu e_x:
//   r = R q,  v = R (rho' + e_z x q),
//   lr = R (lr_s + e_z x lv_s),  lv = R lv_s,  m and lm unchanged,
// the costates by lambda = M^-T lambda_s with M the state map's matrix d(r, v)/d(rho, rho'),
// so that lambda . dx is the same in both frames (ephemeris/README.md).
class CircularImage {
 public:
  CircularImage(const Eigen::Matrix3d& axes0, double mu) : axes0_(axes0), mu_(mu) {}
  StateCostate ToInertial(const StateCostate& synodic, double t) const;
  cr3bp::Vector6 StateToInertial(const cr3bp::Vector6& synodic, double t) const;
  // The order-th time derivative of StateToInertial at a fixed synodic state (the image of a point
  // at rest): R [e_z]x^order applied to q and to rho' + e_z x q.
  cr3bp::Vector6 StateRate(const cr3bp::Vector6& synodic, double t, int order) const;

 private:
  Eigen::Matrix3d Rotation(double t) const;
  Eigen::Matrix3d axes0_;
  double mu_;
};

}  // namespace lt3b::ephemeris

#endif  // LT3B_EPHEMERIS_MIN_TIME_SYSTEM_H_
