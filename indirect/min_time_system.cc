#include "indirect/min_time_system.h"

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <type_traits>

#include "cr3bp/odeint.h"

namespace lt3b::indirect {
namespace odeint = boost::numeric::odeint;

namespace {
constexpr int kN = kStateCostateSize;
}  // namespace

StateCostate MinTimeSystem::Derivative(const StateCostate& y) const {
  StateCostate dy;
  Derivative(y.data(), dy.data());
  return dy;
}

Matrix14 MinTimeSystem::Jacobian(const StateCostate& y) const {
  using Jet = ceres::Jet<double, kN>;
  Jet yj[kN];
  for (int i = 0; i < kN; ++i) yj[i] = Jet(y[i], i);
  Jet dyj[kN];
  Derivative(yj, dyj);
  Matrix14 jacobian;
  for (int i = 0; i < kN; ++i) jacobian.row(i) = dyj[i].v.transpose();
  return jacobian;
}

double MinTimeSystem::Hamiltonian(const StateCostate& y) const {
  cr3bp::Vector3 g;
  cr3bp::EffectiveGravity(y.data(), mu_, g.data());
  const cr3bp::Vector3 h(2.0 * y[4], -2.0 * y[3], 0.0);
  return y.segment<3>(kLr).dot(y.segment<3>(3)) + y.segment<3>(kLv).dot(g + h) +
         SwitchingFunction(y) + lambda0_;
}

double MinTimeSystem::SwitchingFunction(const StateCostate& y) const {
  return -engine_.tmax * y.segment<3>(kLv).norm() / y[6] - y[kLm] * engine_.MassFlow();
}

bool PropagationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "PropagationOptions::" + message;
    return false;
  };
  if (!(abs_tolerance > 0.0)) return fail("abs_tolerance must be > 0");
  if (!(rel_tolerance >= 0.0)) return fail("rel_tolerance must be >= 0");
  if (!(initial_step > 0.0)) return fail("initial_step must be > 0");
  if (max_steps < 1) return fail("max_steps must be >= 1");
  if (!(max_wall_s > 0.0)) return fail("max_wall_s must be > 0");
  if (!(earth_guard_lu >= 0.0)) return fail("earth_guard_lu must be >= 0");
  if (!(moon_guard_lu >= 0.0)) return fail("moon_guard_lu must be >= 0");
  return true;
}

namespace {

using StateArray = std::array<double, 7>;
using StateCostateArray = std::array<double, kN>;
using StmArray = std::array<double, kN*(1 + kN)>;  // y, then Phi column-major

struct StateSystem {
  const MinTimeSystem* system;
  const ThrustLaw* law;

