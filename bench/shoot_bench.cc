#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "indirect/costate_estimate.h"
#include "shooting/multiple_shooting.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/shooting_solver.h"

// The shoot from an approximate solution (the target: 10 N under 2 s of wall time): the
// costate estimate on the approximate trajectory, then the single or the multiple-shooting solve,
// from the stored files tests/data/<case>_seed1_approx.json (`lt3b approx --case <case> --seed 1`).
// Each run is one full solve; the counters say what it found. Wall time (the machines' cores are
// shared with Ceres' threads): read real_time.

namespace lt3b::shooting {
namespace {

struct Setup {
  cr3bp::Case c;
  approx::ApproxSolution approx;
};

// The approximate solution re-integrated as `lt3b shoot` does (app/options.cc Reintegrate).
const Setup& Load(const std::string& case_name) {
  static std::map<std::string, Setup> loaded;
  auto it = loaded.find(case_name);
  if (it != loaded.end()) return it->second;
  Setup s;
  s.c = cr3bp::BuiltinCase(case_name);
  const std::string path =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/" + case_name + "_seed1_approx.json";
  s.approx = approx::ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), s.c, path);
  return loaded.emplace(case_name, std::move(s)).first->second;
}

const char* CaseName(int index) { return index == 0 ? "10N" : "5N"; }

void Report(benchmark::State& state,
            const IndirectSolution& s,
            int iterations,
            double wall_s,
            const std::string& line) {
  state.counters["converged"] = s.converged ? 1.0 : 0.0;
  state.counters["iterations"] = iterations;
  state.counters["wall_per_iteration_s"] = iterations > 0 ? wall_s / iterations : 0.0;
  state.counters["tf"] = s.tf;
  state.counters["n_rev"] = s.reintegration.n_rev;
  state.counters["pos_err"] = s.reintegration.pos_err;
  state.counters["vel_err"] = s.reintegration.vel_err;
  state.counters["min_alt_earth_km"] = s.reintegration.min_altitude.earth_km;
  std::fprintf(stderr, "%s\n", line.c_str());
}

// Arg: the case (0: 10N, 1: 5N).
void BM_SingleShoot(benchmark::State& state) {
  const Setup& setup = Load(CaseName(state.range(0)));
  const ShootingSolver solver(ShootingProblem::FromCase(setup.c), ShootingSolver::Options{});
  for (auto _ : state) {
    const indirect::CostateGuess guess = indirect::EstimateCostates(
        setup.approx.trajectory, setup.c.engine(), setup.c.mu, setup.c.units.lu_km);
    ShootingSolver::Summary summary;
    const IndirectSolution s = solver.Solve(guess.lambda0, guess.tf, &summary);
    Report(state, s, summary.iterations, summary.wall_s, summary.BriefReport());
  }
}
BENCHMARK(BM_SingleShoot)
    ->ArgName("case")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// Args: the case (0: 10N, 1: 5N), K. iterations counts the multiple-shooting solve and its
// single-shooting finish; ms_iterations the first alone.
void BM_MultipleShoot(benchmark::State& state) {
  const Setup& setup = Load(CaseName(state.range(0)));
  MultipleShootingSolver::Options options;
  options.segments = static_cast<int>(state.range(1));
  const MultipleShootingSolver solver(ShootingProblem::FromCase(setup.c), options);
  for (auto _ : state) {
    const indirect::CostateGuess guess = indirect::EstimateCostates(
        setup.approx.trajectory, setup.c.engine(), setup.c.mu, setup.c.units.lu_km);
    MultipleShootingSolver::Summary summary;
    const IndirectSolution s =
        solver.Solve(guess.lambda0, guess.tf, setup.approx.trajectory, &summary);
    Report(state, s, summary.iterations, summary.wall_s, summary.BriefReport());
    state.counters["ms_iterations"] = summary.multiple->iterations;
    state.counters["ms_pos_err"] = summary.multiple->pos_err;
  }
}
BENCHMARK(BM_MultipleShoot)
    ->ArgNames({"case", "segments"})
    ->Args({0, 4})
    ->Args({0, 8})
    ->Args({1, 4})
    ->Args({1, 8})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// Issue 16's cost: `lt3b shoot --case 10N --from approx.json` (the stored seed-1 solution, the
// one docs/10N/approx.json holds) through the pipeline, with the case's 200 km bound (Arg 1: the
// unconstrained solve, then the continuation on the bound to its touch) and without it (Arg 0).
// Compare the two in one run; the target is at most three times the unconstrained wall time.
void BM_PipelineShoot10N(benchmark::State& state) {
  const Setup& setup = Load("10N");
  PipelineOptions options;
  options.altitude_bound = state.range(0) == 1;
  for (auto _ : state) {
    PipelineSummary summary;
    const IndirectSolution s = ShootFromThrustHistory(ShootingProblem::FromCase(setup.c),
                                                      setup.approx.trajectory,
                                                      setup.approx.n_rev,
                                                      options,
                                                      &summary);
    state.counters["touches"] = static_cast<double>(s.touches.size());
    Report(state, s, summary.record.iterations, summary.record.wall_s, summary.record.message);
  }
}
BENCHMARK(BM_PipelineShoot10N)
    ->ArgName("bound")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace lt3b::shooting
