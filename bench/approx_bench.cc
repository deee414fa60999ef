// Cost of the polish's unit of work on the 10 N case: one propagation, plain or with
// sensitivities, at the tolerances the stage uses. A swarm evaluation at every thrust level is
// approx_profile_bench's BM_SwarmEvaluation.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"

namespace lt3b::approx {
namespace {

// A near-tangential law of the case's orders: [N_rev, tf, a_0..b_Nd, c_0..d_Np] with c0 / 2 =
// pi / 2 (in the orbit plane) and no harmonics.
std::vector<double> TangentialDecision(const cr3bp::Case& c, double n_rev, double tf) {
  std::vector<double> d(2 + 2 * c.approx.order_delta + 1 + 2 * c.approx.order_phi + 1, 0.0);
  d[0] = n_rev;
  d[1] = tf;
  d[2 + 2 * c.approx.order_delta + 1] = std::numbers::pi;
  return d;
}

// The 10 N law over the published transfer time, for BM_Propagation.
std::vector<double> Decision() { return TangentialDecision(cr3bp::BuiltinCase("10N"), 5, 1.8); }

void BM_Propagation(benchmark::State& state) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const cr3bp::IntegratorOptions options =
      PolarIntegratorOptions(std::pow(10.0, -static_cast<double>(state.range(0))));
  const PolarPropagator propagator(c.engine(), c.mu, c.units.lu_km, options);
  const std::vector<double> decision = Decision();
  FourierLaw law(5, 8);
  law.SetCoefficients(decision.data() + 2);
  PolarState x0;
  x0.head<6>() = cr3bp::SynodicToPolar(c.initial, c.mu);
  x0[6] = 1.0;
  const bool sensitivities = state.range(1) != 0;
  std::int64_t steps = 0;
  std::int64_t rejected = 0;
  const std::vector<double> grid = propagator.Propagate(law, decision[1], x0, sensitivities).grid;
  const bool on_grid = state.range(2) != 0;
  for (auto _ : state) {
    const PolarPropagation p =
        on_grid ? propagator.PropagateOnGrid(law, decision[1], x0, sensitivities, grid)
                : propagator.Propagate(law, decision[1], x0, sensitivities);
    steps = p.steps;
    rejected = p.rejected_steps;
    benchmark::DoNotOptimize(p.final_state);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rejected"] = static_cast<double>(rejected);
  state.counters["s_per_step"] =
      benchmark::Counter(static_cast<double>(steps) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// {-log10 of the tolerance, with sensitivities, on the grid of a first run (the polish's Hessian
// columns)}: the swarm's 1e-9, the polish's 1e-13, sensitivities at 1e-9 to 1e-12.
BENCHMARK(BM_Propagation)
    ->Args({9, 0, 0})
    ->Args({13, 0, 0})
    ->Args({9, 1, 0})
    ->Args({9, 1, 1})
    ->Args({10, 1, 0})
    ->Args({12, 1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lt3b::approx
