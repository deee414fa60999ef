#include "approx/approx_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "approx/solution_io.h"
#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"

namespace lt3b::approx {
namespace {

// tests/data/10N_seed1_approx.json: a polished 10 N law at the case's orders, N_rev 5.
ApproxSolution ReadCommittedSeed1(const cr3bp::Case& c) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  return ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
}

// A case whose target is where a known law ends, so that terminal errors are known exactly.
struct ReachableCase {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  std::vector<double> decision;  // [N_rev, tf, coefficients]
  ApproxSolver::Options options;

  ReachableCase() {
    c.approx.order_delta = 1;
    c.approx.order_phi = 1;
    c.approx.order_cap.reset();
    c.approx.min_altitude_km = std::nullopt;
    options = ApproxSolver::Options::FromCase(c);
    decision = {0, 0.4, 0.2, 0.05, -0.03, std::numbers::pi, 0.02, 0.01};
    // Where the law ends, at the solver's evaluation tolerance. With N_rev = 0 and the 10 N
    // target (polar angle 0), the probe's theta error is the unwrapped end angle itself.
    const ApproxSolver probe(c, options);
    const ApproxSolution end = probe.Evaluate(0, decision[1], LawOf(decision));
    const double theta_end = end.terminal_error[1];
    c.target = end.trajectory.back().state;
    const ApproxSolver solver(c, options);
    decision[0] = std::round((theta_end - solver.target_polar()[1]) / (2.0 * std::numbers::pi));
  }

  FourierLaw LawOf(const std::vector<double>& d) const {
    FourierLaw law(1, 1);
    law.SetCoefficients(d.data() + 2);
    return law;
  }
};

TEST(ApproxSolverTest, DefaultsAreValid) {
  for (const std::string& name : cr3bp::BuiltinCaseNames()) {
    std::string error;
    EXPECT_TRUE(ApproxSolver::Options::FromCase(cr3bp::BuiltinCase(name)).IsValid(&error)) << error;
  }
  ApproxSolver::Options bad = ApproxSolver::Options::FromCase(cr3bp::BuiltinCase("10N"));
  bad.order_phi = 61;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "ApproxSolver::Options::order_phi must be in [0, 60], got 61");
}

TEST(ApproxSolverTest, OptimizerNeedsItsPopulationAndItsBuild) {
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(cr3bp::BuiltinCase("10N"));
  options.optimizer = Optimizer::kSade;
  options.dpso.swarm_size = 6;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error,
            "ApproxSolver::Options::dpso.swarm_size must be >= 7 for the optimizer sade, got 6");
  options.dpso.swarm_size = 7;
  EXPECT_EQ(options.IsValid(&error), IsBuilt(Optimizer::kSade));
  if (!IsBuilt(Optimizer::kSade)) {
    EXPECT_EQ(error,
              "ApproxSolver::Options::optimizer sade needs pagmo, and this build has none "
              "(configure with -DLT3B_WITH_PAGMO=ON)");
  }
}

// Eqs. 32-35: inside the dead zone J = tf exactly; an error of 3 zeta in one component adds
// 3 - 1 = 2.
TEST(ApproxSolverTest, PenaltyFollowsTheDeadZoneOfEq32) {
  ReachableCase rc;
  const ApproxSolver solver(rc.c, rc.options);
  // The swarm integrates at 1e-9, the target came from 1e-13: errors ~1e-9, far inside zeta.
  EXPECT_DOUBLE_EQ(solver.Objective(rc.decision), rc.decision[1]);

  cr3bp::Case shifted = rc.c;
  const double zeta_z = shifted.approx.tolerance[2];
  shifted.target[2] -= 3.0 * zeta_z;  // z is the same in both frames
  const ApproxSolver shifted_solver(shifted, rc.options);
  constexpr double kIntegrationNoise = 1e-6;  // 1e-9 errors relative to zeta = 5e-2, times 3
  EXPECT_NEAR(shifted_solver.Objective(rc.decision), rc.decision[1] + 2.0, kIntegrationNoise);
}

// A law that dives into the Earth is penalised by failure_penalty, not a crash.
TEST(ApproxSolverTest, FailedPropagationIsPenalised) {
  ReachableCase rc;
  const ApproxSolver solver(rc.c, rc.options);
  std::vector<double> dive = rc.decision;
  dive[1] = 1.0;
  dive[2] = -std::numbers::pi;  // delta = -pi/2: thrust toward the Earth throughout
  dive[3] = dive[4] = 0.0;
  const double j = solver.Objective(dive);
  EXPECT_TRUE(std::isfinite(j));
  EXPECT_GE(j, rc.options.failure_penalty);
}

