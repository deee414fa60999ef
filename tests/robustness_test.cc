// Numerical failure as a status, never a crash or a hang: the approximate solver among
// trajectories that end in a primary or turn non-finite, shooting from random costates under its
// wall-clock guard, the propagation's own guard, and `lt3b verify` from a nonsense law.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"
#include "indirect/min_time_system.h"
#include "shooting/shooting_solver.h"
#include "tests/run_lt3b.h"

namespace lt3b {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A 10 N case that starts `distance` LU from the centre of a primary, falling straight at it at
// 1 VU: the thrust (2.4 LU/TU^2) cannot deflect it in time, so every law with tf beyond the impact
// ends inside the guard sphere, and shorter ones finish. The target is a point on the way, 0.01 LU
// nearer.
cr3bp::Case FallingCase(double primary_x, double direction, double distance) {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  c.initial << primary_x - direction * distance, 0.0, 0.0, direction * 1.0, 0.0, 0.0;
  c.target << primary_x - direction * (distance - 0.01), 0.0, 0.0, direction * 1.0, 0.0, 0.0;
  c.approx.tf_bounds = {0.002, 0.06};
  c.approx.nrev_bounds = {0, 1};
  c.approx.tolerance = {1e-2, 1e-1, 1e-2, 1e-1, 1.0, 1e-1};
  c.approx.min_altitude_km = 200.0;
  c.approx.swarm_size = 16;
  c.approx.iterations = 20;
  return c;
}

struct Sweep {
  int failures = 0;  // propagation did not reach tf
  int finished = 0;
};

// The swarm's box sampled uniformly: how often the objective meets a failed propagation.
Sweep SampleBox(const approx::ApproxSolver& solver, const cr3bp::Case& c, int samples) {
  const approx::ApproxSolver::Options o = approx::ApproxSolver::Options::FromCase(c);
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Sweep sweep;
  for (int k = 0; k < samples; ++k) {
    const std::array<double, 2>& tf = *c.approx.tf_bounds;
    std::vector<double> x = {0.0, tf[0] + unit(engine) * (tf[1] - tf[0])};
    const auto series = [&](int order, const std::array<double, 2>& mean) {
      x.push_back(mean[0] + unit(engine) * (mean[1] - mean[0]));
      for (int i = 0; i < 2 * order; ++i) x.push_back((2.0 * unit(engine) - 1.0) * 0.6);
    };
    series(o.order_delta, c.approx.a0_bounds);
    series(o.order_phi, c.approx.c0_bounds);
    const double value = solver.Objective(x);
    EXPECT_TRUE(std::isfinite(value)) << "sample " << k;
    (value >= o.failure_penalty ? sweep.failures : sweep.finished) += 1;
  }
  return sweep;
}

void ExpectValidBestSolution(const cr3bp::Case& c) {
  approx::ApproxSolver::Options options = approx::ApproxSolver::Options::FromCase(c);
  options.polish = false;
  options.screening_steps = 0;
  options.dpso.num_threads = 1;
  const approx::ApproxSolver solver(c, options);

  // The box is mostly failures and partly finished trajectories: the swarm meets both.
  const Sweep sweep = SampleBox(solver, c, 40);
  EXPECT_GE(sweep.failures, 10) << c.name;
  EXPECT_GE(sweep.finished, 5) << c.name;

  approx::ApproxSolver::Summary summary;
  const approx::ApproxSolution s = solver.Solve(&summary);
  EXPECT_TRUE(summary.swarm.ran);
  EXPECT_EQ(summary.swarm.evaluations, c.approx.swarm_size * (c.approx.iterations + 1));
  // The best is a finished trajectory: below the failure penalty, with finite terminal errors,
  // re-integrated to its tf, inside the box.
  EXPECT_LT(summary.swarm.best_value, options.failure_penalty);
  EXPECT_GE(s.tf, (*c.approx.tf_bounds)[0]);
  EXPECT_LE(s.tf, (*c.approx.tf_bounds)[1]);
  EXPECT_GE(s.n_rev, (*c.approx.nrev_bounds)[0]);
  EXPECT_LE(s.n_rev, (*c.approx.nrev_bounds)[1]);
  for (const double e : s.terminal_error) EXPECT_TRUE(std::isfinite(e));
  ASSERT_FALSE(s.trajectory.empty());
  // The re-integration's last accepted step lands on tf (RKF78 steps are stretched onto it).
  EXPECT_EQ(s.trajectory.samples.back().t, s.tf);
  for (const cr3bp::TrajectorySample& p : s.trajectory.samples) {
    ASSERT_TRUE(p.state.allFinite() && std::isfinite(p.mass)) << "t = " << p.t;
  }
  // The objective at the returned point is the swarm's best value.
  std::vector<double> x = {static_cast<double>(s.n_rev), s.tf};
  const std::vector<double> coefficients = s.law.Coefficients();
  x.insert(x.end(), coefficients.begin(), coefficients.end());
  EXPECT_EQ(solver.Objective(x), summary.swarm.best_value);
}

TEST(RobustnessTest, ApproxSolverAmongTrajectoriesThroughTheMoon) {
  // 0.02 LU, 7700 km: the impact comes at ~0.02 TU.
  const cr3bp::Case c = FallingCase(1.0 - cr3bp::BuiltinCase("10N").mu, 1.0, 0.02);
  ExpectValidBestSolution(c);
}

TEST(RobustnessTest, ApproxSolverAmongTrajectoriesThroughTheEarth) {
  // 0.05 LU, 19000 km: the Earth pulls 80 times harder than the Moon.
  const cr3bp::Case c = FallingCase(-cr3bp::BuiltinCase("10N").mu, -1.0, 0.05);
  ExpectValidBestSolution(c);
}

// A 10 N decision [N_rev 5, tf, coefficients] whose law is valid: thrust in the plane.
std::vector<double> Decision(const approx::ApproxSolver::Options& options, double tf) {
  std::vector<double> x(2 + 2 * options.order_delta + 1 + 2 * options.order_phi + 1, 0.1);
  x[0] = 5;
  x[1] = tf;
  x[2] = 0.0;
  x[3 + 2 * options.order_delta] = 3.14;  // c0: thrust in the plane
  return x;
}

// A non-finite coefficient makes the thrust and then the state non-finite: the propagation
// reports it and the objective is the failure penalty, finite, so the swarm's comparisons hold.
TEST(RobustnessTest, ApproxObjectiveOfNonFiniteLawIsTheFailurePenalty) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const approx::ApproxSolver::Options options = approx::ApproxSolver::Options::FromCase(c);
  const approx::ApproxSolver solver(c, options);
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<double> x = Decision(options, 1.7);
    x[4] = bad;
    EXPECT_EQ(solver.Objective(x), 1.7 + options.failure_penalty) << bad;
  }
}

