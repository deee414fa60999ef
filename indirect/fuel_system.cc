#include "indirect/fuel_system.h"

#include <ceres/jet.h>

#include <array>
#include <utility>

#include "cr3bp/format.h"
#include "indirect/detail/fuel_arcs.h"

namespace lt3b::indirect {

namespace {

constexpr int kN = kStateCostateSize;
using detail::FuelStmArray;

// f and [A | df/deps] in one Jet pass; u fixed when fixed_u >= 0, smoothed at eps otherwise.
void JetPass(
    const FuelSystem& system, const double* y, double fixed_u, double* f, Matrix14x15* jacobian) {
  using Jet = ceres::Jet<double, kN + 1>;
  Jet yj[kN];
  for (int i = 0; i < kN; ++i) yj[i] = Jet(y[i], i);
  Jet dyj[kN];
  if (fixed_u >= 0.0) {
    system.DerivativeAt(yj, Jet(fixed_u), dyj);
  } else {
    system.SmoothDerivative(yj, Jet(system.eps(), kN), dyj);
  }
  for (int i = 0; i < kN; ++i) {
    f[i] = dyj[i].a;
    jacobian->row(i) = dyj[i].v.transpose();
  }
}

// The right-hand side of an arc: smoothed (fixed_u < 0) or at a constant throttle.
template <bool kWithStm>
struct FuelRhs {
  const FuelSystem* system;
  double fixed_u;  // < 0: the smoothed throttle

  template <class Y>
  void operator()(const Y& y, Y& dy, double /*t*/) const {
    if constexpr (!kWithStm) {
      if (fixed_u >= 0.0) {
        system->DerivativeAt(y.data(), fixed_u, dy.data());
      } else {
        system->SmoothDerivative(y.data(), system->eps(), dy.data());
      }
    } else {
      Matrix14x15 j;
      JetPass(*system, y.data(), fixed_u, dy.data(), &j);
      const Eigen::Map<const Matrix14> phi(y.data() + kN);
      const Eigen::Map<const StateCostate> phi_eps(y.data() + kN + kN * kN);
      Eigen::Map<Matrix14>(dy.data() + kN).noalias() = j.leftCols<kN>() * phi;
      Eigen::Map<StateCostate>(dy.data() + kN + kN * kN).noalias() =
          j.leftCols<kN>() * phi_eps + j.col(kN);
    }
  }
};

// The CR3BP's arcs for detail::RunFuelArcs: the flow is FuelSystem's own.
struct Cr3bpArcs {
  const FuelSystem* system;
  const FuelSystem& throttle() const { return *system; }
  template <bool kWithStm>
  FuelRhs<kWithStm> rhs(double u) const {
    return {system, u};
  }
  Matrix14 Saltation(double, const StateCostate& y, double u_before, double u_after) const {
    return system->Saltation(y, u_before, u_after);
  }
  double SwitchingRate(double, const StateCostate& y) const { return system->SwitchingRate(y); }
};

}  // namespace

StateCostate FuelSystem::SwitchingGradient(const StateCostate& y) const {
  StateCostate g = StateCostate::Zero();
  const cr3bp::Vector3 lv = y.segment<3>(kLv);
  const double n = lv.norm();
  const double m = y[6];
  g.segment<3>(kLv) = -engine_.c * lv / (n * m);
  g[6] = engine_.c * n / (m * m);
  g[kLm] = -1.0;
  return g;
}

double FuelSystem::SwitchingRate(const StateCostate& y) const {
  return SwitchingGradient(y).dot(Derivative(y));
}

double FuelSystem::Throttle(const StateCostate& y) const {
  const double s = SwitchingFunction(y);
  if (eps_ > 0.0) return SmoothThrottle(s, eps_);
  return s <= 0.0 ? 1.0 : 0.0;
}

StateCostate FuelSystem::Derivative(const StateCostate& y) const {
  StateCostate dy;
  DerivativeAt(y.data(), Throttle(y), dy.data());
  return dy;
}

Matrix14 FuelSystem::JacobianAt(const StateCostate& y, double u) const {
  StateCostate f;
  Matrix14x15 j;
  JetPass(*this, y.data(), u, f.data(), &j);
  return j.leftCols<kN>();
}

Matrix14x15 FuelSystem::SmoothJacobian(const StateCostate& y) const {
  StateCostate f;
  Matrix14x15 j;
  JetPass(*this, y.data(), -1.0, f.data(), &j);
  return j;
}

double FuelSystem::Hamiltonian(const StateCostate& y) const {
  cr3bp::Vector3 g;
  cr3bp::EffectiveGravity(y.data(), mu_, g.data());
  const cr3bp::Vector3 h(2.0 * y[4], -2.0 * y[3], 0.0);
  const double u = Throttle(y);
  return y.segment<3>(kLr).dot(y.segment<3>(3)) + y.segment<3>(kLv).dot(g + h) +
         engine_.MassFlow() * (u * SwitchingFunction(y) + lambda0_ * eps_ * u * (u - 1.0));
}

Matrix14 FuelSystem::Saltation(const StateCostate& y, double u_before, double u_after) const {
  StateCostate f_before, f_after;
  DerivativeAt(y.data(), u_before, f_before.data());
  DerivativeAt(y.data(), u_after, f_after.data());
  const StateCostate grad = SwitchingGradient(y);
  return Matrix14::Identity() + (f_after - f_before) * grad.transpose() / grad.dot(f_before);
}

FuelPropagator::FuelPropagator(const FuelSystem& system,
                               const cr3bp::IntegratorOptions& options,
                               double lu_km)
    : system_(system),
      options_(options),
      model_{cr3bp::Frame::kSynodic, system.mu(), lu_km, system.engine().MassFlow()} {}

FuelPropagation FuelPropagator::Propagate(const StateCostate& y0,
                                          double t0,
                                          double t1,
                                          bool with_stm,
                                          std::vector<FuelSample>* samples,
                                          std::span<const cr3bp::Event> record_events) const {
  if (!(system_.eps() >= 0.0) || !(t1 > t0)) {
    FuelPropagation out;
    out.status = PropagationStatus::kInvalidOptions;
    out.detail = Format(
        "the fuel propagation needs eps >= 0 and t1 > t0, got eps %g, "
        "[%g, %g]",
        system_.eps(),
        t0,
        t1);
    return out;
  }
  const Cr3bpArcs arcs{&system_};
  return detail::RunFuelArcsWith(with_stm,
                                 arcs,
                                 model_,
                                 options_,
                                 switch_time_tolerance,
                                 max_switches,
                                 y0,
                                 t0,
                                 t1,
                                 samples,
                                 record_events);
}

}  // namespace lt3b::indirect
