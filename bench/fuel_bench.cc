#include <benchmark/benchmark.h>

#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/fuel_shooting.h"
#include "shooting/solution_io.h"

// Minimum fuel (the target: the 10 N 1.1 tf_min homotopy from the minimum-time extremal
// under 30 s on this machine). From docs/10N/indirect_unconstrained.json (N_rev 5) and its fuel
// solution docs/10N/fuel/fuel.json: one residual evaluation (with and without the Jacobian,
// smoothed and bang-bang), the bang-bang Newton from a 1e-7 perturbation of the solution, and the
// whole homotopy. Read real_time (the machine's cores are shared).

namespace lt3b::shooting {
namespace {

struct Setup {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  ShootingProblem problem;
  indirect::Costate min_time = indirect::Costate::Zero();
  double tf_min = 0.0;
  indirect::Costate fuel = indirect::Costate::Zero();
  double tf = 0.0;
};

const Setup& Load() {
  static const Setup setup = [] {
    Setup s;
    s.problem = ShootingProblem::FromCase(s.c);
    const std::string mt = std::string(LT3B_SOURCE_DIR) + "/docs/10N/indirect_unconstrained.json";
    const RecordedExtremal f = IndirectSolutionFromJson(json_io::Parse(ReadFile(mt), mt), s.c, mt);
    s.min_time = f.solution.lambda0;
    s.tf_min = f.solution.tf;
    const std::string fu = std::string(LT3B_SOURCE_DIR) + "/docs/10N/fuel/fuel.json";
    const json_io::Json j = json_io::Parse(ReadFile(fu), fu);
    for (int i = 0; i < 7; ++i) s.fuel[i] = j.at("lambda0").at(i).get<double>();
    s.tf = j.at("tf").get<double>();
    return s;
  }();
  return setup;
}

void BM_FuelEvaluate(benchmark::State& state) {
  const Setup& s = Load();
  const double eps = state.range(0) == 0 ? 0.0 : 1e-2;
  const bool jacobian = state.range(1) != 0;
  const cr3bp::IntegratorOptions o = FuelOptions{}.propagation;
  for (auto _ : state) {
    const FuelEvaluation e = EvaluateFuel(s.problem, o, s.fuel, s.tf, eps, jacobian);
    benchmark::DoNotOptimize(e.residual);
    state.counters["switches"] = e.switches;
  }
}
BENCHMARK(BM_FuelEvaluate)
    ->ArgNames({"smoothed", "jacobian"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FuelBangBangNewton(benchmark::State& state) {
  const Setup& s = Load();
  for (auto _ : state) {
    FuelSummary summary;
    const FuelSolution sol =
        SolveBangBang(s.problem, s.fuel * (1.0 + 1e-7), s.tf, FuelOptions{}, &summary);
    state.counters["converged"] = sol.converged;
    state.counters["iterations"] = summary.stages.empty() ? 0 : summary.stages.back().points;
  }
}
BENCHMARK(BM_FuelBangBangNewton)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FuelHomotopy(benchmark::State& state) {
  const Setup& s = Load();
  for (auto _ : state) {
    FuelSummary summary;
    const FuelSolution sol = SolveFuelFromMinimumTime(
        s.problem, s.min_time, s.tf_min, 1.1 * s.tf_min, FuelOptions{}, &summary);
    state.counters["converged"] = sol.converged;
    state.counters["evaluations"] = [&] {
      int n = 0;
      for (const FuelStage& st : summary.stages) n += st.evaluations;
      return n;
    }();
    state.counters["m_p"] = 1.0 - sol.reintegration.m_final;
  }
}
BENCHMARK(BM_FuelHomotopy)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace lt3b::shooting