// A tf that is no transfer time, or a N_rev that is no count, costs the failure penalty at the
// box's longest tf (2.4 TU for 10 N): finite, and no better than any failed propagation in the
// box. A tf past the propellant (c/tmax = 11.7468 TU) fails in the propagation, like an impact.
TEST(RobustnessTest, ApproxObjectiveOfAnInvalidTimeIsAFailure) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const approx::ApproxSolver::Options options = approx::ApproxSolver::Options::FromCase(c);
  const approx::ApproxSolver solver(c, options);
  const double worst = (*c.approx.tf_bounds)[1] + options.failure_penalty;
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           0.0,
                           -1.0}) {
    EXPECT_EQ(solver.Objective(Decision(options, bad)), worst) << bad;
  }
  std::vector<double> x = Decision(options, 1.7);
  x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.Objective(x), worst);
  EXPECT_EQ(solver.Objective(Decision(options, 12.0)), 12.0 + options.failure_penalty);
}

struct Guess {
  indirect::Costate lambda;
  double tf = 0.0;
};

// Costates drawn from a unit normal and tf around the 10 N transfer's: nothing like an extremal.
Guess RandomGuess(std::mt19937_64& engine) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Guess guess;
  for (int i = 0; i < 7; ++i) guess.lambda[i] = normal(engine);
  guess.tf = 1.2 + 0.6 * std::abs(normal(engine));
  return guess;
}

// Seconds allowed to each random-costate solve: enough for Ceres to take some steps.
constexpr double kGuardS = 2.0;
// The guard is checked between propagation steps and Ceres iterations; one step, one iteration's
// bookkeeping and the re-integration's own allowance (another kGuardS) come on top.
constexpr double kGuardSlackS = kGuardS + 1.0;

TEST(RobustnessTest, ShootingFromRandomCostatesFailsWithAReasonWithinTheGuard) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  shooting::ShootingSolver::Options options;
  options.max_wall_s = kGuardS;
  const shooting::ShootingSolver solver(shooting::ShootingProblem::FromCase(c), options);
  std::mt19937_64 engine(2024);
  for (int trial = 0; trial < 3; ++trial) {
    const Guess guess = RandomGuess(engine);
    shooting::ShootingSolver::Summary summary;
    const auto start = std::chrono::steady_clock::now();
    const shooting::IndirectSolution s = solver.Solve(guess.lambda, guess.tf, &summary);
    const double wall_s = Seconds(start);
    std::printf("trial %d: %s\n", trial, summary.BriefReport().c_str());
    EXPECT_FALSE(s.converged) << trial;
    EXPECT_NE(summary.status, shooting::ShootingStatus::kConverged) << trial;
    EXPECT_FALSE(summary.message.empty()) << trial;
    EXPECT_NE(summary.status, shooting::ShootingStatus::kNotRun) << trial;
    EXPECT_LT(wall_s, kGuardS + kGuardSlackS) << trial;
  }
}

