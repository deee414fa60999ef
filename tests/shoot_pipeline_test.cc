// The shoot pipeline (estimate, solve, continuation) and the indirect solution file.

#include "shooting/shoot_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "tests/shooting_extremal.h"
#include "tests/test_util.h"

namespace lt3b::shooting {
namespace {

using lt3b::testing::NearRelative;

// The synthetic extremal (tests/shooting_extremal.h): the pipeline sees only its sampled path.
using Extremal = lt3b::testing::ShootingExtremal;
Extremal MakeExtremal() { return lt3b::testing::DrawShootingExtremal(/*seed=*/2024, /*tf=*/1.0); }

TEST(ShootPipelineTest, RecoversTheExtremalFromItsThrustHistory) {
  const Extremal e = MakeExtremal();
  std::vector<std::string> lines;
  PipelineOptions options;
  options.progress = [&](const std::string& line) { lines.push_back(line); };
  PipelineSummary summary;
  const IndirectSolution s = ShootFromThrustHistory(e.problem, e.samples, 0, options, &summary);
  ASSERT_TRUE(summary.has_solution) << summary.record.message;
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(summary.record.method, "direct");
  EXPECT_TRUE(summary.continuations.empty());
  // The estimate recovers lambda to 1e-6 relative (costate_estimate_test) and the solve from
  // there to the solver's 1e-10 residual: 1e-6 is the estimate's bound, not the solve's.
  EXPECT_TRUE(NearRelative(s.tf, e.tf, 1e-6));
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(NearRelative(s.lambda0[i], e.lambda[i], 1e-6, e.lambda.norm())) << i;
  }
  ASSERT_EQ(lines.size(), 2u);  // the estimate and the direct solve
  EXPECT_EQ(lines[0].rfind("costate estimate:", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("direct solve: converged", 0), 0u) << lines[1];
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_EQ(summary.BriefReport().rfind("direct: converged, ", 0), 0u) << summary.BriefReport();
  // A title, the record, then one line per stage that ran: the estimate, the direct solve and
  // the check of the case's altitude bound (no touch needed); no continuation line.
  const std::string full = summary.FullReport();
  EXPECT_EQ(std::count(full.begin(), full.end(), '\n'), 4) << full;
  EXPECT_NE(full.find("\n  direct        converged: "), std::string::npos) << full;
  EXPECT_NE(full.find("\n  altitude      altitude bound no touch needed: "), std::string::npos)
      << full;
  EXPECT_EQ(full.find("continuation  "), std::string::npos) << full;
}

TEST(ShootPipelineTest, AnUnusableThrustHistoryIsAStatus) {
  const Extremal e = MakeExtremal();
  cr3bp::Trajectory two;
  two.samples.assign(e.samples.samples.begin(), e.samples.samples.begin() + 2);
  PipelineSummary summary;
  const IndirectSolution s = ShootFromThrustHistory(e.problem, two, 0, {}, &summary);
  EXPECT_FALSE(summary.has_solution);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(summary.record.status, ShootingStatus::kInvalidGuess);
  EXPECT_EQ(summary.record.message,
            "costate estimate failed (invalid trajectory): the trajectory has 2 samples, at "
            "least 3 needed");
}

// The stored 5 N approximate solution (tests/data, `lt3b approx --case 5N --seed 1`: N_rev 9,
// tf 3.081823), re-integrated: the guide the shooting starts from.
approx::ApproxSolution FiveNewtonGuide(const cr3bp::Case& c) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/5N_seed1_approx.json";
  return approx::ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
}

// 5 N from a stored approximate solution (tests/data, `lt3b approx --case 5N --seed 1`): about 8
// revolutions, where the integration at the solve's 1e-13 and at the check's 1e-14 differ by
// ~1e-8 LU at the end. The direct solve misses the 1e-9 target by that much; solved again at
// 1e-14 and checked at 1e-15 it converges. Measured: tf 2.88379674 TU, N_rev 8, 400 km; an
// independent pure-Python Dormand-Prince re-integration of that file agrees (shooting/README.md).
TEST(ShootPipelineTest, TheFiveNewtonSpiralConvergesOnceTheIntegrationIsTightened) {
  const cr3bp::Case c = cr3bp::BuiltinCase("5N");
  const approx::ApproxSolution guide = FiveNewtonGuide(c);

  PipelineOptions options;
  options.continuation = false;
  std::vector<std::string> lines;
  options.progress = [&](const std::string& line) { lines.push_back(line); };
  PipelineSummary summary;
  const IndirectSolution s = ShootFromThrustHistory(
      ShootingProblem::FromCase(c), guide.trajectory, guide.n_rev, options, &summary);
  for (const std::string& line : lines) std::printf("%s\n", line.c_str());
  ASSERT_TRUE(s.converged) << summary.record.message;
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].rfind("direct solve: not converged", 0), 0u);
  EXPECT_EQ(
      lines[2].rfind("solve again with the integration at 1e-14 (check at 1e-15): converged", 0),
      0u);
  EXPECT_LT(s.reintegration.pos_err, 1e-9);
  // The file records the tolerances of the solve that converged, the tightened ones, not the
  // options' 1e-13 and 1e-14.
  ASSERT_TRUE(summary.record.tolerances.has_value());
  EXPECT_EQ(summary.record.tolerances->solve_rel, 1e-14);
  EXPECT_EQ(summary.record.tolerances->check_rel, 1e-15);
  // This extremal's perigees are all above the case's 200 km (its lowest, 400 km, is
  // the GTO perigee at t = 0), so no touch is active and the result is the unconstrained one.
  EXPECT_EQ(summary.altitude.termination, AltitudeContinuationTermination::kNotNeeded);
  EXPECT_FALSE(summary.unconstrained.has_value());
  EXPECT_TRUE(s.touches.empty());
  options.altitude_bound = false;
  PipelineSummary free_summary;
  const IndirectSolution free = ShootFromThrustHistory(
      ShootingProblem::FromCase(c), guide.trajectory, guide.n_rev, options, &free_summary);
  ASSERT_TRUE(free.converged);
  EXPECT_NEAR(s.tf, free.tf, 1e-10);
  EXPECT_LT(s.reintegration.vel_err, 1e-9);
  // Transversality and H on the check, relative to |lambda| (the multiplier-1 form).
  EXPECT_LT(std::abs(s.reintegration.lm_tf), 1e-8 * s.lambda0.norm());
  EXPECT_LT(std::abs(s.reintegration.h0), 1e-8 * s.lambda0.norm());
  // The propellant from the spacecraft in SI, and as the mass the re-integration carried to tf.
  constexpr double kIntegratedMass = 1e-12;  // thousands of steps, each rounding m' = -tmax / c
  const double m_p_si = testing::PropellantFromSi(c.spacecraft, c.units, s.tf);
  EXPECT_NEAR(s.m_p, m_p_si, testing::kSiRounding);
  EXPECT_NEAR(1.0 - s.trajectory.back().mass, m_p_si, kIntegratedMass);
}

