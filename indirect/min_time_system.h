#ifndef LT3B_INDIRECT_MIN_TIME_SYSTEM_H_
#define LT3B_INDIRECT_MIN_TIME_SYSTEM_H_

// The minimum-time Pontryagin system of METHOD.md §2 (eqs. 16-23, with the corrected eq. 20) in
// the synodic frame, as one bundle in the style of kep3's pontryagin_cartesian: dynamics, control
// law, Hamiltonian, switching function and Jacobian, and its propagation.
//
// Layouts: state x = [r, v, m] (7, m the mass fraction), costate lambda = [lr, lv, lm] (7), and
// the state-costate y = [x; lambda] (14). Time in TU.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "cr3bp/dynamics.h"
#include "cr3bp/integrator.h"
#include "cr3bp/propagation_status.h"
#include "cr3bp/state.h"
#include "cr3bp/trajectory.h"
#include "cr3bp/units.h"

namespace lt3b::indirect {

inline constexpr int kStateCostateSize = 14;
// Offsets into y.
inline constexpr int kLr = 7;
inline constexpr int kLv = 10;
inline constexpr int kLm = 13;

using State = Eigen::Matrix<double, 7, 1>;
using Costate = Eigen::Matrix<double, 7, 1>;
using StateCostate = Eigen::Matrix<double, kStateCostateSize, 1>;
using Matrix14 = Eigen::Matrix<double, kStateCostateSize, kStateCostateSize>;

// G = dg/dr of the effective gravity lives with the model (cr3bp/dynamics.h): the ballistic STM of
// the halo corrector needs it too.
using cr3bp::EffectiveGravityGradient;

// dy/dt of eqs. 8 and 17-19 with the thrust along -lv/|lv| at throttle u: u = 1 is the
// minimum-time system's optimal control, the fuel system's throttle (indirect/fuel_system.h)
// takes any u in [0, 1]. Templated so that Ceres Jets can run it.
template <typename T>
void ThrottledDerivative(const T* y, const T& u, const cr3bp::Engine& engine, double mu, T* dy) {
  using std::sqrt;
  const T* lr = y + kLr;
  const T* lv = y + kLv;
  const T lv_norm = sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]);
  const T alpha[3] = {-lv[0] / lv_norm, -lv[1] / lv_norm, -lv[2] / lv_norm};
  cr3bp::SynodicDerivative(y, alpha, u, engine, mu, dy);
  T gradient[9];
  EffectiveGravityGradient(y, mu, gradient);
  for (int i = 0; i < 3; ++i) {
    dy[kLr + i] =
        -(gradient[3 * i] * lv[0] + gradient[3 * i + 1] * lv[1] + gradient[3 * i + 2] * lv[2]);
  }
  // lv' = -lr - Hv^T lv with Hv^T lv = [-2 lv_y, 2 lv_x, 0].
  dy[kLv] = -lr[0] + 2.0 * lv[1];
  dy[kLv + 1] = -lr[1] - 2.0 * lv[0];
  dy[kLv + 2] = -lr[2];
  dy[kLm] = -u * engine.tmax * lv_norm / (y[6] * y[6]);
}

class MinTimeSystem {
 public:
  // lambda0 is the cost multiplier of eq. 16: 1 in files, free when costates are normalised.
  MinTimeSystem(const cr3bp::Engine& engine, double mu, double lambda0 = 1.0)
      : engine_(engine), mu_(mu), lambda0_(lambda0) {}

  const cr3bp::Engine& engine() const { return engine_; }
  double mu() const { return mu_; }
  double lambda0() const { return lambda0_; }

  // The optimal control: u = 1 and alpha = -lv / |lv| (eqs. 20 and 22).
  static cr3bp::Vector3 ThrustDirection(const StateCostate& y) {
    return -y.segment<3>(kLv).normalized();
  }

  // dy/dt of eqs. 8 and 17-19 under the optimal control; templated so that Jacobian() can run it
  // on Jets.
  template <typename T>
  void Derivative(const T* y, T* dy) const {
    ThrottledDerivative(y, T(1.0), engine_, mu_, dy);
  }
  StateCostate Derivative(const StateCostate& y) const;

  // d(dy/dt)/dy, 14x14, by Ceres Jets through Derivative().
  Matrix14 Jacobian(const StateCostate& y) const;

