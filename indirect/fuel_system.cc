#include "indirect/fuel_system.h"

#include <ceres/jet.h>

#include <array>
#include <utility>

#include "cr3bp/format.h"

namespace lt3b::indirect {

namespace {

constexpr int kN = kStateCostateSize;
// The propagated vector with the STM: y (14), Phi (14 x 14, column-major), d y / d eps (14).
constexpr int kFuelStmSize = kN + kN * kN + kN;
using FuelStmArray = std::array<double, kFuelStmSize>;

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

template <class Y>
void Record(
    const FuelSystem& system, double t, const Y& y, double u, std::vector<FuelSample>* samples) {
  FuelSample s;
  s.t = t;
  s.y = Eigen::Map<const StateCostate>(y.data());
  s.s = system.SwitchingFunction(s.y);
  s.u = u >= 0.0 ? u : system.SmoothThrottle(s.s, system.eps());
  samples->push_back(s);
}

template <bool kWithStm>
FuelPropagation Run(const FuelPropagator& propagator,
                    const cr3bp::Model& model,
                    const StateCostate& y0,
                    double t0,
                    double t1,
                    std::vector<FuelSample>* samples,
                    std::span<const cr3bp::Event> record_events) {
  using Y = std::conditional_t<kWithStm, FuelStmArray, StateCostateArray>;
  const FuelSystem& system = propagator.system();
  FuelPropagation out;
  out.t_end = t0;
  out.final_state = y0;
  Y y{};
  Eigen::Map<StateCostate>(y.data()) = y0;
  if constexpr (kWithStm) Eigen::Map<Matrix14>(y.data() + kN).setIdentity();

  const bool bang_bang = system.eps() == 0.0;
  double u = bang_bang ? (system.SwitchingFunction(y0) <= 0.0 ? 1.0 : 0.0) : -1.0;
  double t = t0;
  int kinks = 0;
  while (true) {
    const FuelRhs<kWithStm> rhs{&system, u};
    cr3bp::Watch<Y> watch;
    std::vector<cr3bp::Event> events;
    if (bang_bang) {
      cr3bp::Event e;
      e.name = "switch";
      e.value = [&system](double, const double* yy) { return system.Switching(yy); };
      e.rate = [&system](double, const double* yy, const double* dyy) {
        const Eigen::Map<const StateCostate> state(yy);
        const Eigen::Map<const StateCostate> flow(dyy);
        return system.SwitchingGradient(state).dot(flow);
      };
      // On a burn S < 0 and the switch is S rising through 0; on a coast, falling.
      e.direction = u == 1.0 ? cr3bp::EventDirection::kRising : cr3bp::EventDirection::kFalling;
      e.action = cr3bp::EventAction::kStop;
      e.time_tolerance = propagator.switch_time_tolerance;
      // Finer scans than the default catch a return across S = 0 soon after a switch.
      e.scan_parts = 16;
      events.push_back(std::move(e));
    } else {
      // The smoothed throttle is only continuous: its clamp has kinks at S = -lambda0 eps (u
      // leaves 1) and S = +lambda0 eps (u reaches 0). RKF78's error estimate does not see a kink
      // inside a step (measured: the end point moved by 5e-7 at 1e-14 over 0.05 TU across one),
      // so each arc ends at the next kink, located by an event, and the next starts there.
      for (double level : {-1.0, 1.0}) {
        cr3bp::Event e;
        e.name = level < 0.0 ? "full-thrust edge" : "coast edge";
        const double offset = level * system.lambda0() * system.eps();
        e.value = [&system, offset](double, const double* yy) {
          return system.Switching(yy) - offset;
        };
        e.rate = [&system](double, const double* yy, const double* dyy) {
          const Eigen::Map<const StateCostate> state(yy);
          const Eigen::Map<const StateCostate> flow(dyy);
          return system.SwitchingGradient(state).dot(flow);
        };
        e.direction = cr3bp::EventDirection::kBoth;
        e.action = cr3bp::EventAction::kStop;
        e.time_tolerance = propagator.switch_time_tolerance;
        e.scan_parts = 16;
        events.push_back(std::move(e));
      }
    }
    const int first_record = static_cast<int>(events.size());
    for (const cr3bp::Event& e : record_events) events.push_back(e);
    if (!events.empty()) {
      watch.events = events;
      watch.event_components = kN;
    }
    if (samples != nullptr) {
      const bool first_arc = t == t0;
      watch.observer = [&, first_arc](double ts, const Y& ys) {
        if (ts == t && !first_arc) return;  // the switch point was recorded by the last arc
        Record(system, ts, ys, u, samples);
      };
    }
    const auto result = cr3bp::Propagate(rhs, model, y, t, t1, propagator.options(), watch);
    out.steps += result.steps;
    out.t_end = result.t_end;
    out.final_state = Eigen::Map<const StateCostate>(result.y.data());
    for (const auto& hit : result.events) {
      if (hit.event >= first_record) {
        out.recorded.emplace_back(hit.event - first_record,
                                  Eigen::Map<const StateCostate>(hit.y.data()));
      }
    }
    if (!result.ok()) {
      out.status = result.status;
      out.detail = result.detail;
      return out;
    }
    y = result.y;
    if (result.status != cr3bp::PropagationStatus::kStoppedByEvent) break;
    if (!bang_bang) {
      // A kink of the smoothed throttle: u and f are continuous there, the STM needs nothing.
      if (++kinks > 4 * propagator.max_switches) {
        out.status = PropagationStatus::kNonFinite;
        out.detail = Format(
            "more than %d throttle kinks by t = %.17g", 4 * propagator.max_switches, result.t_end);
        return out;
      }
      t = result.t_end;
      if (t == t1) break;
      continue;
    }
    // A switch: u flips, the STM takes the saltation of the switch.
    const double u_after = 1.0 - u;
    if constexpr (kWithStm) {
      const Matrix14 salt = system.Saltation(out.final_state, u, u_after);
      Eigen::Map<Matrix14> phi(y.data() + kN);
      phi = (salt * phi).eval();
    }
    out.switches.push_back({result.t_end,
                            u_after == 1.0,
                            system.SwitchingFunction(out.final_state),
                            system.SwitchingRate(out.final_state)});
    if (static_cast<int>(out.switches.size()) > propagator.max_switches) {
      out.status = PropagationStatus::kNonFinite;
      out.detail = Format("more than %d switches by t = %.17g (chattering throttle)",
                          propagator.max_switches,
                          result.t_end);
      return out;
    }
    u = u_after;
    t = result.t_end;
    if (t == t1) break;
  }
  out.status = PropagationStatus::kReachedEnd;
  if constexpr (kWithStm) {
    out.stm = Eigen::Map<const Matrix14>(y.data() + kN);
    out.d_eps = Eigen::Map<const StateCostate>(y.data() + kN + kN * kN);
  }
  return out;
}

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
  return with_stm ? Run<true>(*this, model_, y0, t0, t1, samples, record_events)
                  : Run<false>(*this, model_, y0, t0, t1, samples, record_events);
}

}  // namespace lt3b::indirect
