#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "approx/approx_solver.h"
#include "approx/dpso.h"
#include "cr3bp/case.h"

// Objective evaluations per second of Dpso::Minimize on 1 and 2 threads: with a synthetic
// objective of fixed cost, cheap enough that the optimiser's serial part (random draws, moves,
// best updates, the log) and the OpenMP fork-join per iteration show in the ratio; and with the
// approximate solver's own 10 N swarm, whose evaluations differ in cost from particle to particle
// (a propagation that hits a primary stops early, a close perigee pass takes many short steps).

namespace lt3b::approx {
namespace {

constexpr int kDimension = 10;
// Passes of the 10-D Rastrigin per evaluation: ~0.1 us each on the development machine, so an
// evaluation costs ~50 us (BM_SlowRastrigin reports the actual figure).
constexpr int kRepeats = 480;

// Rastrigin averaged over kRepeats copies of x shifted by k * 1e-12: each pass depends on k, so the
// compiler cannot hoist it out of the loop, and the value stays Rastrigin's to ~1e-10.
double SlowRastrigin(const std::vector<double>& x) {
  double sum = 0.0;
  for (int k = 0; k < kRepeats; ++k) {
    const double shift = 1e-12 * k;
    double f = 10.0 * static_cast<double>(x.size());
    for (double xi : x) {
      const double y = xi + shift;
      f += y * y - 10.0 * std::cos(2.0 * std::numbers::pi * y);
    }
    sum += f;
  }
  return sum / kRepeats;
}

void BM_SlowRastrigin(benchmark::State& state) {
  const std::vector<double> x(kDimension, 1.234);
  for (auto _ : state) benchmark::DoNotOptimize(SlowRastrigin(x));
}
BENCHMARK(BM_SlowRastrigin)->Unit(benchmark::kMicrosecond);

// Runs the benchmark loop over run(), which returns one Dpso::Summary a call, and reports
// evals_per_s: evaluations over Minimize's own wall time, since real time, not CPU time, is what
// threading buys.
template <typename Run>
void CountEvaluations(benchmark::State& state, const Run& run) {
  std::int64_t evaluations = 0;
  double wall_s = 0.0;
  for (auto _ : state) {
    const Dpso::Summary summary = run();
    benchmark::DoNotOptimize(summary.best_value);
    evaluations += summary.evaluations;
    wall_s += summary.wall_s;
  }
  state.counters["evals_per_s"] = static_cast<double>(evaluations) / wall_s;
}

// Arg: num_threads.
void BM_DpsoEvaluationsPerSecond(benchmark::State& state) {
  Dpso::Problem problem;
  problem.lower.assign(kDimension, -5.12);
  problem.upper.assign(kDimension, 5.12);
  problem.is_integer.assign(kDimension, false);
  problem.objective = SlowRastrigin;
  Dpso::Options options;
  options.swarm_size = 40;
  options.max_iterations = 20;
  options.num_threads = static_cast<int>(state.range(0));
  CountEvaluations(state, [&] { return Dpso::Minimize(problem, options); });
}
BENCHMARK(BM_DpsoEvaluationsPerSecond)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Arg: num_threads. The 10 N swarm as `lt3b approx --no-polish` runs it (60 particles, the case's
// seed), cut to a few iterations.
void BM_SwarmEvaluationsPerSecond10N(benchmark::State& state) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.polish = false;
  options.dpso.max_iterations = 20;
  options.dpso.num_threads = static_cast<int>(state.range(0));
  const ApproxSolver solver(c, options);
  CountEvaluations(state, [&] {
    ApproxSolver::Summary summary;
    solver.Solve(&summary);
    return summary.swarm;
  });
}
BENCHMARK(BM_SwarmEvaluationsPerSecond10N)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lt3b::approx