  cr3bp::Vector3 Direction(const StateArray& x, double t) const {
    return (*law)(t, Eigen::Map<const State>(x.data()));
  }
  void operator()(const StateArray& x, StateArray& dx, double t) const {
    const cr3bp::Vector3 alpha = Direction(x, t);
    cr3bp::SynodicDerivative(
        x.data(), alpha.data(), 1.0, system->engine(), system->mu(), dx.data());
  }
};

struct CostateSystem {
  const MinTimeSystem* system;
  void operator()(const StateCostateArray& y, StateCostateArray& dy, double /*t*/) const {
    system->Derivative(y.data(), dy.data());
  }
};

struct StmSystem {
  const MinTimeSystem* system;
  void operator()(const StmArray& y, StmArray& dy, double /*t*/) const {
    const Eigen::Map<const StateCostate> state(y.data());
    Eigen::Map<StateCostate>(dy.data()) = system->Derivative(state);
    const Eigen::Map<const Matrix14> phi(y.data() + kN);
    Eigen::Map<Matrix14>(dy.data() + kN).noalias() = system->Jacobian(state) * phi;
  }
};

bool AllFinite(const double* y, std::size_t n) {
  return std::all_of(y, y + n, [](double v) { return std::isfinite(v); });
}

bool InsideGuard(const double* r, double mu, const PropagationOptions& o) {
  const double dx1 = r[0] + mu;
  const double dx2 = r[0] - (1.0 - mu);
  const double rho2 = r[1] * r[1] + r[2] * r[2];
  return dx1 * dx1 + rho2 < o.earth_guard_lu * o.earth_guard_lu ||
         dx2 * dx2 + rho2 < o.moon_guard_lu * o.moon_guard_lu;
}

// The stepping loop shared by the three propagations. on_point(t, y, stop) is called at t0 and
// after every accepted step, with the index of the stop time landed on or -1.
template <typename System, typename Y, typename OnPoint>
PropagationInfo Integrate(const System& system,
                          Y& y,
                          double t0,
                          double t1,
                          std::span<const double> stops,
                          const MinTimeSystem& model,
                          const PropagationOptions& o,
                          OnPoint on_point) {
  PropagationInfo info;
  info.t_end = t0;
  // Full thrust spends mass linearly, m(t1) = m(t0) - (tmax/c) (t1 - t0). Past the burnout the
  // integration stepped through the singular tmax/m at m = 0 and reported t1 reached (measured
  // on 10 N, the state alone over 1.2 c/tmax: m = -0.2), so such an interval is refused before
  // the first step.
  if (y[6] - model.engine().MassFlow() * (t1 - t0) <= 0.0) {
    info.status = PropagationStatus::kPropellantExhausted;
    return info;
  }
  const double mu = model.mu();
  auto stepper = odeint::make_controlled(
      o.abs_tolerance, o.rel_tolerance, odeint::runge_kutta_fehlberg78<Y>());
  const double direction = t1 >= t0 ? 1.0 : -1.0;
  std::size_t next_stop = 0;
  auto landed_stop = [&](double t) {
    if (next_stop < stops.size() && stops[next_stop] == t) return static_cast<int>(next_stop++);
    return -1;
  };
  // Stops not ahead of the current time (out of order, repeated) are skipped, stops beyond t1
  // never reached.
  auto next_target = [&](double t) {
    while (next_stop < stops.size() && direction * (stops[next_stop] - t) <= 0.0) ++next_stop;
    const bool stop_ahead = next_stop < stops.size() && direction * (t1 - stops[next_stop]) >= 0.0;
    return stop_ahead ? stops[next_stop] : t1;
  };
  double t = t0;
  on_point(t, y, landed_stop(t));
  // A step is stretched to land on the next stop (or t1) when it would fall short of it by less
  // than this fraction, so that no sliver of a step is left.
  constexpr double kStretch = 1e-6;
  double dt = direction * o.initial_step;
  const bool has_deadline = std::isfinite(o.max_wall_s);
  const auto deadline =
      has_deadline ? std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(o.max_wall_s))
                   : std::chrono::steady_clock::time_point::max();
  while (t != t1) {
    if (info.steps >= o.max_steps) {
      info.status = PropagationStatus::kTooManySteps;
      break;
    }
    // The clock costs ~20 ns against a 13-stage step: read it at every step.
    if (has_deadline && std::chrono::steady_clock::now() > deadline) {
      info.status = PropagationStatus::kTooManySteps;
      info.timed_out = true;
      break;
    }
    const double target = next_target(t);
    const bool lands = direction * (target - t) <= std::abs(dt) * (1.0 + kStretch);
    double h = lands ? target - t : dt;
    double t_step = t;
    if (stepper.try_step(system, y, t_step, h) == odeint::fail) {
      ++info.rejected_steps;
      dt = h;
      if (!(std::abs(dt) > 0.0) || info.rejected_steps > o.max_steps) {
        info.status = PropagationStatus::kNonFinite;
        break;
      }
      continue;
    }
    ++info.steps;
    // h is now the suggestion for the next step; after a shortened landing step the step size
    // that the error control had reached is kept.
    dt = lands ? direction * std::max(std::abs(dt), std::abs(h)) : h;
    t = lands ? target : t_step;
    if (!AllFinite(y.data(), y.size())) {
      info.status = PropagationStatus::kNonFinite;
      break;
    }
    if (InsideGuard(y.data(), mu, o)) {
      info.status = PropagationStatus::kHitPrimary;
      break;
    }
    on_point(t, y, lands ? landed_stop(t) : -1);
  }
  info.t_end = t;
  return info;
}

