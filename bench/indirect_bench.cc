#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "indirect/min_time_system.h"
#include "indirect/min_time_variational.h"
#include "shooting/solution_io.h"

// One 1.8 TU (the 10 N transfer's duration) state-costate propagation from the GTO perigee at
// RKF78 1e-12, with and without the 14x14 STM: the unit of work of a shooting iteration. The
// costates are a fixed-seed random direction scaled to H = 0 whose extremal reaches 1.8 TU.

namespace lt3b::indirect {
namespace {

constexpr double kTf = 1.8;

struct Setup {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  MinTimeSystem system{c.engine(), c.mu};
  MinTimePropagator propagator{system, cr3bp::IntegratorOptions{}, c.units.lu_km};
  StateCostate y0;

  Setup() {
    std::mt19937_64 engine(1);
    std::normal_distribution<double> normal;
    for (;;) {
      y0 << c.initial, 1.0, Costate::Zero();
      for (int i = kLr; i <= kLm; ++i) y0[i] = normal(engine);
      y0.tail<7>().normalize();
      const double k = system.Hamiltonian(y0) - system.lambda0();
      if (!(k < 0.0)) continue;
      y0.tail<7>() *= -system.lambda0() / k;
      if (propagator.Propagate(y0, 0.0, kTf).status == PropagationStatus::kReachedEnd) break;
    }
  }
};

// Arg: 1 with the STM. Counters: accepted steps per propagation, and time per step.
void BM_StateCostatePropagation(benchmark::State& state) {
  static const Setup setup;
  const bool with_stm = state.range(0) != 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const Propagation run = with_stm ? setup.propagator.PropagateWithStm(setup.y0, 0.0, kTf)
                                     : setup.propagator.Propagate(setup.y0, 0.0, kTf);
    benchmark::DoNotOptimize(run.final_state);
    steps = run.steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_StateCostatePropagation)
    ->ArgName("stm")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// One evaluation of the STM propagation's right-hand side (y and a 14x14 Phi in, dy and dPhi
// out) at the perigee state-costate of Setup with a fixed-seed random Phi. Arg 0: as the
// propagation's StmSystem does it, Derivative plus the Jet Jacobian times Phi, dense; arg 1:
// MinTimeStmDerivative on A's block structure. The ratio of the two is the point: both run in
// one binary and one invocation, under the same load.
void BM_StmRightHandSide(benchmark::State& state) {
  static const Setup setup;
  const bool closed_form = state.range(0) != 0;
  std::array<double, kStmStateSize> y;
  Eigen::Map<StateCostate>(y.data()) = setup.y0;
  std::mt19937_64 engine(2);
  std::normal_distribution<double> normal;
  for (int i = kStateCostateSize; i < kStmStateSize; ++i) y[i] = normal(engine);
  std::array<double, kStmStateSize> dy;
  const MinTimeSystem& system = setup.system;
  for (auto _ : state) {
    benchmark::DoNotOptimize(y.data());
    if (closed_form) {
      MinTimeStmDerivative(system, y.data(), dy.data());
    } else {
      const Eigen::Map<const StateCostate> x(y.data());
      Eigen::Map<StateCostate>(dy.data()) = system.Derivative(x);
      const Eigen::Map<const Matrix14> phi(y.data() + kStateCostateSize);
      Eigen::Map<Matrix14>(dy.data() + kStateCostateSize).noalias() = system.Jacobian(x) * phi;
    }
    benchmark::DoNotOptimize(dy.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_StmRightHandSide)->ArgName("closed_form")->Arg(0)->Arg(1);

// The committed 10 N extremal (docs/10N/indirect_unconstrained.json), propagated over its tf with
// every accepted step recorded as the Python module's propagate() records it, and one Derivative
// and one Jacobian at its start: the C++ side of bench/python_overhead.py, which does the same
// through the module.
struct Extremal {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  MinTimeSystem system{c.engine(), c.mu};
  MinTimePropagator propagator{system, cr3bp::IntegratorOptions{}, c.units.lu_km};
  StateCostate y0;
  double tf = 0.0;

  Extremal() {
    const std::string path = std::string(LT3B_SOURCE_DIR) + "/docs/10N/indirect_unconstrained.json";
    const shooting::RecordedExtremal file =
        shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
    y0 << c.initial, 1.0, file.solution.lambda0;
    tf = file.solution.tf;
  }
};

void BM_ExtremalPropagation(benchmark::State& state) {
  static const Extremal extremal;
  std::int64_t steps = 0;
  // One buffer for every iteration, cleared: a fresh one per iteration grew to ~110 KiB and was
  // freed at its end, glibc gave the top of the heap back to the kernel (it trims past 128 KiB)
  // and the next iteration page-faulted it in again, a third of this benchmark's CPU time
  // (0.92 ms, 0.66 ms with MALLOC_TRIM_THRESHOLD_ raised). The Python call never paid that: a
  // process that has freed an mmap'd block (numpy's, the interpreter's) has glibc's threshold
  // raised above it. python/README.md has the measurements.
  std::vector<StateCostateArray> samples;
  cr3bp::Watch<StateCostateArray> watch;
  watch.observer = [&samples](double, const StateCostateArray& y) { samples.push_back(y); };
  for (auto _ : state) {
    samples.clear();
    const auto run = extremal.propagator.Run(extremal.y0, 0.0, extremal.tf, watch);
    benchmark::DoNotOptimize(samples.data());
    steps = run.steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_ExtremalPropagation)->Unit(benchmark::kMicrosecond);

void BM_ExtremalRightHandSide(benchmark::State& state) {
  static const Extremal extremal;
  const bool jacobian = state.range(0) != 0;
  StateCostate y = extremal.y0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(y.data());
    if (jacobian) {
      Matrix14 a = extremal.system.Jacobian(y);
      benchmark::DoNotOptimize(a.data());
    } else {
      StateCostate dy = extremal.system.Derivative(y);
      benchmark::DoNotOptimize(dy.data());
    }
  }
}
BENCHMARK(BM_ExtremalRightHandSide)->ArgName("jacobian")->Arg(0)->Arg(1);

}  // namespace
}  // namespace lt3b::indirect
