#ifndef LT3B_INDIRECT_DETAIL_FUEL_ARCS_H_
#define LT3B_INDIRECT_DETAIL_FUEL_ARCS_H_

// The arcs of a minimum-fuel propagation on the integration core, for any dynamics that share the
// throttle law of indirect::FuelSystem (the CR3BP's, indirect/fuel_system.h, and the ephemeris
// model's, ephemeris/fuel_system.h): the switching function and the throttle depend on lv, m and
// lm alone, so only the flow differs. For eps > 0 one smooth propagation cut at the throttle's
// kinks; for eps = 0 arcs of constant u, each ended by an event on S, the STM carried across each
// switch by its saltation matrix.
//
// Arcs is what the dynamics provide:
//   const FuelSystem& throttle() const             the throttle law (S, dS/dy, eps, lambda0)
//   Rhs<kWithStm> rhs(double u) const               the right-hand side at a constant u (u < 0:
//                                                   smoothed), on StateCostateArray or, with the
//                                                   STM, on FuelStmArray
//   Matrix14 Saltation(t, y, u_before, u_after) const
//   double SwitchingRate(t, y) const                dS/dt along the flow

#include <Eigen/Core>
#include <array>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "cr3bp/format.h"
#include "cr3bp/integrator.h"
#include "indirect/fuel_system.h"

namespace lt3b::indirect::detail {

// The propagated vector with the STM: y (14), Phi (14 x 14, column-major), d y / d p (14), p the
// parameter the dynamics' STM carries (the smoothing in the CR3BP, the model's eps in the
// ephemeris).
inline constexpr int kFuelStmSize = kStateCostateSize * (2 + kStateCostateSize);
using FuelStmArray = std::array<double, kFuelStmSize>;

template <class Y>
void RecordFuelSample(
    const FuelSystem& law, double t, const Y& y, double u, std::vector<FuelSample>* samples) {
  FuelSample s;
  s.t = t;
  s.y = Eigen::Map<const StateCostate>(y.data());
  s.s = law.SwitchingFunction(s.y);
  s.u = u >= 0.0 ? u : law.SmoothThrottle(s.s, law.eps());
  samples->push_back(s);
}

template <bool kWithStm, class Arcs>
FuelPropagation RunFuelArcs(const Arcs& arcs,
                            const cr3bp::Model& model,
                            const cr3bp::IntegratorOptions& options,
                            double switch_time_tolerance,
                            int max_switches,
                            const StateCostate& y0,
                            double t0,
                            double t1,
                            std::vector<FuelSample>* samples,
                            std::span<const cr3bp::Event> record_events) {
  constexpr int kN = kStateCostateSize;
  using Y = std::conditional_t<kWithStm, FuelStmArray, StateCostateArray>;
  const FuelSystem& law = arcs.throttle();
  FuelPropagation out;
  out.t_end = t0;
  out.final_state = y0;
  Y y{};
  Eigen::Map<StateCostate>(y.data()) = y0;
  if constexpr (kWithStm) Eigen::Map<Matrix14>(y.data() + kN).setIdentity();

  const bool bang_bang = law.eps() == 0.0;
  double u = bang_bang ? (law.SwitchingFunction(y0) <= 0.0 ? 1.0 : 0.0) : -1.0;
  double t = t0;
  int kinks = 0;
  // dS/dt from the flow the integrator hands the event (the gradient is the law's alone).
  const auto rate = [&law](double, const double* yy, const double* dyy) {
    const Eigen::Map<const StateCostate> state(yy);
    const Eigen::Map<const StateCostate> flow(dyy);
    return law.SwitchingGradient(state).dot(flow);
  };
  while (true) {
    const auto rhs = arcs.template rhs<kWithStm>(u);
    cr3bp::Watch<Y> watch;
    std::vector<cr3bp::Event> events;
    if (bang_bang) {
      cr3bp::Event e;
      e.name = "switch";
      e.value = [&law](double, const double* yy) { return law.Switching(yy); };
      e.rate = rate;
      // On a burn S < 0 and the switch is S rising through 0; on a coast, falling.
      e.direction = u == 1.0 ? cr3bp::EventDirection::kRising : cr3bp::EventDirection::kFalling;
      e.action = cr3bp::EventAction::kStop;
      e.time_tolerance = switch_time_tolerance;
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
        const double offset = level * law.lambda0() * law.eps();
        e.value = [&law, offset](double, const double* yy) { return law.Switching(yy) - offset; };
        e.rate = rate;
        e.direction = cr3bp::EventDirection::kBoth;
        e.action = cr3bp::EventAction::kStop;
        e.time_tolerance = switch_time_tolerance;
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
        RecordFuelSample(law, ts, ys, u, samples);
      };
    }
    const auto result = cr3bp::Propagate(rhs, model, y, t, t1, options, watch);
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
      if (++kinks > 4 * max_switches) {
        out.status = PropagationStatus::kNonFinite;
        out.detail =
            Format("more than %d throttle kinks by t = %.17g", 4 * max_switches, result.t_end);
        return out;
      }
      t = result.t_end;
      if (t == t1) break;
      continue;
    }
    // A switch: u flips, the STM and dy/dp take the saltation of the switch (S does not involve
    // p, so the switch time's shift in p is the state's, as in any column of Phi).
    const double u_after = 1.0 - u;
    if constexpr (kWithStm) {
      const Matrix14 salt = arcs.Saltation(result.t_end, out.final_state, u, u_after);
      Eigen::Map<Matrix14> phi(y.data() + kN);
      phi = (salt * phi).eval();
      Eigen::Map<StateCostate> psi(y.data() + kN + kN * kN);
      psi = (salt * psi).eval();
    }
    out.switches.push_back({result.t_end,
                            u_after == 1.0,
                            law.SwitchingFunction(out.final_state),
                            arcs.SwitchingRate(result.t_end, out.final_state)});
    if (static_cast<int>(out.switches.size()) > max_switches) {
      out.status = PropagationStatus::kNonFinite;
      out.detail = Format(
          "more than %d switches by t = %.17g (chattering throttle)", max_switches, result.t_end);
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

// The same with the STM chosen at run time, as the propagators' Propagate takes it.
template <class Arcs>
FuelPropagation RunFuelArcsWith(bool with_stm,
                                const Arcs& arcs,
                                const cr3bp::Model& model,
                                const cr3bp::IntegratorOptions& options,
                                double switch_time_tolerance,
                                int max_switches,
                                const StateCostate& y0,
                                double t0,
                                double t1,
                                std::vector<FuelSample>* samples,
                                std::span<const cr3bp::Event> record_events) {
  return with_stm ? RunFuelArcs<true>(arcs,
                                      model,
                                      options,
                                      switch_time_tolerance,
                                      max_switches,
                                      y0,
                                      t0,
                                      t1,
                                      samples,
                                      record_events)
                  : RunFuelArcs<false>(arcs,
                                       model,
                                       options,
                                       switch_time_tolerance,
                                       max_switches,
                                       y0,
                                       t0,
                                       t1,
                                       samples,
                                       record_events);
}

}  // namespace lt3b::indirect::detail

#endif  // LT3B_INDIRECT_DETAIL_FUEL_ARCS_H_