// Below the required altitude the penalty is (required - altitude) / required on top of tf.
TEST(ApproxSolverTest, AltitudePenaltyIsRelativeToTheRequirement) {
  ReachableCase rc;
  const ApproxSolver free_solver(rc.c, rc.options);
  const ApproxSolution path =
      free_solver.Evaluate(static_cast<int>(rc.decision[0]), rc.decision[1], rc.LawOf(rc.decision));
  cr3bp::Case constrained = rc.c;
  const double required = path.min_altitude.earth_km + 100.0;
  constrained.approx.min_altitude_km = required;
  const ApproxSolver solver(constrained, rc.options);
  // The swarm locates perigees at 1e-9 against 1e-13 here: ~1e-6 km.
  constexpr double kAltitudeNoise = 1e-6;
  EXPECT_NEAR(solver.Objective(rc.decision), rc.decision[1] + 100.0 / required, kAltitudeNoise);
}

// Same seed, same swarm, whatever the thread count (the objective is evaluated in parallel).
TEST(ApproxSolverTest, SwarmIsDeterministicAcrossThreadCounts) {
  ReachableCase rc;
  rc.options.polish = false;
  rc.options.dpso.swarm_size = 8;
  rc.options.dpso.max_iterations = 4;
  rc.c.approx.tf_bounds = {0.3, 0.5};
  rc.c.approx.nrev_bounds = {0, 1};
  ApproxSolver::Summary one, two;
  rc.options.dpso.num_threads = 1;
  const ApproxSolution a = ApproxSolver(rc.c, rc.options).Solve(&one);
  rc.options.dpso.num_threads = 2;
  const ApproxSolution b = ApproxSolver(rc.c, rc.options).Solve(&two);
  EXPECT_EQ(one.swarm.best_x, two.swarm.best_x);
  EXPECT_EQ(a.tf, b.tf);
  EXPECT_EQ(a.terminal_error, b.terminal_error);
}

// A small swarm in a box narrow around the reachable law, so that its family restores and
// descends in a few steps; the neighbouring N_rev cannot be restored (2 pi more angle in 0.4 TU).
ReachableCase ScreeningCase() {
  ReachableCase rc;
  rc.options.dpso.swarm_size = 8;
  rc.options.dpso.max_iterations = 4;
  rc.options.screening_steps = 2;
  rc.options.polisher.max_descent_steps = 3;
  const int n_rev = static_cast<int>(rc.decision[0]);
  rc.c.approx.nrev_bounds = {n_rev, n_rev + 1};
  rc.c.approx.tf_bounds = {0.39, 0.41};
  rc.c.approx.a0_bounds = {0.19, 0.21};
  rc.c.approx.c0_bounds = {std::numbers::pi - 0.01, std::numbers::pi + 0.01};
  rc.c.approx.harmonic_bound = 0.05;
  return rc;
}

// The screening polishes its families in parallel: the answer must not depend on the threads.
TEST(ApproxSolverTest, ScreeningAndPolishAreDeterministicAcrossThreadCounts) {
  ReachableCase rc = ScreeningCase();
  ApproxSolver::Summary one, two;
  rc.options.dpso.num_threads = 1;
  const ApproxSolution a = ApproxSolver(rc.c, rc.options).Solve(&one);
  rc.options.dpso.num_threads = 2;
  const ApproxSolution b = ApproxSolver(rc.c, rc.options).Solve(&two);
  ASSERT_EQ(one.screening.size(), 2u);
  ASSERT_EQ(two.screening.size(), 2u);
  EXPECT_TRUE(std::isfinite(one.screening[0].tf));
  for (int i = 0; i < 2; ++i) EXPECT_EQ(one.screening[i].tf, two.screening[i].tf) << i;
  EXPECT_TRUE(one.IsSolutionUsable()) << one.FullReport();
  EXPECT_EQ(a.n_rev, b.n_rev);
  EXPECT_EQ(a.tf, b.tf);
  EXPECT_EQ(a.law.Coefficients(), b.law.Coefficients());
  EXPECT_EQ(a.terminal_error, b.terminal_error);
}