  // H of eq. 16 under the optimal control:
  //   lr.v + lv.(g + h) - tmax |lv| / m - lm tmax / c + lambda0.
  // Constant along an extremal; 0 on a minimum-time one (eq. 23).
  double Hamiltonian(const StateCostate& y) const;

  // The coefficient of u in H with alpha optimal: S = -tmax |lv| / m - lm tmax / c. Full thrust
  // (u = 1) is optimal where S < 0, which holds for the whole arc when lm >= 0, as lm' < 0 and
  // lm(tf) = 0 imply.
  double SwitchingFunction(const StateCostate& y) const;

 private:
  cr3bp::Engine engine_;
  double mu_;
  double lambda0_;
};

using cr3bp::PropagationStatus;
using cr3bp::ToString;

struct PropagationInfo {
  PropagationStatus status = PropagationStatus::kReachedEnd;
  double t_end = 0.0;  // time reached: the final time unless stopped early
  std::int64_t steps = 0;
  std::int64_t rejected_steps = 0;
};

struct StatePropagation : PropagationInfo {
  State final_state = State::Zero();
};

struct Propagation : PropagationInfo {
  StateCostate final_state = StateCostate::Zero();
  // d y(t_end) / d y(t0); the identity unless propagated with the STM.
  Matrix14 stm = Matrix14::Identity();
};

// The vectors the integration core propagates: the state-costate, and it followed by the STM
// (column-major).
using StateCostateArray = std::array<double, kStateCostateSize>;
using StmArray = std::array<double, kStateCostateSize*(1 + kStateCostateSize)>;

// Unit thrust direction (synodic) as a function of time and state, for the state alone.
using ThrustLaw = std::function<cr3bp::Vector3(double t, const State& x)>;

// Visits the solution at each requested stop time (index into the stop list); stm is null unless
// the STM is propagated.
using StopVisitor = std::function<void(int index, const StateCostate& y, const Matrix14* stm)>;

// The system's propagations on the integration core (cr3bp/integrator.h), forward or backward in
// time, in the synodic frame with guard spheres from the case's length unit. samples, when given,
// receive the state and thrust direction at t0 and at every accepted step. Stop times, when given,
// must run monotonically from t0 toward t1 within that interval: steps are shortened to land on
// them exactly, and the visitor sees the solution there. Numerical failure is a status, never an
// exception; an interval over which full thrust would spend more than the mass is
// kPropellantExhausted before the first step (t_end = t0).
class MinTimePropagator {
 public:
  MinTimePropagator(const MinTimeSystem& system,
                    const cr3bp::IntegratorOptions& options,
                    double lu_km);

  // The state alone under a given thrust direction, u = 1.
  StatePropagation PropagateState(const State& x0,
                                  double t0,
                                  double t1,
                                  const ThrustLaw& law,
                                  cr3bp::Trajectory* samples = nullptr) const;

  // The state and costates under the optimal control.
  Propagation Propagate(const StateCostate& y0,
                        double t0,
                        double t1,
                        cr3bp::Trajectory* samples = nullptr,
                        std::span<const double> stop_times = {},
                        const StopVisitor& visit = {}) const;

  // The same with the 14x14 state transition matrix of the variational equations Phi' = A Phi.
  Propagation PropagateWithStm(const StateCostate& y0,
                               double t0,
                               double t1,
                               cr3bp::Trajectory* samples = nullptr,
                               std::span<const double> stop_times = {},
                               const StopVisitor& visit = {}) const;

  // The state and costates with whatever the caller watches (events, observers, samples).
  cr3bp::PropagationResult<StateCostateArray> Run(
      const StateCostate& y0,
      double t0,
      double t1,
      const cr3bp::Watch<StateCostateArray>& watch) const;

  const MinTimeSystem& system() const { return system_; }
  const cr3bp::IntegratorOptions& options() const { return options_; }
  // The model the core checks between steps: synodic frame, the case's LU, full-thrust mass flow.
  const cr3bp::Model& model() const { return model_; }

 private:
  MinTimeSystem system_;
  cr3bp::IntegratorOptions options_;
  cr3bp::Model model_;
};

}  // namespace lt3b::indirect

#endif  // LT3B_INDIRECT_MIN_TIME_SYSTEM_H_