void AddSample(double t, const double* y, const cr3bp::Vector3& thrust, cr3bp::Trajectory* out) {
  if (out == nullptr) return;
  out->samples.push_back({t, Eigen::Map<const cr3bp::Vector6>(y), y[6], thrust});
}

// The state-costate propagation, with or without the STM appended to the state.
template <bool kWithStm>
Propagation PropagateCostates(const MinTimeSystem& system,
                              const PropagationOptions& options,
                              const StateCostate& y0,
                              double t0,
                              double t1,
                              cr3bp::Trajectory* samples,
                              std::span<const double> stop_times,
                              const StopVisitor& visit) {
  using Y = std::conditional_t<kWithStm, StmArray, StateCostateArray>;
  using Rhs = std::conditional_t<kWithStm, StmSystem, CostateSystem>;
  Y y;
  Eigen::Map<StateCostate>(y.data()) = y0;
  if constexpr (kWithStm) Eigen::Map<Matrix14>(y.data() + kN).setIdentity();
  Propagation out;
  auto on_point = [&](double t, const Y& yt, int stop) {
    const Eigen::Map<const StateCostate> state(yt.data());
    if (samples != nullptr) {
      AddSample(t, yt.data(), MinTimeSystem::ThrustDirection(state), samples);
    }
    if (stop < 0 || !visit) return;
    if constexpr (kWithStm) {
      const Matrix14 stm = Eigen::Map<const Matrix14>(yt.data() + kN);
      visit(stop, state, &stm);
    } else {
      visit(stop, state, nullptr);
    }
  };
  static_cast<PropagationInfo&>(out) =
      Integrate(Rhs{&system}, y, t0, t1, stop_times, system, options, on_point);
  out.final_state = Eigen::Map<const StateCostate>(y.data());
  if constexpr (kWithStm) out.stm = Eigen::Map<const Matrix14>(y.data() + kN);
  return out;
}

}  // namespace

MinTimePropagator::MinTimePropagator(const MinTimeSystem& system, const PropagationOptions& options)
    : system_(system), options_(options) {}

StatePropagation MinTimePropagator::PropagateState(
    const State& x0, double t0, double t1, const ThrustLaw& law, cr3bp::Trajectory* samples) const {
  const StateSystem rhs{&system_, &law};
  StateArray x;
  Eigen::Map<State>(x.data()) = x0;
  StatePropagation out;
  static_cast<PropagationInfo&>(out) = Integrate(
      rhs, x, t0, t1, {}, system_, options_, [&](double t, const StateArray& xt, int) {
        if (samples != nullptr) AddSample(t, xt.data(), rhs.Direction(xt, t), samples);
      });
  out.final_state = Eigen::Map<const State>(x.data());
  return out;
}

Propagation MinTimePropagator::Propagate(const StateCostate& y0,
                                         double t0,
                                         double t1,
                                         cr3bp::Trajectory* samples,
                                         std::span<const double> stop_times,
                                         const StopVisitor& visit) const {
  return PropagateCostates<false>(system_, options_, y0, t0, t1, samples, stop_times, visit);
}

Propagation MinTimePropagator::PropagateWithStm(const StateCostate& y0,
                                                double t0,
                                                double t1,
                                                cr3bp::Trajectory* samples,
                                                std::span<const double> stop_times,
                                                const StopVisitor& visit) const {
  return PropagateCostates<true>(system_, options_, y0, t0, t1, samples, stop_times, visit);
}

}  // namespace lt3b::indirect
