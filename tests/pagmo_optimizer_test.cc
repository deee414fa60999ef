// Built only with -DLT3B_WITH_PAGMO=ON.
#include "approx/pagmo_optimizer.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"

namespace lt3b::approx {
namespace {

bool BitEqual(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (std::bit_cast<std::uint64_t>(a[j]) != std::bit_cast<std::uint64_t>(b[j])) return false;
  }
  return true;
}

Dpso::Options Budget(int population, int generations, std::uint64_t seed, int threads) {
  Dpso::Options budget;
  budget.swarm_size = population;
  budget.max_iterations = generations;
  budget.seed = seed;
  budget.num_threads = threads;
  return budget;
}

// A 4-D sphere centred at (1, -2, 0.5, 3) plus an integer n in [-3, 4] whose best value is 2.
Dpso::Problem MixedSphere() {
  Dpso::Problem problem;
  problem.lower = {-5.0, -5.0, -5.0, -5.0, -3.0};
  problem.upper = {5.0, 5.0, 5.0, 5.0, 4.0};
  problem.is_integer = {false, false, false, false, true};
  problem.objective = [](const std::vector<double>& x) {
    return std::pow(x[0] - 1.0, 2) + std::pow(x[1] + 2.0, 2) + std::pow(x[2] - 0.5, 2) +
           std::pow(x[3] - 3.0, 2) + std::pow(x[4] - 2.0, 2);
  };
  return problem;
}

// Rastrigin in 3-D plus an integer in [-4, 4]: many local minima, so runs diverge with the seed.
Dpso::Problem MixedRastrigin() {
  Dpso::Problem problem;
  problem.lower = {-5.12, -5.12, -5.12, -4.0};
  problem.upper = {5.12, 5.12, 5.12, 4.0};
  problem.is_integer = {false, false, false, true};
  problem.objective = [](const std::vector<double>& x) {
    double sum = 10.0 * static_cast<double>(x.size());
    for (double xi : x) sum += xi * xi - 10.0 * std::cos(2.0 * std::numbers::pi * xi);
    return sum;
  };
  return problem;
}

std::string MinimizeError(Optimizer o, const Dpso::Problem& problem, const Dpso::Options& budget) {
  try {
    PagmoMinimize(o, problem, budget);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class PagmoOptimizerTest : public ::testing::TestWithParam<Optimizer> {};

// 20 x 101 evaluations. Random search would end near 1: 2020 uniform points in the 10^4 box come
// within a radius ~1 of the centre (pi^2 r^4 / 2 of volume each 1/2020 of the box). Each optimiser
// must beat that a hundred times over, and find the integer.
TEST_P(PagmoOptimizerTest, FindsTheMixedSphereOptimum) {
  constexpr double kValueTolerance = 1e-2;
  const Dpso::Summary summary = PagmoMinimize(GetParam(), MixedSphere(), Budget(20, 100, 1, 1));
  EXPECT_LT(summary.best_value, kValueTolerance) << summary.message;
  EXPECT_EQ(summary.best_x[4], 2.0);
}

// Every point the objective sees is in the box with its integer integral, the extreme integers
// included (the half-unit margins of the relaxation); the reported best is a re-evaluation's
// value; the log has one entry per generation and never worsens.
TEST_P(PagmoOptimizerTest, BestIsInsideTheBoxWithTheObjectivesValue) {
  constexpr int kPopulation = 12;
  constexpr int kGenerations = 30;
  Dpso::Problem problem = MixedRastrigin();
  const Dpso::Problem plain = problem;
  std::vector<std::vector<double>> seen;
  problem.objective = [&](const std::vector<double>& x) {
    seen.push_back(x);  // one thread: no lock
    return plain.objective(x);
  };
  const Dpso::Summary s =
      PagmoMinimize(GetParam(), problem, Budget(kPopulation, kGenerations, 3, 1));
  EXPECT_EQ(s.evaluations, kPopulation * (kGenerations + 1));
  EXPECT_EQ(static_cast<std::int64_t>(seen.size()), s.evaluations);
  bool lowest = false;
  bool highest = false;
  for (const std::vector<double>& x : seen) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      ASSERT_GE(x[j], problem.lower[j]) << "coordinate " << j;
      ASSERT_LE(x[j], problem.upper[j]) << "coordinate " << j;
    }
    ASSERT_EQ(x[3], std::round(x[3]));
    ASSERT_FALSE(std::signbit(x[3]) && x[3] == 0.0) << "-0 evaluated";
    lowest = lowest || x[3] == problem.lower[3];
    highest = highest || x[3] == problem.upper[3];
  }
  EXPECT_TRUE(lowest && highest);
  EXPECT_EQ(plain.objective(s.best_x), s.best_value);
  ASSERT_EQ(s.log.size(), static_cast<std::size_t>(kGenerations + 1));
  EXPECT_EQ(s.iterations, kGenerations);
  for (std::size_t k = 0; k < s.log.size(); ++k) {
    EXPECT_EQ(s.log[k].iteration, static_cast<int>(k));
    EXPECT_EQ(s.log[k].evaluations, kPopulation * static_cast<std::int64_t>(k + 1));
    if (k > 0) {
      EXPECT_LE(s.log[k].best_value, s.log[k - 1].best_value) << "entry " << k;
    }
  }
  EXPECT_EQ(s.log.back().best_value, s.best_value);
  EXPECT_EQ(s.log.back().best_x, s.best_x);
  EXPECT_EQ(s.message, "Ran 30 generations of pagmo::" + OptimizerName(GetParam()));
}

TEST_P(PagmoOptimizerTest, SameSeedGivesABitIdenticalLogOnOneAndTwoThreads) {
  const Dpso::Summary one = PagmoMinimize(GetParam(), MixedRastrigin(), Budget(16, 40, 7, 1));
  const Dpso::Summary two = PagmoMinimize(GetParam(), MixedRastrigin(), Budget(16, 40, 7, 2));
  const Dpso::Summary other = PagmoMinimize(GetParam(), MixedRastrigin(), Budget(16, 40, 8, 1));
  EXPECT_EQ(one.num_threads, 1);
  EXPECT_EQ(two.num_threads, 2);
  EXPECT_EQ(one.seed, 7u);
  ASSERT_EQ(one.log.size(), two.log.size());
  bool differ = false;
  for (std::size_t k = 0; k < one.log.size(); ++k) {
    ASSERT_TRUE(BitEqual({one.log[k].best_value}, {two.log[k].best_value})) << "entry " << k;
    ASSERT_TRUE(BitEqual(one.log[k].best_x, two.log[k].best_x)) << "entry " << k;
    differ = differ || !BitEqual(one.log[k].best_x, other.log[k].best_x);
  }
  EXPECT_TRUE(differ) << "seed 8 gave seed 7's log";
}

// Individual 0 is initial_positions[0], clamped to the box and rounded, and is evaluated first.
TEST_P(PagmoOptimizerTest, InitialPositionsAreClampedRoundedAndEvaluatedFirst) {
  Dpso::Problem problem = MixedSphere();
  const Dpso::Problem plain = problem;
  std::vector<std::vector<double>> seen;
  problem.objective = [&](const std::vector<double>& x) {
    seen.push_back(x);  // one thread: no lock
    return plain.objective(x);
  };
  problem.initial_positions = {{1.0, -2.0, 0.5, 9.0, 1.6}};
  const Dpso::Summary s = PagmoMinimize(GetParam(), problem, Budget(8, 0, 1, 1));
  ASSERT_EQ(seen.size(), 8u);
  EXPECT_EQ(seen[0], (std::vector<double>{1.0, -2.0, 0.5, 5.0, 2.0}));
  ASSERT_EQ(s.log.size(), 1u);
  EXPECT_LE(s.log[0].best_value, 4.0);  // (5 - 3)^2, or better from a random individual
}

// MinimumPopulation is no lower than pagmo's own checks, which would throw from evolve.
TEST_P(PagmoOptimizerTest, RunsAtItsMinimumPopulationAndRefusesBelow) {
  const int minimum = MinimumPopulation(GetParam());
  EXPECT_EQ(PagmoMinimize(GetParam(), MixedSphere(), Budget(minimum, 3, 1, 1)).evaluations,
            4 * minimum);
  if (minimum > 2) {
    EXPECT_EQ(MinimizeError(GetParam(), MixedSphere(), Budget(minimum - 1, 3, 1, 1)),
              "PagmoMinimize: " + OptimizerName(GetParam()) +
                  " needs Dpso::Options::swarm_size >= " + std::to_string(minimum) + ", got " +
                  std::to_string(minimum - 1));
  }
}

TEST_P(PagmoOptimizerTest, ObjectiveExceptionIsRethrown) {
  Dpso::Problem problem = MixedSphere();
  problem.objective = [](const std::vector<double>&) -> double {
    throw std::runtime_error("objective failed");
  };
  EXPECT_THROW(PagmoMinimize(GetParam(), problem, Budget(10, 2, 1, 2)), std::runtime_error);
}

// The solver's swarm through each optimiser on the 10 N objective: its best point re-evaluates to
// the reported value, inside the case's box, at the DPSO's budget.
TEST_P(PagmoOptimizerTest, ApproxSolverRunsItOnTheCaseObjective) {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  c.approx.swarm_size = 8;
  c.approx.iterations = 3;
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.optimizer = GetParam();
  options.polish = false;
  options.dpso.num_threads = 1;
  const ApproxSolver solver(c, options);
  ApproxSolver::Summary summary;
  const ApproxSolution s = solver.Solve(&summary);
  EXPECT_EQ(summary.optimizer, GetParam());
  EXPECT_EQ(summary.swarm.evaluations, 8 * 4);
  EXPECT_GE(s.tf, (*c.approx.tf_bounds)[0]);
  EXPECT_LE(s.tf, (*c.approx.tf_bounds)[1]);
  EXPECT_GE(s.n_rev, (*c.approx.nrev_bounds)[0]);
  EXPECT_LE(s.n_rev, (*c.approx.nrev_bounds)[1]);
  std::vector<double> x = {static_cast<double>(s.n_rev), s.tf};
  const std::vector<double> coefficients = s.law.Coefficients();
  x.insert(x.end(), coefficients.begin(), coefficients.end());
  EXPECT_EQ(solver.Objective(x), summary.swarm.best_value);
}

INSTANTIATE_TEST_SUITE_P(Pagmo,
                         PagmoOptimizerTest,
                         ::testing::Values(Optimizer::kPsoGen, Optimizer::kSade, Optimizer::kCmaes),
                         [](const ::testing::TestParamInfo<Optimizer>& param) {
                           return OptimizerName(param.param);
                         });

TEST(PagmoOptimizerErrorsTest, DpsoIsNotAPagmoOptimizer) {
  EXPECT_EQ(MinimizeError(Optimizer::kDpso, MixedSphere(), Budget(10, 1, 1, 1)),
            "PagmoMinimize: the optimizer must be pso_gen, sade or cmaes, got dpso");
}

TEST(PagmoOptimizerErrorsTest, TooManyInitialPositions) {
  Dpso::Problem problem = MixedSphere();
  problem.initial_positions.assign(9, std::vector<double>(5, 0.0));
  EXPECT_EQ(MinimizeError(Optimizer::kSade, problem, Budget(8, 1, 1, 1)),
            "PagmoMinimize: Dpso::Problem::initial_positions must have at most "
            "Dpso::Options::swarm_size (8) entries, got 9");
}

}  // namespace
}  // namespace lt3b::approx