// The same guide by continuation on the target alone (no direct solve): from the end of the
// costate estimate's extremal, which is nearest 8 revolutions, along the polar line to the target
// at that count. It must end on the extremal the direct solve finds (above) and that an
// independent Dormand-Prince re-integration confirmed: tf 2.88379674 TU, N_rev 8. At the
// default 1e-13 the last step misses 1e-9 VU by the same integration error as the direct solve
// (shooting/README.md), and its tightening (ContinuationOptions::tightening) solves it again at
// 1e-14.
TEST(ShootPipelineTest, TheFiveNewtonSpiralConvergesByContinuationToItsOwnCount) {
  const cr3bp::Case c = cr3bp::BuiltinCase("5N");
  const approx::ApproxSolution guide = FiveNewtonGuide(c);
  const ShootingProblem problem = ShootingProblem::FromCase(c);
  const indirect::CostateGuess guess =
      indirect::EstimateCostates(guide.trajectory, problem.engine, problem.mu, problem.lu_km);
  ASSERT_EQ(guess.status, indirect::EstimateStatus::kSuccess) << guess.message;
  ContinuationSummary summary;
  const IndirectSolution s = SolveByTargetContinuation(problem,
                                                       ShootingSolver::Options{},
                                                       ContinuationOptions{},
                                                       guess.lambda0,
                                                       guess.tf,
                                                       std::nullopt,
                                                       &summary);
  std::printf("%s\n", summary.BriefReport().c_str());
  EXPECT_EQ(summary.target_n_rev, 8);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  ASSERT_TRUE(s.converged);
  EXPECT_LT(s.reintegration.pos_err, 1e-9);
  EXPECT_LT(s.reintegration.vel_err, 1e-9);
  EXPECT_LT(std::abs(s.reintegration.lm_tf), 1e-8 * s.lambda0.norm());
  EXPECT_LT(std::abs(s.reintegration.h0), 1e-8 * s.lambda0.norm());
  EXPECT_EQ(s.reintegration.n_rev, 8);
  // 1e-8 TU: the 5e-9 rounding of the figure plus the spread of two solves that each end within
  // 1e-9 of the target.
  EXPECT_NEAR(s.tf, 2.88379674, 1e-8);
}

