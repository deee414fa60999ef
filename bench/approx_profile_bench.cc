// The approximate stage's unit costs at 10, 5, 2 and 1 N (the 1 N case is 10 N at 1 N, as
// `lt3b verify --case 10N --thrust-n 1` runs it): one swarm evaluation at the swarm's tolerances,
// its steps per revolution, and how far its penalty J lies from the one at the polish's 1e-13
// (what the ranking may lose); one linearisation of the polish at the case's orders and at raised
// ones. The whole stage's split (swarm, screening, each polish level) is what `lt3b approx`
// prints; bench/README.md has both for the committed cases.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "approx/approx_solver.h"
#include "approx/search_bounds.h"
#include "cr3bp/case.h"

namespace lt3b::approx {
namespace {

cr3bp::Case CaseOf(int thrust_n) {
  if (thrust_n == 1) return cr3bp::CaseAtThrust(cr3bp::BuiltinCase("10N"), 1.0, "thrust");
  return cr3bp::BuiltinCase(std::to_string(thrust_n) + "N");
}

// The transverse spiral's law (delta 0, phi pi / 2) of the case's orders over the spiral's time:
// a decision of the swarm's box with the revolutions the fast families have.
std::vector<double> SpiralDecision(const cr3bp::Case& c, int order_delta, int order_phi) {
  const TransverseSpiral spiral = TransverseThrustSpiral(c);
  std::vector<double> d(2 + 2 * order_delta + 1 + 2 * order_phi + 1, 0.0);
  d[0] = std::floor(spiral.turns);
  d[1] = spiral.t;
  d[2 + 2 * order_delta + 1] = std::numbers::pi;
  return d;
}

// {thrust N, -log10 of the swarm's tolerance}.
void BM_SwarmEvaluation(benchmark::State& state) {
  const cr3bp::Case c = CaseOf(static_cast<int>(state.range(0)));
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.swarm_propagation =
      PolarIntegratorOptions(std::pow(10.0, -static_cast<double>(state.range(1))));
  options.swarm_steps_per_revolution = 0;
  const ApproxSolver solver(c, options);
  ApproxSolver::Options exact_options = options;
  exact_options.swarm_propagation = options.polish_propagation;
  const ApproxSolver exact(c, exact_options);
  const std::vector<double> decision = SpiralDecision(c, options.order_delta, options.order_phi);
  FourierLaw law(options.order_delta, options.order_phi);
  law.SetCoefficients(decision.data() + 2);
  const PolarPropagation p =
      PolarPropagator(c.engine(), c.mu, c.units.lu_km, options.swarm_propagation)
          .Propagate(law, decision[1], solver.initial_polar(), false);
  state.SetLabel(c.name + ", " + std::string(ToString(p.status)));
  for (auto _ : state) benchmark::DoNotOptimize(solver.Objective(decision));
  const double turns = (p.final_state[1] - solver.initial_polar()[1]) / (2.0 * std::numbers::pi);
  state.counters["steps"] = static_cast<double>(p.steps);
  state.counters["rejected"] = static_cast<double>(p.rejected_steps);
  state.counters["steps_per_rev"] = static_cast<double>(p.steps + p.rejected_steps) / turns;
  state.counters["J_error"] = std::abs(solver.Objective(decision) - exact.Objective(decision));
}
BENCHMARK(BM_SwarmEvaluation)
    ->ArgsProduct({{10, 5, 2, 1}, {9, 7, 6, 5}})
    ->Unit(benchmark::kMicrosecond);

// Spearman's rank correlation of two samples without ties.
double RankCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(
        order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
    return r;
  };
  const std::vector<double> ra = ranks(a);
  const std::vector<double> rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double d2 = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d2 += (ra[k] - rb[k]) * (ra[k] - rb[k]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
}

// Decisions of the swarm's box near the transverse spiral: every coefficient and tf moved
// uniformly by up to a tenth of its range, N_rev anywhere in the box; the region where the swarm
// ranks finished trajectories against each other.
std::vector<std::vector<double>> DecisionsNearSpiral(const cr3bp::Case& c,
                                                     const ApproxSolver& solver,
                                                     int count) {
  const ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  const std::vector<double> spiral = SpiralDecision(c, options.order_delta, options.order_phi);
  const SearchBounds& box = solver.search_bounds();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::vector<double>> out;
  for (int k = 0; k < count; ++k) {
    std::vector<double> d = spiral;
    d[0] = box.n_rev[0] + k % (box.n_rev[1] - box.n_rev[0] + 1);
    d[1] *= 1.0 + 0.1 * unit(rng);
    for (std::size_t i = 2; i < d.size(); ++i) d[i] += 0.1 * c.approx.harmonic_bound * unit(rng);
    out.push_back(std::move(d));
  }
  return out;
}

// {thrust N, RK4 steps per revolution}: the swarm's regularised fixed-step propagation
// (PolarPropagator::PropagateRegularized): one evaluation's time, its J_error as above, and over
// 120 decisions near the spiral the rank correlation of its penalties with the polish
// tolerance's (rank_agreement) and the largest penalty difference among the finished ones.
void BM_SwarmEvaluationRegularized(benchmark::State& state) {
  const cr3bp::Case c = CaseOf(static_cast<int>(state.range(0)));
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.swarm_steps_per_revolution = static_cast<int>(state.range(1));
  const ApproxSolver solver(c, options);
  ApproxSolver::Options exact_options = options;
  exact_options.swarm_steps_per_revolution = 0;
  exact_options.swarm_propagation = options.polish_propagation;
  const ApproxSolver exact(c, exact_options);
  const std::vector<double> decision = SpiralDecision(c, options.order_delta, options.order_phi);
  for (auto _ : state) benchmark::DoNotOptimize(solver.Objective(decision));
  std::vector<double> fast, slow;
  double worst = 0.0;
  for (const std::vector<double>& d : DecisionsNearSpiral(c, solver, 120)) {
    fast.push_back(solver.Objective(d));
    slow.push_back(exact.Objective(d));
    if (slow.back() < options.failure_penalty)
      worst = std::max(worst, std::abs(fast.back() - slow.back()));
  }
  state.SetLabel(c.name);
  state.counters["J_error"] = std::abs(solver.Objective(decision) - exact.Objective(decision));
  state.counters["rank_agreement"] = RankCorrelation(fast, slow);
  state.counters["max_J_difference"] = worst;
}
BENCHMARK(BM_SwarmEvaluationRegularized)
    ->ArgsProduct({{10, 5, 2, 1}, {8, 12, 16, 24}})
    ->Unit(benchmark::kMicrosecond);

// {thrust N, the case's orders multiplied by 1.5 (rounded up) this many times}: one propagation
// with sensitivities at the polish's Jacobian tolerance; an exact Hessian costs one per unknown
// (the counter).
void BM_PolishLinearization(benchmark::State& state) {
  const cr3bp::Case c = CaseOf(static_cast<int>(state.range(0)));
  const ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  const ApproxSolver solver(c, options);
  std::array<int, 2> orders = {options.order_delta, options.order_phi};
  for (int k = 0; k < state.range(1); ++k) {
    for (int& order : orders) order = static_cast<int>(std::ceil(1.5 * order));
  }
  const std::vector<double> decision = SpiralDecision(c, orders[0], orders[1]);
  FourierLaw law(orders[0], orders[1]);
  law.SetCoefficients(decision.data() + 2);
  const PolarPropagator propagator(
      c.engine(), c.mu, c.units.lu_km, options.sensitivity_propagation);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        propagator.Propagate(law, decision[1], solver.initial_polar(), true).final_state);
  }
  state.SetLabel(c.name + " orders (" + std::to_string(orders[0]) + ", " +
                 std::to_string(orders[1]) + ")");
  state.counters["unknowns"] = static_cast<double>(1 + law.size());
}
BENCHMARK(BM_PolishLinearization)
    ->ArgsProduct({{10, 5, 2, 1},
                   {0, 2, 4}})  // (5, 8) -> (12, 18) -> (27, 41); (5, 9) -> (12, 21) -> (27, 48)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lt3b::approx
