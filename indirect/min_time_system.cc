#include "indirect/min_time_system.h"

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "indirect/min_time_variational.h"

namespace lt3b::indirect {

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

namespace {

using StateArray = std::array<double, 7>;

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

// The variational equations on A's block structure (indirect/min_time_variational.h): an eighth
// of the cost of Jets and a dense 14 x 14 product, equal to them to round-off.
struct StmSystem {
  const MinTimeSystem* system;
  void operator()(const StmArray& y, StmArray& dy, double /*t*/) const {
    MinTimeStmDerivative(*system, y.data(), dy.data());
  }
};

void AddSample(double t, const double* y, const cr3bp::Vector3& thrust, cr3bp::Trajectory* out) {
  out->samples.push_back({t, Eigen::Map<const cr3bp::Vector6>(y), y[6], thrust});
}

void CopyInfo(const auto& result, PropagationInfo* info) {
  info->status = result.status;
  info->t_end = result.t_end;
  info->steps = result.steps;
  info->rejected_steps = result.rejected_steps;
}

// The state-costate propagation, with or without the STM appended to the state.
template <bool kWithStm>
Propagation PropagateCostates(const MinTimePropagator& propagator,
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
  cr3bp::Watch<Y> watch;
  if (samples != nullptr) {
    watch.observer = [&](double t, const Y& yt) {
      const Eigen::Map<const StateCostate> state(yt.data());
      AddSample(t, yt.data(), MinTimeSystem::ThrustDirection(state), samples);
    };
  }
  watch.stop_times = stop_times;
  if (visit) {
    watch.at_stop = [&](int index, const Y& yt) {
      const Eigen::Map<const StateCostate> state(yt.data());
      if constexpr (kWithStm) {
        const Matrix14 stm = Eigen::Map<const Matrix14>(yt.data() + kN);
        visit(index, state, &stm);
      } else {
        visit(index, state, nullptr);
      }
    };
  }
  const MinTimeSystem& system = propagator.system();
  const auto result =
      cr3bp::Propagate(Rhs{&system}, propagator.model(), y, t0, t1, propagator.options(), watch);
  Propagation out;
  CopyInfo(result, &out);
  out.final_state = Eigen::Map<const StateCostate>(result.y.data());
  if constexpr (kWithStm) out.stm = Eigen::Map<const Matrix14>(result.y.data() + kN);
  return out;
}

}  // namespace

MinTimePropagator::MinTimePropagator(const MinTimeSystem& system,
                                     const cr3bp::IntegratorOptions& options,
                                     double lu_km)
    : system_(system),
      options_(options),
      model_{cr3bp::Frame::kSynodic, system.mu(), lu_km, system.engine().MassFlow()} {}

StatePropagation MinTimePropagator::PropagateState(
    const State& x0, double t0, double t1, const ThrustLaw& law, cr3bp::Trajectory* samples) const {
  const StateSystem rhs{&system_, &law};
  StateArray x;
  Eigen::Map<State>(x.data()) = x0;
  cr3bp::Watch<StateArray> watch;
  if (samples != nullptr) {
    watch.observer = [&](double t, const StateArray& xt) {
      AddSample(t, xt.data(), rhs.Direction(xt, t), samples);
    };
  }
  const auto result = cr3bp::Propagate(rhs, model_, x, t0, t1, options_, watch);
  StatePropagation out;
  CopyInfo(result, &out);
  out.final_state = Eigen::Map<const State>(result.y.data());
  return out;
}

Propagation MinTimePropagator::Propagate(const StateCostate& y0,
                                         double t0,
                                         double t1,
                                         cr3bp::Trajectory* samples,
                                         std::span<const double> stop_times,
                                         const StopVisitor& visit) const {
  return PropagateCostates<false>(*this, y0, t0, t1, samples, stop_times, visit);
}

Propagation MinTimePropagator::PropagateWithStm(const StateCostate& y0,
                                                double t0,
                                                double t1,
                                                cr3bp::Trajectory* samples,
                                                std::span<const double> stop_times,
                                                const StopVisitor& visit) const {
  return PropagateCostates<true>(*this, y0, t0, t1, samples, stop_times, visit);
}

cr3bp::PropagationResult<StateCostateArray> MinTimePropagator::Run(
    const StateCostate& y0,
    double t0,
    double t1,
    const cr3bp::Watch<StateCostateArray>& watch) const {
  StateCostateArray y;
  Eigen::Map<StateCostate>(y.data()) = y0;
  return cr3bp::Propagate(CostateSystem{&system_}, model_, y, t0, t1, options_, watch);
}

}  // namespace lt3b::indirect
