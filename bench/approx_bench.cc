// Cost of the approximate solver's inner loops: one swarm objective evaluation and one
// propagation with sensitivities (the polish's unit of work), on the 10 N case.

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"

namespace lt3b::approx {
namespace {

// A near-tangential law of the paper's orders over the published transfer time.
std::vector<double> Decision() {
  std::vector<double> d(2 + 11 + 17, 0.0);
  d[0] = 5;
  d[1] = 1.8;
  d[2 + 11] = std::numbers::pi;  // c0 / 2 = pi / 2: in the orbit plane
  return d;
}

void BM_SwarmObjective(benchmark::State& state) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ApproxSolver solver(c, ApproxSolver::Options::FromCase(c));
  const std::vector<double> decision = Decision();
  for (auto _ : state) benchmark::DoNotOptimize(solver.Objective(decision));
}
BENCHMARK(BM_SwarmObjective)->Unit(benchmark::kMicrosecond);

void BM_Propagation(benchmark::State& state) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  PropagatorOptions options;
  options.abs_tolerance = options.rel_tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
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
  state.counters["s_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * state.iterations(),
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