// With three counts or more the box's lowest is screened only when no other count restores
// (its laws lost every screening measured, at the highest cost: approx_solver.cc): after the
// others, or not at all.
TEST(ApproxSolverTest, TheBoxsLowestCountIsScreenedOnlyWhenNoOtherRestores) {
  ReachableCase rc = ScreeningCase();
  const int n_rev = static_cast<int>(rc.decision[0]);
  rc.c.approx.nrev_bounds = {n_rev, n_rev + 2};
  rc.options.dpso.max_iterations = 8;
  ApproxSolver::Summary summary;
  ApproxSolver(rc.c, rc.options).Solve(&summary);
  const auto& screened = summary.screening;
  ASSERT_GE(screened.size(), 2u) << summary.FullReport();
  EXPECT_EQ(screened[0].n_rev, n_rev + 1);
  EXPECT_EQ(screened[1].n_rev, n_rev + 2);
  const bool another_restored = std::isfinite(screened[0].tf) || std::isfinite(screened[1].tf);
  if (another_restored) {
    EXPECT_EQ(screened.size(), 2u) << summary.FullReport();
  } else {
    ASSERT_EQ(screened.size(), 3u) << summary.FullReport();
    EXPECT_EQ(screened[2].n_rev, n_rev);
  }
}

// The families' restorations report as they go (minutes each at low thrust), each line naming its
// family, and the calls stay serial on two threads, as Progress promises.
TEST(ApproxSolverTest, ScreeningProgressIsSerialAndNamesTheFamily) {
  ReachableCase rc = ScreeningCase();
  rc.options.dpso.num_threads = 2;
  const int n_rev = static_cast<int>(rc.decision[0]);
  std::atomic<int> in_flight = 0;
  std::atomic<int> overlaps = 0;
  std::vector<std::string> lines;
  const auto progress = [&](const std::string& line) {
    if (in_flight.fetch_add(1) != 0) ++overlaps;
    lines.push_back(line);
    std::this_thread::sleep_for(std::chrono::microseconds(50));
    in_flight.fetch_sub(1);
  };
  ApproxSolver::Summary summary;
  ApproxSolver(rc.c, rc.options).Solve(&summary, progress);
  EXPECT_EQ(overlaps.load(), 0);
  std::set<int> families;
  for (const std::string& line : lines) {
    int n = -1;
    if (std::sscanf(line.c_str(), "screening N_rev %d:", &n) == 1) families.insert(n);
  }
  EXPECT_EQ(families, (std::set<int>{n_rev, n_rev + 1}));
  // More than the two summary lines: the families' own polish lines are there too.
  const auto screening_lines = std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.rfind("screening N_rev", 0) == 0;
  });
  EXPECT_GT(screening_lines, 2);
}

// An interrupted swarm (Dpso::Options::interrupt) hands back its best point at once: the point
// the uninterrupted swarm had at that iteration, without the screening and the polish.
TEST(ApproxSolverTest, AnInterruptedSwarmIsReturnedUnpolished) {
  ReachableCase rc;
  rc.options.dpso.swarm_size = 8;
  rc.options.dpso.max_iterations = 4;
  rc.options.screening_steps = 2;
  rc.c.approx.tf_bounds = {0.3, 0.5};
  rc.c.approx.nrev_bounds = {0, 1};
  ApproxSolver::Options swarm_only = rc.options;
  swarm_only.polish = false;
  ApproxSolver::Summary reference;
  ApproxSolver(rc.c, swarm_only).Solve(&reference);
  int asks = 0;
  rc.options.dpso.interrupt = [&asks] { return ++asks == 3; };  // after iteration 2
  ApproxSolver::Summary summary;
  const ApproxSolution s = ApproxSolver(rc.c, rc.options).Solve(&summary);
  EXPECT_EQ(summary.swarm.termination, Dpso::Termination::kInterrupted);
  EXPECT_EQ(summary.swarm.iterations, 2);
  EXPECT_TRUE(summary.screening.empty());
  EXPECT_FALSE(s.polished);
  EXPECT_EQ(summary.termination, ApproxSolver::Termination::kInterrupted);
  EXPECT_EQ(summary.polish.stop, Polisher::Stop::kNotRun);
  const std::vector<double>& best = reference.swarm.log[2].best_x;
  EXPECT_EQ(summary.swarm.best_x, best);
  EXPECT_EQ(s.n_rev, std::lround(best[0]));
  EXPECT_EQ(s.tf, best[1]);
}

