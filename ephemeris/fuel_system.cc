#include "ephemeris/fuel_system.h"

#include "cr3bp/format.h"
#include "indirect/detail/fuel_arcs.h"

namespace lt3b::ephemeris {

StateCostate EphemerisFuelSystem::ThrottleGradient(const StateCostate& y) const {
  const double s = smoothing();
  if (!(s > 0.0)) return StateCostate::Zero();
  const double u = Throttle(y);
  if (u <= 0.0 || u >= 1.0) return StateCostate::Zero();
  return -law_.SwitchingGradient(y) / (2.0 * law_.lambda0() * s);
}

StateCostate EphemerisFuelSystem::DerivativeAt(double t, const StateCostate& y, double u) const {
  StateCostate dy;
  flow_.DerivativeAt(t, y.data(), u, dy.data());
  return dy;
}

StateCostate EphemerisFuelSystem::Derivative(double t, const StateCostate& y) const {
  return DerivativeAt(t, y, Throttle(y));
}

Matrix14 EphemerisFuelSystem::JacobianAt(double t, const StateCostate& y, double u) const {
  return flow_.JacobianAt(t, y, u, nullptr);
}

Matrix14 EphemerisFuelSystem::Jacobian(double t, const StateCostate& y) const {
  const StateCostate du_dy = ThrottleGradient(y);
  return flow_.JacobianAt(t, y, Throttle(y), &du_dy);
}

double EphemerisFuelSystem::Hamiltonian(double t, const StateCostate& y) const {
  const double u = Throttle(y);
  return flow_.GravityWork(t, y) +
         flow_.engine().MassFlow() *
             (u * law_.SwitchingFunction(y) + law_.lambda0() * smoothing() * u * (u - 1.0));
}

double EphemerisFuelSystem::SwitchingRate(double t, const StateCostate& y) const {
  return law_.SwitchingGradient(y).dot(Derivative(t, y));
}

Matrix14 EphemerisFuelSystem::Saltation(double t,
                                        const StateCostate& y,
                                        double u_before,
                                        double u_after) const {
  const StateCostate f_before = DerivativeAt(t, y, u_before);
  const StateCostate f_after = DerivativeAt(t, y, u_after);
  const StateCostate grad = law_.SwitchingGradient(y);
  return Matrix14::Identity() + (f_after - f_before) * grad.transpose() / grad.dot(f_before);
}

namespace {

constexpr int kN = indirect::kStateCostateSize;

// The right-hand side of an arc at a constant throttle u, or the smoothed one (u < 0).
template <bool kWithStm>
struct FuelRhs {
  const EphemerisFuelSystem* system;
  double fixed_u;

  template <class Y>
  void operator()(const Y& y, Y& dy, double t) const {
    const EphemerisMinTimeSystem& flow = system->flow();
    const bool smoothed = fixed_u < 0.0;
    double u = fixed_u;
    if (smoothed) u = system->Throttle(Eigen::Map<const StateCostate>(y.data()));
    if constexpr (!kWithStm) {
      flow.DerivativeAt(t, y.data(), u, dy.data());
    } else {
      StateCostate du_dy = StateCostate::Zero();
      if (smoothed) du_dy = system->ThrottleGradient(Eigen::Map<const StateCostate>(y.data()));
      flow.StmDerivativeAt(t, y.data(), u, smoothed ? &du_dy : nullptr, dy.data());
    }
  }
};

struct Arcs {
  const EphemerisFuelSystem* system;
  const indirect::FuelSystem& throttle() const { return system->throttle_law(); }
  template <bool kWithStm>
  FuelRhs<kWithStm> rhs(double u) const {
    return {system, u};
  }
  Matrix14 Saltation(double t, const StateCostate& y, double u_before, double u_after) const {
    return system->Saltation(t, y, u_before, u_after);
  }
  double SwitchingRate(double t, const StateCostate& y) const {
    return system->SwitchingRate(t, y);
  }
};

}  // namespace

EphemerisFuelPropagator::EphemerisFuelPropagator(const EphemerisFuelSystem& system,
                                                 const cr3bp::IntegratorOptions& options,
                                                 double lu_km)
    : system_(system),
      options_(options),
      model_{cr3bp::Frame::kEarthCentred,
             system.flow().model().mu(),
             lu_km,
             system.flow().engine().MassFlow()} {}

indirect::FuelPropagation EphemerisFuelPropagator::Propagate(
    const StateCostate& y0,
    double t0,
    double t1,
    bool with_stm,
    std::vector<indirect::FuelSample>* samples,
    std::span<const cr3bp::Event> record_events) const {
  if (!(system_.smoothing() >= 0.0) || !(t1 > t0)) {
    indirect::FuelPropagation out;
    out.status = indirect::PropagationStatus::kInvalidOptions;
    out.detail =
        Format("the fuel propagation needs smoothing >= 0 and t1 > t0, got smoothing %g, [%g, %g]",
               system_.smoothing(),
               t0,
               t1);
    return out;
  }
  const Arcs arcs{&system_};
  return indirect::detail::RunFuelArcsWith(with_stm,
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

}  // namespace lt3b::ephemeris