// The stored 10 N approximate solution: its direct solve converges to the extremal that passes
// 30 km below the surface, and the continuation on the 200 km bound follows (shooting/README.md).
// PipelineOptions::interrupt is asked before the target continuation (ask 1; not needed here),
// before the continuation on the bound (ask 2) and before each of its steps (asks 3, 4, ...).
struct TenNewtonRun {
  IndirectSolution solution;
  PipelineSummary summary;
  int asks = 0;
};
TenNewtonRun ShootTenNewton(std::optional<int> yes_at_ask) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  const approx::ApproxSolution guide =
      approx::ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  TenNewtonRun run;
  PipelineOptions options;
  if (yes_at_ask) options.interrupt = [&run, yes_at_ask] { return ++run.asks == *yes_at_ask; };
  run.solution = ShootFromThrustHistory(
      ShootingProblem::FromCase(c), guide.trajectory, guide.n_rev, options, &run.summary);
  return run;
}

TEST(ShootPipelineTest, AnInterruptSkipsTheStagesAfterIt) {
  const TenNewtonRun full = ShootTenNewton(std::nullopt);
  ASSERT_TRUE(full.solution.converged) << full.summary.record.message;
  ASSERT_EQ(full.summary.altitude.termination, AltitudeContinuationTermination::kReachedBound);
  ASSERT_TRUE(full.summary.unconstrained.has_value());
  EXPECT_FALSE(full.summary.interrupted);

  // Before the continuation on the bound: the direct solve's extremal, as it was.
  const TenNewtonRun before = ShootTenNewton(2);
  EXPECT_TRUE(before.summary.interrupted);
  EXPECT_EQ(before.asks, 2);
  EXPECT_EQ(before.summary.altitude.termination, AltitudeContinuationTermination::kNotRun);
  EXPECT_FALSE(before.summary.unconstrained.has_value());
  ASSERT_TRUE(before.solution.converged);
  EXPECT_EQ(before.solution.tf, full.summary.unconstrained->tf);

  // Before the continuation's second step: it ends there, short of the bound, not converged.
  const TenNewtonRun during = ShootTenNewton(4);
  EXPECT_TRUE(during.summary.interrupted);
  EXPECT_EQ(during.asks, 4);
  EXPECT_EQ(during.summary.altitude.termination, AltitudeContinuationTermination::kStalled);
  EXPECT_NE(during.summary.altitude.message.find("interrupted"), std::string::npos)
      << during.summary.altitude.message;
  EXPECT_LT(during.summary.altitude.reached_bound_km,
            *cr3bp::BuiltinCase("10N").approx.min_altitude_km);
  EXPECT_FALSE(during.solution.converged);
  EXPECT_EQ(during.summary.record.status, ShootingStatus::kNotConverged);

  // Asked at every step and never saying yes: the same run.
  const TenNewtonRun asked = ShootTenNewton(-1);
  EXPECT_FALSE(asked.summary.interrupted);
  EXPECT_GT(asked.asks, 3);
  EXPECT_EQ(asked.solution.tf, full.solution.tf);
  EXPECT_EQ(asked.solution.lambda0, full.solution.lambda0);
}