TEST(RobustnessTest, ShootingWallClockGuardIsItsOwnStatus) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  shooting::ShootingSolver::Options options;
  options.max_wall_s = 0.02;
  options.max_iterations = 1000;
  const shooting::ShootingSolver solver(shooting::ShootingProblem::FromCase(c), options);
  // The first guess of the test above: it propagates, and Ceres takes 0.2 s over 50 iterations
  // (measured with the block-structured STM; 1.7 s with Jets).
  std::mt19937_64 engine(2024);
  const Guess guess = RandomGuess(engine);
  shooting::ShootingSolver::Summary summary;
  const auto start = std::chrono::steady_clock::now();
  const shooting::IndirectSolution s = solver.Solve(guess.lambda, guess.tf, &summary);
  EXPECT_LT(Seconds(start), 2 * options.max_wall_s + 1.0);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(summary.status, shooting::ShootingStatus::kTimedOut) << summary.BriefReport();
  EXPECT_NE(summary.message.find("wall-clock guard: stopped after"), std::string::npos)
      << summary.message;
}

TEST(RobustnessTest, PropagationWallClockGuardStopsALongPropagation) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  cr3bp::IntegratorOptions options;
  options.abs_tolerance = options.rel_tolerance = 1e-14;
  options.max_wall_s = 1e-3;
  const indirect::MinTimePropagator propagator(
      indirect::MinTimeSystem(c.engine(), c.mu), options, c.units.lu_km);
  indirect::StateCostate y0;
  y0 << c.initial, 1.0, 0.3, -0.2, 0.1, 0.5, 0.4, -0.1, 0.2;
  const auto start = std::chrono::steady_clock::now();
  // 11 TU with the STM, inside the 11.7468 TU the propellant lasts: without the guard it runs
  // 8275 steps to an impact at 1.05 TU, 0.43 s (measured), against the guard's 1 ms.
  const indirect::Propagation run = propagator.PropagateWithStm(y0, 0.0, 11.0);
  EXPECT_LT(Seconds(start), 0.5);
  EXPECT_EQ(run.status, indirect::PropagationStatus::kTimedOut);
  EXPECT_LT(run.t_end, 1.05);
}

TEST(RobustnessTest, PropagationGuardMustBePositive) {
  cr3bp::IntegratorOptions options;
  options.max_wall_s = 0.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "IntegratorOptions::max_wall_s must be > 0, got 0");
}

// `lt3b verify --from X`, X a valid approx file whose law is nonsense: exit 1, and the report
// says why the indirect solve did not converge.
TEST(RobustnessTest, VerifyFromANonsenseLawExitsOneWithAReason) {
  std::ifstream in(std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json");
  nlohmann::json j = nlohmann::json::parse(in);
  // A law that tumbles: large harmonics in both angles.
  std::mt19937_64 engine(5);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (const char* key : {"a", "b", "c", "d"}) {
    for (auto& value : j["fourier"][key]) value = angle(engine);
  }
  const std::string dir = ::testing::TempDir() + "lt3b_verify_nonsense";
  std::filesystem::remove_all(dir);
  const std::string from = ::testing::TempDir() + "lt3b_nonsense_approx.json";
  std::ofstream(from) << j.dump();
  const auto start = std::chrono::steady_clock::now();
  const testing::Lt3bRun run =
      testing::RunLt3b("verify --case 10N --no-plots --from " + from + " --out " + dir);
  std::printf("verify took %.1f s\n", Seconds(start));
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  std::ifstream report_file(dir + "/report.json");
  ASSERT_TRUE(report_file.good()) << "no report.json";
  const nlohmann::json report = nlohmann::json::parse(report_file);
  // Such a law gives the costate estimate nothing to fit: no extremal, and the report says why
  // rather than giving an indirect column of zeros (validation/README.md, report.json).
  EXPECT_TRUE(report["indirect"].is_null());
  EXPECT_EQ(report["no_extremal"]["status"], "invalid guess");
  EXPECT_FALSE(report["no_extremal"]["message"].get<std::string>().empty());
  // No extremal, no indirect file: a file of zero costates would read as a solution.
  EXPECT_FALSE(std::filesystem::exists(dir + "/indirect.json"));
}

}  // namespace
}  // namespace lt3b
