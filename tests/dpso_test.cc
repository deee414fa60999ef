#include "approx/dpso.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace lt3b::approx {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Sphere(const std::vector<double>& x) {
  double sum = 0.0;
  for (double xi : x) sum += xi * xi;
  return sum;
}

double Rosenbrock(const std::vector<double>& x) {
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

double Rastrigin(const std::vector<double>& x) {
  double sum = 10.0 * static_cast<double>(x.size());
  for (double xi : x) sum += xi * xi - 10.0 * std::cos(2.0 * std::numbers::pi * xi);
  return sum;
}

Dpso::Problem ContinuousProblem(int dimension,
                                double bound,
                                std::function<double(const std::vector<double>&)> f) {
  Dpso::Problem problem;
  problem.lower.assign(dimension, -bound);
  problem.upper.assign(dimension, bound);
  problem.is_integer.assign(dimension, false);
  problem.objective = std::move(f);
  return problem;
}

// The message Minimize throws, or "" if it does not throw std::invalid_argument.
std::string MinimizeError(const Dpso::Problem& problem, const Dpso::Options& options) {
  try {
    Dpso::Minimize(problem, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Options for the tests of what is found rather than how: their results do not depend on the
// thread count (SameSeedGivesABitIdenticalLogOnOneAndTwoThreads), and on a loaded machine the
// OpenMP fork-join of each of 300 iterations around a microsecond objective can cost milliseconds.
Dpso::Options OneThread() {
  Dpso::Options options;
  options.num_threads = 1;
  return options;
}

bool BitEqual(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool BitEqual(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (!BitEqual(a[j], b[j])) return false;
  }
  return true;
}

TEST(DpsoTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(Dpso::Options{}.IsValid(&error)) << error;
  EXPECT_TRUE(ContinuousProblem(2, 1.0, Sphere).IsValid(&error)) << error;
}

struct BadOptions {
  std::function<void(Dpso::Options*)> spoil;
  std::string message;
};

class DpsoBadOptionsTest : public testing::TestWithParam<BadOptions> {};

TEST_P(DpsoBadOptionsTest, IsInvalidAndMinimizeThrowsTheMessage) {
  Dpso::Options options;
  GetParam().spoil(&options);
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, GetParam().message);
  EXPECT_EQ(MinimizeError(ContinuousProblem(2, 1.0, Sphere), options), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    EachField,
    DpsoBadOptionsTest,
    testing::Values(
        BadOptions{[](Dpso::Options* o) { o->swarm_size = 1; },
                   "Dpso::Options::swarm_size must be >= 2, got 1"},
        BadOptions{[](Dpso::Options* o) { o->max_iterations = -1; },
                   "Dpso::Options::max_iterations must be >= 0, got -1"},
        BadOptions{[](Dpso::Options* o) { o->inertia_start = 1.5; },
                   "Dpso::Options::inertia_start must be in [0, 1], got 1.5"},
        BadOptions{[](Dpso::Options* o) { o->inertia_end = kNaN; },
                   "Dpso::Options::inertia_end must be in [0, 1], got nan"},
        BadOptions{[](Dpso::Options* o) { o->cognitive = -0.5; },
                   "Dpso::Options::cognitive must be finite and >= 0, got -0.5"},
        BadOptions{[](Dpso::Options* o) { o->social = kInf; },
                   "Dpso::Options::social must be finite and >= 0, got inf"},
        BadOptions{[](Dpso::Options* o) { o->max_velocity_fraction = 0.0; },
                   "Dpso::Options::max_velocity_fraction must be in (0, 1], got 0"},
        BadOptions{[](Dpso::Options* o) { o->integer_mutation_probability = 1.25; },
                   "Dpso::Options::integer_mutation_probability must be in [0, 1], got 1.25"},
        BadOptions{[](Dpso::Options* o) { o->stall_iterations = -3; },
                   "Dpso::Options::stall_iterations must be >= 0, got -3"},
        BadOptions{[](Dpso::Options* o) { o->stall_tolerance = -1e-9; },
                   "Dpso::Options::stall_tolerance must be finite and >= 0, got -1e-09"},
        BadOptions{[](Dpso::Options* o) { o->num_threads = -1; },
                   "Dpso::Options::num_threads must be >= 0, got -1"}));

struct BadProblem {
  std::function<void(Dpso::Problem*)> spoil;
  std::string message;
};

class DpsoBadProblemTest : public testing::TestWithParam<BadProblem> {};

TEST_P(DpsoBadProblemTest, IsInvalidAndMinimizeThrowsTheMessage) {
  Dpso::Problem problem = ContinuousProblem(2, 1.0, Sphere);
  GetParam().spoil(&problem);
  std::string error;
  EXPECT_FALSE(problem.IsValid(&error));
  EXPECT_EQ(error, GetParam().message);
  EXPECT_EQ(MinimizeError(problem, Dpso::Options{}), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    EachField,
    DpsoBadProblemTest,
    testing::Values(
        BadProblem{[](Dpso::Problem* p) { p->lower.clear(); },
                   "Dpso::Problem::lower must not be empty"},
        BadProblem{[](Dpso::Problem* p) { p->upper.push_back(1.0); },
                   "Dpso::Problem::upper must have the size of lower (2), got 3"},
        BadProblem{[](Dpso::Problem* p) { p->is_integer.pop_back(); },
                   "Dpso::Problem::is_integer must have the size of lower (2), got 1"},
        BadProblem{[](Dpso::Problem* p) { p->lower[1] = -kInf; },
                   "Dpso::Problem::lower[1] must be finite, got -inf"},
        BadProblem{[](Dpso::Problem* p) { p->upper[0] = kNaN; },
                   "Dpso::Problem::upper[0] must be finite, got nan"},
        BadProblem{[](Dpso::Problem* p) { p->lower[1] = 2.0; },
                   "Dpso::Problem::lower[1] must be <= upper[1] (1), got 2"},
        BadProblem{
            [](Dpso::Problem* p) {
              p->lower[0] = 0.2;
              p->upper[0] = 0.8;
              p->is_integer[0] = true;
            },
            "Dpso::Problem::lower[0] and upper[0] must enclose an integer since is_integer[0] "
            "is set, got [0.2, 0.8]"},
        BadProblem{[](Dpso::Problem* p) { p->objective = nullptr; },
                   "Dpso::Problem::objective must be set"},
        BadProblem{[](Dpso::Problem* p) {
                     p->initial_positions = {{0.0, 0.0}, {0.5}};
                   },
                   "Dpso::Problem::initial_positions[1] must have the size of lower (2), got 1"},
        BadProblem{[](Dpso::Problem* p) {
                     p->initial_positions = {{0.0, kNaN}};
                   },
                   "Dpso::Problem::initial_positions[0][1] must be finite, got nan"}));

TEST(DpsoTest, MoreInitialPositionsThanParticlesThrows) {
  Dpso::Problem problem = ContinuousProblem(1, 1.0, Sphere);
  problem.initial_positions = {{0.0}, {0.1}, {0.2}};
  Dpso::Options options;
  options.swarm_size = 2;
  EXPECT_EQ(MinimizeError(problem, options),
            "Dpso::Problem::initial_positions must have at most Dpso::Options::swarm_size (2) "
            "entries, got 3");
}

TEST(DpsoTest, SummaryBeforeMinimizeSaysSo) {
  const Dpso::Summary summary;
  EXPECT_FALSE(summary.ran);
  EXPECT_EQ(summary.termination, Dpso::Termination::kNotRun);
  EXPECT_EQ(summary.BriefReport(), "Dpso: Minimize was not called");
}

// De Jong's sphere, minimum 0 at the origin (closed form). The defaults reach 2e-18 with seed 1 and
// 2e-15 at worst over seeds 1 to 200; 1e-10 leaves five orders of margin for a change of seed.
TEST(DpsoTest, FindsTheSphereMinimum) {
  constexpr double kValueTolerance = 1e-10;
  constexpr double kPositionTolerance = 1e-5;  // sqrt(kValueTolerance): f is quadratic
  const Dpso::Summary summary = Dpso::Minimize(ContinuousProblem(5, 5.12, Sphere), OneThread());
  EXPECT_TRUE(summary.ran);
  EXPECT_EQ(summary.termination, Dpso::Termination::kMaxIterations);
  EXPECT_LT(summary.best_value, kValueTolerance) << summary.BriefReport();
  for (double xi : summary.best_x) EXPECT_NEAR(xi, 0.0, kPositionTolerance);
  EXPECT_EQ(summary.BriefReport().rfind("Dpso: best value ", 0), 0u) << summary.BriefReport();
}

// Rosenbrock's function, problem 1 of Moré, Garbow and Hillstrom, "Testing unconstrained
// optimization software", ACM TOMS 7 (1981): minimum 0 at (1, 1), at the end of a curved valley.
TEST(DpsoTest, FindsTheRosenbrockMinimum) {
  // The defaults reach 2e-9 with seed 1 and 2e-8 at worst over seeds 1 to 200.
  constexpr double kValueTolerance = 1e-6;
  // Along the valley floor f ~ (x - 1)^2 and y - 1 ~ 2 (x - 1), so |x - 1| <= sqrt(1e-6) = 1e-3
  // and |y - 1| <= 2e-3; 3e-3 covers both.
  constexpr double kPositionTolerance = 3e-3;
  const Dpso::Summary summary =
      Dpso::Minimize(ContinuousProblem(2, 2.048, Rosenbrock), OneThread());
  EXPECT_LT(summary.best_value, kValueTolerance) << summary.BriefReport();
  EXPECT_NEAR(summary.best_x[0], 1.0, kPositionTolerance);
  EXPECT_NEAR(summary.best_x[1], 1.0, kPositionTolerance);
}

// f = (x1 - n1/2)^2 + (x2 + 0.5)^2 + (n1 - 2.6)^2 + (n2 + 1.3)^2 + (n3 - 0.8)^2, x continuous,
// n integer, n3 binary. Closed form: n* = (3, -1, 1) are the integers nearest to the unconstrained
// minimisers, then x* = (1.5, -0.5), and f* = 0.4^2 + 0.3^2 + 0.2^2 = 0.29. The continuous
// relaxation's minimum (0) is not admissible, so this fails if integers are not enforced.
// Twenty seeds, because the failure this guards against is seed-dependent: without the integer
// mutation, seeds 6 and 13 (30 of seeds 1 to 200) froze the binary n3 at 0, for f = 0.89.
TEST(DpsoTest, FindsTheMixedIntegerMinimumOnIntegersForEverySeed) {
  constexpr int kSeeds = 20;
  constexpr double kOptimum = 0.29;
  constexpr double kValueTolerance = 1e-9;     // above the rounding of 0.29, far below a unit step
  constexpr double kPositionTolerance = 1e-4;  // ~sqrt(kValueTolerance): f is quadratic in x
  Dpso::Problem problem;
  problem.lower = {-5.0, -5.0, 0.0, -5.0, 0.0};
  problem.upper = {5.0, 5.0, 10.0, 5.0, 1.0};
  problem.is_integer = {false, false, true, true, true};
  problem.objective = [](const std::vector<double>& x) {
    return std::pow(x[0] - x[2] / 2.0, 2) + std::pow(x[1] + 0.5, 2) + std::pow(x[2] - 2.6, 2) +
           std::pow(x[3] + 1.3, 2) + std::pow(x[4] - 0.8, 2);
  };
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Dpso::Options options = OneThread();
    options.seed = seed;
    const Dpso::Summary summary = Dpso::Minimize(problem, options);
    EXPECT_NEAR(summary.best_value, kOptimum, kValueTolerance) << summary.BriefReport();
    EXPECT_NEAR(summary.best_x[0], 1.5, kPositionTolerance);
    EXPECT_NEAR(summary.best_x[1], -0.5, kPositionTolerance);
    EXPECT_EQ(summary.best_x[2], 3.0);
    EXPECT_EQ(summary.best_x[3], -1.0);
    EXPECT_EQ(summary.best_x[4], 1.0);
    for (const Dpso::IterationLog& entry : summary.log) {
      for (int j = 2; j < 5; ++j) {
        ASSERT_EQ(entry.best_x[j], std::round(entry.best_x[j])) << "iteration " << entry.iteration;
        ASSERT_FALSE(std::signbit(entry.best_x[j]) && entry.best_x[j] == 0.0) << "-0 logged";
        ASSERT_GE(entry.best_x[j], problem.lower[j]);
        ASSERT_LE(entry.best_x[j], problem.upper[j]);
      }
    }
  }
}

// Integer bounds need not be integers: n in [-2.5, 1.7] means n in {-2, ..., 1}.
TEST(DpsoTest, IntegerVariablesStayInsideFractionalBounds) {
  Dpso::Problem problem;
  problem.lower = {-2.5};
  problem.upper = {1.7};
  problem.is_integer = {true};
  problem.objective = [](const std::vector<double>& x) {
    EXPECT_TRUE(x[0] == -2.0 || x[0] == -1.0 || x[0] == 0.0 || x[0] == 1.0) << x[0];
    return -x[0];
  };
  Dpso::Options options = OneThread();  // the objective asserts: keep gtest's reports serial
  options.swarm_size = 4;
  options.max_iterations = 20;
  EXPECT_EQ(Dpso::Minimize(problem, options).best_x[0], 1.0);
}

// Particle 0 starts at initial_positions[0] clamped and rounded: here onto the optimum.
TEST(DpsoTest, InitialPositionsAreClampedRoundedAndEvaluatedFirst) {
  Dpso::Problem problem;
  problem.lower = {-1.0, 0.0};
  problem.upper = {1.0, 5.0};
  problem.is_integer = {false, true};
  problem.objective = [](const std::vector<double>& x) {
    return std::pow(x[0] - 1.0, 2) + std::pow(x[1] - 3.0, 2);
  };
  problem.initial_positions = {{10.0, 2.6}};
  Dpso::Options options = OneThread();
  options.max_iterations = 0;
  const Dpso::Summary summary = Dpso::Minimize(problem, options);
  ASSERT_EQ(summary.log.size(), 1u);
  EXPECT_EQ(summary.log[0].best_value, 0.0);
  EXPECT_EQ(summary.log[0].best_x, (std::vector<double>{1.0, 3.0}));
}

Dpso::Summary RastriginRun(std::uint64_t seed, int num_threads) {
  Dpso::Options options;
  options.swarm_size = 20;
  options.max_iterations = 100;
  options.seed = seed;
  options.num_threads = num_threads;
  Dpso::Problem problem = ContinuousProblem(3, 5.12, Rastrigin);
  problem.lower.push_back(-4.0);
  problem.upper.push_back(4.0);
  problem.is_integer.push_back(true);
  return Dpso::Minimize(problem, options);
}

TEST(DpsoTest, SameSeedGivesABitIdenticalLogOnOneAndTwoThreads) {
  const Dpso::Summary one = RastriginRun(7, 1);
  const Dpso::Summary two = RastriginRun(7, 2);
  EXPECT_EQ(one.num_threads, 1);
  EXPECT_EQ(two.num_threads, 2);
  EXPECT_EQ(one.seed, 7u);
  ASSERT_EQ(one.log.size(), two.log.size());
  for (std::size_t k = 0; k < one.log.size(); ++k) {
    ASSERT_EQ(one.log[k].iteration, two.log[k].iteration);
    ASSERT_EQ(one.log[k].evaluations, two.log[k].evaluations);
    ASSERT_TRUE(BitEqual(one.log[k].best_value, two.log[k].best_value)) << "entry " << k;
    ASSERT_TRUE(BitEqual(one.log[k].best_x, two.log[k].best_x)) << "entry " << k;
  }
  EXPECT_TRUE(BitEqual(one.best_value, two.best_value));
  EXPECT_TRUE(BitEqual(one.best_x, two.best_x));
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_EQ(one.evaluations, two.evaluations);
  EXPECT_EQ(one.message, two.message);
}

TEST(DpsoTest, DifferentSeedGivesADifferentLog) {
  const Dpso::Summary a = RastriginRun(7, 1);
  const Dpso::Summary b = RastriginRun(8, 1);
  ASSERT_EQ(a.log.size(), b.log.size());
  bool differ = false;
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    differ = differ || !BitEqual(a.log[k].best_x, b.log[k].best_x);
  }
  EXPECT_TRUE(differ);
}

// A quadratic with its minimum at (1.5, 0) on the finite part of the box, and NaN, -inf and +inf
// on the rest, all of them "below" the finite values if compared naively. Particles 0 to 2 start in
// those regions, so the first best candidates by index are non-finite.
TEST(DpsoTest, NonFiniteValuesNeverBecomeTheBest) {
  constexpr double kPositionTolerance = 1e-4;  // the finite minimum is interior and quadratic
  Dpso::Problem problem = ContinuousProblem(2, 4.0, [](const std::vector<double>& x) {
    if (x[0] < -2.0) return kNaN;
    if (x[0] > 2.0) return -kInf;
    if (x[1] > 2.0) return kInf;
    return std::pow(x[0] - 1.5, 2) + x[1] * x[1];
  });
  problem.initial_positions = {{-3.0, 0.0}, {3.0, 0.0}, {0.0, 3.0}};
  Dpso::Options options = OneThread();
  options.max_iterations = 100;
  const Dpso::Summary summary = Dpso::Minimize(problem, options);
  for (const Dpso::IterationLog& entry : summary.log) {
    ASSERT_TRUE(std::isfinite(entry.best_value)) << "iteration " << entry.iteration;
    ASSERT_GE(entry.best_x[0], -2.0);
    ASSERT_LE(entry.best_x[0], 2.0);
    ASSERT_LE(entry.best_x[1], 2.0);
  }
  EXPECT_NEAR(summary.best_x[0], 1.5, kPositionTolerance);
  EXPECT_NEAR(summary.best_x[1], 0.0, kPositionTolerance);
}

TEST(DpsoTest, AllNonFiniteLeavesTheBestAtInfinityAndSaysSo) {
  Dpso::Options options = OneThread();
  options.max_iterations = 3;
  const Dpso::Summary summary = Dpso::Minimize(
      ContinuousProblem(2, 1.0, [](const std::vector<double>&) { return kNaN; }), options);
  EXPECT_EQ(summary.best_value, kInf);
  EXPECT_EQ(summary.message, "Reached max_iterations (3); no finite objective value was found");
}

// Accounting: iteration 0 evaluates the initial swarm, each later iteration the whole swarm once,
// so after iteration k there were swarm_size * (k + 1) evaluations, and one log entry and one
// callback per iteration.
TEST(DpsoTest, CountsEvaluationsAndCallsTheCallbackOncePerIteration) {
  std::atomic<std::int64_t> calls{0};
  Dpso::Problem problem = ContinuousProblem(3, 1.0, [&calls](const std::vector<double>& x) {
    ++calls;
    return Sphere(x);
  });
  Dpso::Options options;
  options.swarm_size = 7;
  options.max_iterations = 13;
  options.num_threads = 2;
  std::vector<Dpso::IterationLog> seen;
  const Dpso::Summary summary = Dpso::Minimize(
      problem, options, [&seen](const Dpso::IterationLog& entry) { seen.push_back(entry); });
  EXPECT_EQ(summary.iterations, 13);
  EXPECT_EQ(summary.evaluations, 7 * (13 + 1));
  EXPECT_EQ(calls.load(), summary.evaluations);
  ASSERT_EQ(summary.log.size(), 14u);
  ASSERT_EQ(seen.size(), 14u);
  for (int k = 0; k < 14; ++k) {
    EXPECT_EQ(summary.log[k].iteration, k);
    EXPECT_EQ(summary.log[k].evaluations, 7 * (k + 1));
    EXPECT_EQ(seen[k].iteration, k);
    EXPECT_TRUE(BitEqual(seen[k].best_x, summary.log[k].best_x));
  }
}

// On a constant objective iteration 0 sets the best and no later iteration improves it, so the
// run stops after exactly stall_iterations iterations.
TEST(DpsoTest, StopsAfterStallIterationsWithoutImprovement) {
  Dpso::Options options = OneThread();
  options.swarm_size = 5;
  options.stall_iterations = 4;
  const Dpso::Summary summary = Dpso::Minimize(
      ContinuousProblem(2, 1.0, [](const std::vector<double>&) { return 1.0; }), options);
  EXPECT_EQ(summary.termination, Dpso::Termination::kStalled);
  EXPECT_EQ(summary.iterations, 4);
  EXPECT_EQ(summary.evaluations, 5 * (4 + 1));
  EXPECT_EQ(summary.message,
            "Stalled: the best value did not improve by more than 0 in 4 iterations "
            "(stall_iterations)");
}

// Gains of 1e-3 per iteration all fall below a tolerance of 1: measured against the value at the
// last counted improvement, they are a stall, not progress.
TEST(DpsoTest, SmallGainsBelowTheStallToleranceAreAStall) {
  std::atomic<int> calls{0};
  Dpso::Options options = OneThread();  // the objective counts its calls in order
  options.swarm_size = 2;
  options.stall_iterations = 10;
  options.stall_tolerance = 1.0;
  const Dpso::Summary summary = Dpso::Minimize(
      ContinuousProblem(1, 1.0, [&calls](const std::vector<double>&) { return -1e-3 * ++calls; }),
      options);
  EXPECT_EQ(summary.termination, Dpso::Termination::kStalled);
  EXPECT_EQ(summary.iterations, 10);
}

// The interrupt is asked after iteration 0 and after each iteration, and draws no random number:
// a run it ends after k iterations is the first k + 1 entries of the run it lets finish.
TEST(DpsoTest, AnInterruptEndsTheRunAsThePrefixOfTheUninterruptedOne) {
  constexpr int kAsksBeforeYes = 6;  // iterations 0 to 5 done, the sixth ask says stop
  Dpso::Options options = OneThread();
  options.swarm_size = 20;
  options.max_iterations = 100;
  Dpso::Problem problem = ContinuousProblem(3, 5.12, Rastrigin);
  const Dpso::Summary full = Dpso::Minimize(problem, options);
  int asks = 0;
  options.interrupt = [&asks] { return ++asks == kAsksBeforeYes; };
  const Dpso::Summary cut = Dpso::Minimize(problem, options);
  EXPECT_EQ(cut.termination, Dpso::Termination::kInterrupted);
  EXPECT_EQ(asks, kAsksBeforeYes);
  EXPECT_EQ(cut.iterations, kAsksBeforeYes - 1);
  EXPECT_EQ(cut.evaluations, 20 * kAsksBeforeYes);
  EXPECT_EQ(cut.message, "Interrupted by the caller after 5 iterations (interrupt)");
  ASSERT_EQ(cut.log.size(), static_cast<std::size_t>(kAsksBeforeYes));
  for (std::size_t k = 0; k < cut.log.size(); ++k) {
    ASSERT_TRUE(BitEqual(cut.log[k].best_x, full.log[k].best_x)) << "entry " << k;
  }
  EXPECT_TRUE(BitEqual(cut.best_x, full.log[kAsksBeforeYes - 1].best_x));
  // An interrupt that never says stop leaves the run as it was.
  options.interrupt = [] { return false; };
  const Dpso::Summary asked = Dpso::Minimize(problem, options);
  EXPECT_EQ(asked.termination, Dpso::Termination::kMaxIterations);
  EXPECT_TRUE(BitEqual(asked.best_x, full.best_x));
  EXPECT_TRUE(BitEqual(asked.best_value, full.best_value));
}

// 0 threads is OpenMP's default whatever sets it: here omp_set_num_threads(3), not this machine's
// core count; the evaluations run on those threads and no others.
TEST(DpsoTest, ZeroThreadsRunsOnTheOpenMpDefault) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(3);
  std::atomic<int> highest_thread{-1};
  const auto sphere = [&](const std::vector<double>& x) {
    const int thread = omp_get_thread_num();
    int seen = highest_thread.load();
    while (seen < thread && !highest_thread.compare_exchange_weak(seen, thread)) {
    }
    return Sphere(x);
  };
  Dpso::Options options;
  options.max_iterations = 2;
  const Dpso::Summary summary = Dpso::Minimize(ContinuousProblem(2, 1.0, sphere), options);
  omp_set_num_threads(before);
  EXPECT_EQ(summary.num_threads, 3);
  EXPECT_GE(highest_thread.load(), 0);
  EXPECT_LE(highest_thread.load(), 2);
}

TEST(DpsoTest, RethrowsTheObjectivesException) {
  Dpso::Options options;
  options.num_threads = 2;
  EXPECT_THROW(Dpso::Minimize(ContinuousProblem(2,
                                                1.0,
                                                [](const std::vector<double>& x) -> double {
                                                  if (x[0] > 0.0) throw std::runtime_error("boom");
                                                  return x[0];
                                                }),
                              options),
               std::runtime_error);
}

}  // namespace
}  // namespace lt3b::approx