TEST(IndirectSolutionIoTest, TheFileRoundTripsAndSaysWhatItMeans) {
  const Extremal e = MakeExtremal();
  IndirectSolution s;
  s.lambda0 = e.lambda;
  s.tf = e.tf;
  s.m_p = e.problem.engine.MassFlow() * e.tf;
  s.converged = true;
  s.reintegration = ShootingSolver(e.problem, ShootingSolver::Options{})
                        .Reintegrate(e.lambda, e.tf, /*samples=*/nullptr);
  SolveRecord record;
  record.source = "approx.json";
  record.status = ShootingStatus::kConverged;
  const json_io::Json j = ToJson(s, record, e.c);
  EXPECT_EQ(j.at("kind"), "indirect");
  EXPECT_EQ(j.at("lambda0").size(), 7u);
  EXPECT_EQ(j.at("residual").size(), 8u);
  for (const char* key : {"pos_err", "vel_err", "lm_tf", "H0", "H_drift"}) {
    EXPECT_TRUE(j.at("reintegration").contains(key)) << key;
  }
  // Through text, as a file is read: every double survives the 17-digit dump.
  const RecordedExtremal back =
      IndirectSolutionFromJson(json_io::Parse(json_io::Dump(j), "f.json"), e.c, "f.json");
  EXPECT_EQ(back.solution.lambda0, s.lambda0);
  EXPECT_EQ(back.solution.tf, s.tf);
  EXPECT_EQ(back.solution.reintegration.n_rev, s.reintegration.n_rev);
  EXPECT_TRUE(back.IsConverged());
  // Re-integrated on reading: the drawn extremal ends on its case's target by construction, so
  // the re-derived residuals are round-off and the rule judges it converged afresh.
  EXPECT_TRUE(back.solution.converged);
  EXPECT_LT(back.solution.reintegration.pos_err, 1e-10);
  EXPECT_LT(back.solution.reintegration.vel_err, 1e-10);
  EXPECT_EQ(back.solution.trajectory.back().t, s.tf);
  // A count the re-integration does not make is refused.
  json_io::Json wrong = j;
  wrong["n_rev"] = s.reintegration.n_rev + 1;
  EXPECT_THROW(IndirectSolutionFromJson(wrong, e.c, "f.json"), InputError);
}

// WithTolerances undoes TolerancesOf: every recorded number goes back to its field, away from the
// defaults (the reader judges a file with what it gives).
TEST(IndirectSolutionIoTest, RecordedTolerancesGoBackIntoTheirOptions) {
  const SolveTolerances t{1e-11, 2e-12, 3e-14, 4e-15, 5e-9, 6e-9, 7e-6, 8e-9, 9e-11};
  const SolveTolerances back = TolerancesOf(WithTolerances(ShootingSolver::Options{}, t));
  EXPECT_EQ(back.solve_abs, t.solve_abs);
  EXPECT_EQ(back.solve_rel, t.solve_rel);
  EXPECT_EQ(back.check_abs, t.check_abs);
  EXPECT_EQ(back.check_rel, t.check_rel);
  EXPECT_EQ(back.position, t.position);
  EXPECT_EQ(back.velocity, t.velocity);
  EXPECT_EQ(back.touch_altitude_km, t.touch_altitude_km);
  EXPECT_EQ(back.transversality, t.transversality);
  EXPECT_EQ(back.residual, t.residual);
}

