#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>

#include "cr3bp/case.h"
#include "indirect/min_time_system.h"
#include "indirect/min_time_variational.h"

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

}  // namespace
}  // namespace lt3b::indirect