// The polish from a perturbed law reaches the exactly reachable target, and the reported
// terminal error is what an independent re-integration at 1e-14 finds.
TEST(ApproxSolverTest, PolishMakesTheTerminalStateExact) {
  ReachableCase rc;
  rc.options.polisher.max_descent_steps = 3;
  const ApproxSolver solver(rc.c, rc.options);
  std::vector<double> start = rc.decision;
  for (std::size_t k = 2; k < start.size(); ++k) start[k] += 0.01;
  ApproxSolver::Summary summary;
  const ApproxSolution s =
      solver.Polish(static_cast<int>(start[0]), start[1], rc.LawOf(start), std::nullopt, &summary);
  EXPECT_TRUE(solver.IsFeasible(s)) << ToString(summary.polish.stop);
  EXPECT_TRUE(s.polished);
  EXPECT_LE(s.tf, start[1]);

  ApproxSolver::Options tight = rc.options;
  tight.polish_propagation.abs_tolerance = tight.polish_propagation.rel_tolerance = 1e-14;
  const ApproxSolution check = ApproxSolver(rc.c, tight).Evaluate(s.n_rev, s.tf, s.law);
  // 1e-13 against 1e-14 on a 0.4 TU arc from perigee: thetadot is ~550 rad/TU there, so a
  // relative 1e-13 per step leaves ~1e-9 in the end state.
  constexpr double kReintegration = 2e-9;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(check.terminal_error[i], s.terminal_error[i], kReintegration) << i;
    EXPECT_LT(std::abs(check.terminal_error[i]), kReintegration) << i;
  }
}

TEST(ApproxSolverTest, RaisedOrdersDoubleWithinTheCap) {
  EXPECT_EQ(RaisedOrders(5, 8, {20, 30}), (std::array{10, 16}));
  EXPECT_EQ(RaisedOrders(10, 16, {20, 30}), (std::array{20, 30}));
  EXPECT_EQ(RaisedOrders(20, 30, {20, 30}), (std::array{20, 30}));  // the cap: no raise
  EXPECT_EQ(RaisedOrders(0, 1, {3, 1}), (std::array{1, 1}));        // at least one more term
  EXPECT_EQ(RaisedOrders(7, 8, {7, 40}), (std::array{7, 16}));
}

TEST(ApproxSolverTest, OrderCapBelowTheOrdersIsInvalid) {
  ApproxSolver::Options options;
  options.order_cap = std::array{options.order_delta, options.order_phi - 1};
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("order_cap must be at least"), std::string::npos) << error;
  options.order_cap = std::array{cr3bp::kMaxFourierOrder + 1, options.order_phi};
  EXPECT_FALSE(options.IsValid(&error));
  options.order_cap = std::array{options.order_delta, options.order_phi};
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

// Elevation from a polished 10 N law (the committed seed-1 solution, orders (5, 8)): each raise
// starts from the same trajectory, so tf can only fall, every level's solution meets the
// constraints, and the solution carries the orders of the level that gave it.
TEST(ApproxSolverTest, OrderElevationLowersTfAndEndsAtRaisedOrders) {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  c.approx.order_cap = std::array{10, 16};
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.polisher.max_descent_steps = 2;
  options.elevation_polisher.max_descent_steps = 12;
  options.elevation_min_gain = 0.0;
  const ApproxSolver solver(c, options);
  const ApproxSolution start = ReadCommittedSeed1(c);
  ApproxSolver::Summary summary;
  const ApproxSolution s = solver.Polish(start.n_rev, start.tf, start.law, std::nullopt, &summary);
  ASSERT_EQ(summary.levels.size(), 2u) << summary.FullReport();
  EXPECT_EQ(summary.levels[0].order_delta, 5);
  EXPECT_EQ(summary.levels[1].order_delta, 10);
  EXPECT_EQ(summary.levels[1].order_phi, 16);
  EXPECT_LE(summary.levels[0].tf, start.tf);
  EXPECT_LT(summary.levels[1].tf, summary.levels[0].tf);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  EXPECT_EQ(s.law.delta.order(), 10);
  EXPECT_EQ(s.law.phi.order(), 16);
  EXPECT_EQ(s.tf, summary.levels[1].tf);
  EXPECT_LT(s.MaxTerminalError(), options.feasibility_tolerance);
}

}  // namespace
}  // namespace lt3b::approx