// The file states the rule with the numbers of the solve that decided it, and records them as
// fields: options away from every default, so that a text written once for the defaults fails.
TEST(IndirectSolutionIoTest, TheFileStatesAndRecordsTheTolerancesUsed) {
  const Extremal e = MakeExtremal();
  IndirectSolution s;
  s.lambda0 = e.lambda;
  s.tf = e.tf;
  ShootingSolver::Options options;
  options.propagation = cr3bp::IntegratorOptions::WithTolerance(1e-12);
  options.reintegration = cr3bp::IntegratorOptions::WithTolerance(1e-15);
  options.position_tolerance = 2e-9;
  options.velocity_tolerance = 3e-9;
  options.touch_altitude_tolerance_km = 4e-6;
  options.transversality_tolerance = 5e-9;
  options.residual_tolerance = 6e-11;
  SolveRecord record;
  record.tolerances = TolerancesOf(options);
  const json_io::Json j = ToJson(s, record, e.c);
  const json_io::Json& t = j.at("tolerances");
  EXPECT_EQ(t.at("integrator"), "rkf78");
  EXPECT_EQ(t.at("solve_abs"), 1e-12);
  EXPECT_EQ(t.at("solve_rel"), 1e-12);
  EXPECT_EQ(t.at("check_abs"), 1e-15);
  EXPECT_EQ(t.at("check_rel"), 1e-15);
  EXPECT_EQ(t.at("pos_err_lu"), 2e-9);
  EXPECT_EQ(t.at("vel_err_vu"), 3e-9);
  EXPECT_EQ(t.at("touch_altitude_km"), 4e-6);
  EXPECT_EQ(t.at("touch_radial_speed_vu"), 3e-9);
  EXPECT_EQ(t.at("transversality"), 5e-9);
  EXPECT_EQ(t.at("residual"), 6e-11);
  const std::string description = j.at("description");
  for (const char* stated :
       {"by RKF78 at abs 1e-15, rel 1e-15 (the solve's own propagations: abs 1e-12, rel 1e-12)",
        "converged means pos_err < 2e-09 LU and vel_err < 3e-09 VU there",
        "|altitude - bound| < 4e-06 km and radial speed < 3e-09 VU",
        "|reintegration.transversality| < 5e-09",
        "|residual| <= 6e-11"}) {
    EXPECT_NE(description.find(stated), std::string::npos) << stated << "\n" << description;
  }
  EXPECT_EQ(description.find("1e-9"), std::string::npos) << description;
  // A record of no solve (a failed estimate) has none, and says so.
  const json_io::Json none = ToJson(s, SolveRecord{}, e.c);
  EXPECT_TRUE(none.at("tolerances").is_null());
  EXPECT_NE(none.at("description").get<std::string>().find("no solve ran"), std::string::npos);
}

TEST(IndirectSolutionIoTest, MalformedFilesNameTheField) {
  const Extremal e = MakeExtremal();
  IndirectSolution s;
  s.lambda0 = e.lambda;
  s.tf = e.tf;
  s.reintegration = ShootingSolver(e.problem, ShootingSolver::Options{})
                        .Reintegrate(e.lambda, e.tf, /*samples=*/nullptr);
  const json_io::Json good = ToJson(s, SolveRecord{}, e.c);
  const auto message = [&](const json_io::Json& j) {
    try {
      IndirectSolutionFromJson(j, e.c, "f.json");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  json_io::Json short_lambda = good;
  short_lambda["lambda0"].erase(6);
  EXPECT_NE(message(short_lambda).find("f.json: lambda0"), std::string::npos)
      << message(short_lambda);
  json_io::Json no_lv = good;
  for (int i = 3; i < 6; ++i) no_lv["lambda0"][i] = 0.0;
  EXPECT_EQ(message(no_lv),
            "f.json: lambda0 lv = lambda0[3:6] must not be zero: it sets the thrust direction");
  json_io::Json negative_tf = good;
  negative_tf["tf"] = -1.0;
  EXPECT_NE(message(negative_tf).find("f.json: tf"), std::string::npos) << message(negative_tf);
  EXPECT_EQ(message(good), "no error");
  // A file of another case is refused by its header.
  const cr3bp::Case other = cr3bp::BuiltinCase("5N");
  EXPECT_THROW(IndirectSolutionFromJson(good, other, "f.json"), InputError);
}

}  // namespace
}  // namespace lt3b::shooting
