#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cr3bp/case.h"
#include "shooting/finest_tolerance.h"
#include "shooting/shooting_solver.h"
#include "shooting/target_continuation.h"
#include "tests/shooting_extremal.h"
#include "tests/test_util.h"

namespace lt3b::shooting {
namespace {

using cr3bp::IntegratorOptions;
using indirect::Costate;
using indirect::Propagation;
using indirect::PropagationStatus;
using indirect::StateCostate;
using lt3b::testing::CentralDifference;
using lt3b::testing::NearRelative;

// The synthetic extremal (tests/shooting_extremal.h); its end point is the target.
using Extremal = lt3b::testing::ShootingExtremal;
Extremal DrawExtremal(std::uint64_t seed, double tf) {
  return lt3b::testing::DrawShootingExtremal(seed, tf);
}

constexpr std::uint64_t kSeed = 2024;
// A 1 TU arc: about three revolutions of the GTO, long enough for the STM to be far from the
// identity, short enough to keep the file well under its time budget.
constexpr double kTf = 1.0;

TEST(ShootingSolverTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ShootingSolver::Options{}.IsValid(&error)) << error;
  ShootingSolver::Options bad;
  bad.max_iterations = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "ShootingSolver::Options::max_iterations must be >= 1, got 0");
  bad = ShootingSolver::Options{};
  bad.reintegration.abs_tolerance = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error,
            "ShootingSolver::Options::reintegration: IntegratorOptions::abs_tolerance must be > 0, "
            "got 0");
  // trust_region_strategy has no invalid value to test: Ceres' enum holds only its two strategies
  // (casting any other integer into it is undefined behaviour, which UBSan reports).
  bad = ShootingSolver::Options{};
  bad.max_wall_s = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "ShootingSolver::Options::max_wall_s must be > 0");
  bad = ShootingSolver::Options{};
  bad.transversality_tolerance = std::nan("");
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "ShootingSolver::Options::transversality_tolerance must be > 0");
  ShootingSolver::Summary summary;
  EXPECT_EQ(summary.message, "Solve was not called");
  bad = ShootingSolver::Options{};
  bad.position_tolerance = 0.0;
  ShootingSolver(ShootingProblem::FromCase(cr3bp::BuiltinCase("10N")), bad)
      .Solve(Costate(Costate::Ones()), 1.0, &summary);
  EXPECT_EQ(summary.status, ShootingStatus::kInvalidOptions);
  EXPECT_EQ(summary.message, "ShootingSolver::Options::position_tolerance must be > 0");
  EXPECT_FALSE(summary.tolerances.has_value());  // options that are not valid ran nothing
}

// Ceres' Summary starts as "Solve was not called"; ours says so in its status too, so that no
// caller has to recognise the default message.
TEST(ShootingSolverTest, ASummaryStartsNotRun) {
  const ShootingSolver::Summary summary;
  EXPECT_EQ(summary.status, ShootingStatus::kNotRun);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_EQ(summary.BriefReport(),
            "not run: 0 iterations (0 successful), |residual| 0.000e+00 -> 0.000e+00, 0.000 s "
            "(solve 0.000 s, re-integration 0.000 s); Solve was not called");
  const std::string full = summary.FullReport();
  EXPECT_EQ(full.substr(0, full.find('\n', full.find('\n') + 1)),
            "Shooting summary (single)\n  status                not run");
  EXPECT_EQ(full.substr(full.rfind('\n') + 1), "  Ceres                 not run");
  EXPECT_EQ(std::count(full.begin(), full.end(), '\n'), 6);  // no tolerances: nothing ran
}

// The one rule, on hand-made re-integrations at and around each threshold: every condition is
// strict (below its tolerance), and each tolerance is taken from the options given, not a default
// (position_tolerance 2e-9, twice the default, decides the first two).
TEST(ShootingSolverTest, ConvergenceIsDecidedByTheStatedTolerances) {
  ShootingSolver::Options options;
  options.position_tolerance = 2e-9;
  const ShootingProblem problem = ShootingProblem::FromCase(cr3bp::BuiltinCase("10N"));
  ASSERT_TRUE(problem.min_altitude_km.has_value());
  const double bound_km = *problem.min_altitude_km;
  const auto converged = [&](const Reintegration& r) {
    return CheckConvergence(problem, options, r).converged;
  };
  Reintegration r;
  EXPECT_TRUE(converged(r));
  r.pos_err = 1.9e-9;  // inside 2e-9, outside the default 1e-9
  EXPECT_TRUE(converged(r));
  EXPECT_EQ(CheckConvergence(problem, options, r).message,
            "re-integration: reached the final time, pos_err 1.900e-09 LU, vel_err 0.000e+00 VU "
            "(tolerances 2.0e-09, 1.0e-09)");
  r.pos_err = 2e-9;
  EXPECT_FALSE(converged(r));
  r = Reintegration{};
  r.vel_err = 1e-9;
  EXPECT_FALSE(converged(r));
  r = Reintegration{};
  r.status = PropagationStatus::kHitPrimary;
  EXPECT_FALSE(converged(r));
  r = Reintegration{};
  r.transversality = -1.1e-9;
  EXPECT_FALSE(converged(r));
  r = Reintegration{};
  r.touches.push_back({bound_km + 0.9e-6, 0.0, 0.0, cr3bp::Vector3::Zero()});
  EXPECT_TRUE(converged(r));
  r.touches.push_back({bound_km - 1.1e-6, 0.0, 0.0, cr3bp::Vector3::Zero()});
  const ConvergenceCheck low = CheckConvergence(problem, options, r, 2);
  EXPECT_FALSE(low.converged);
  constexpr double kKmRounding = 1e-13;  // 200 km - 1.1e-6 km carries 200's ulp (2.8e-14)
  EXPECT_NEAR(low.touch_gap_km, 1.1e-6, kKmRounding);
  EXPECT_NE(low.message.find(", 2 touches: |altitude - bound| <= 1.100e-06 km"), std::string::npos)
      << low.message;
  // The radial speed d.v / |d| = (dS/dt) / (2 |d|), |d| the bound's radius at a touch.
  r.touches = {{bound_km, 2.0 * problem.Bound().radius() * 1.1e-9, 0.0, cr3bp::Vector3::Zero()}};
  EXPECT_FALSE(converged(r));
  constexpr double kSpeedRounding = 1e-22;  // a few ulps of 1.1e-9
  EXPECT_NEAR(CheckConvergence(problem, options, r, 1).touch_speed, 1.1e-9, kSpeedRounding);
}

TEST(ShootingSolverTest, UnitFormRoundTrips) {
  constexpr double kRounding = 1e-14;
  Costate lambda;
  lambda << 0.3, -1.2, 0.05, 2.0, -0.7, 0.1, 0.4;
  const UnitCostate z = ToUnitForm(lambda);
  EXPECT_NEAR(z.norm(), 1.0, kRounding);
  EXPECT_GT(z[0], 0.0);
  EXPECT_LT((ToMultiplierOne(z) - lambda).norm(), kRounding * lambda.norm());
}

// The Jacobian Ceres sees (STM, flow and the closed-form H row) against fourth-order central
// differences of the residuals at the synthetic extremal, where Newton's steps are taken. (At
// points 1 % off this one lv(t) passes near zero, the thrust direction turns abruptly and no step
// size resolves the derivative.)
TEST(ShootingSolverTest, JacobianMatchesCentralDifferences) {
  // Steps relative to the size of the unknowns: the thrust direction -lv/|lv| turns by ~h/|lv|,
  // so a fixed step would be large against this extremal's small [lr, lv] (~2e-3 in the unit
  // form, whereas lm(0) is ~0.2). 1e-3 of |[lr, lv]| keeps the O((h/|lv|)^4) truncation near
  // 1e-12 while the residuals' RKF78 noise at 1e-13, divided by the step, stays ~1e-7 of a row.
  constexpr double kRelativeStep = 1e-3;
  constexpr double kAgreement = 1e-5;  // relative to the largest entry of each row
  const Extremal e = DrawExtremal(kSeed, kTf);
  const ShootingCostFunction cost(e.problem, cr3bp::IntegratorOptions::WithTolerance(1e-13));
  const UnitCostate z = ToUnitForm(e.lambda);
  const double tf = kTf;
  const double costate_scale = z.segment<6>(1).norm();

  Residuals r;
  JacobianZ jz;
  JacobianTf jt;
  const double* parameters[] = {z.data(), &tf};
  double* jacobians[] = {jz.data(), jt.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));

  auto residual_at = [&](const UnitCostate& zz, double t) {
    Residuals out;
    const double* p[] = {zz.data(), &t};
    EXPECT_TRUE(cost.Evaluate(p, out.data(), nullptr));
    return out;
  };
  Eigen::Matrix<double, kResidualSize, kUnitCostateSize + 1> numeric;
  for (int j = 0; j < kUnitCostateSize; ++j) {
    numeric.col(j) = CentralDifference(
        [&](double h) {
          UnitCostate zz = z;
          zz[j] += h;
          return residual_at(zz, tf);
        },
        kRelativeStep * (j == 0 ? 1.0 : costate_scale));
  }
  numeric.col(kUnitCostateSize) =
      CentralDifference([&](double h) { return residual_at(z, tf + h); }, kRelativeStep);
  Eigen::Matrix<double, kResidualSize, kUnitCostateSize + 1> analytic;
  analytic << jz, jt;
  for (int i = 0; i < kResidualSize; ++i) {
    const double row_scale = analytic.row(i).cwiseAbs().maxCoeff();
    for (int j = 0; j <= kUnitCostateSize; ++j) {
      EXPECT_TRUE(NearRelative(analytic(i, j), numeric(i, j), kAgreement, row_scale))
          << "d r" << i << " / d p" << j << ": " << analytic(i, j) << " vs " << numeric(i, j);
    }
  }
}

// From a guess 1e-3 off (relative, every component and tf) the solver recovers the
// extremal's lambda(0) and tf, and its own re-integration says converged.
TEST(ShootingSolverTest, RecoversASyntheticExtremal) {
  // The solve stops at |residual| <= 1e-10 and the Jacobian's smallest singular value here is
  // ~4e-3 (measured): the unknowns are then within ~3e-8 of the extremal, well inside 1e-6.
  constexpr double kRecovery = 1e-6;
  constexpr double kPerturbation = 1e-3;
  constexpr int kIterationCap = 10;  // measured 5: Newton's rate from 1e-3
  const Extremal e = DrawExtremal(kSeed, kTf);
  std::mt19937_64 engine(kSeed + 1);
  std::normal_distribution<double> normal;
  Costate guess = e.lambda;
  for (int i = 0; i < 7; ++i) guess[i] *= 1.0 + kPerturbation * normal(engine);
  const double tf_guess = e.tf * (1.0 + kPerturbation);

  ShootingSolver::Options options;
  options.max_iterations = kIterationCap;
  const ShootingSolver solver(e.problem, options);
  ShootingSolver::Summary summary;
  const IndirectSolution s = solver.Solve(guess, tf_guess, &summary);
  std::printf("%s\n%s\n", summary.BriefReport().c_str(), summary.ceres_report.c_str());
  ASSERT_EQ(summary.status, ShootingStatus::kConverged) << summary.message;
  EXPECT_TRUE(s.converged);
  EXPECT_LE(summary.iterations, kIterationCap);
  // The summary keeps the numbers it ran with, and its full report says them.
  ASSERT_TRUE(summary.tolerances.has_value());
  EXPECT_EQ(summary.tolerances->solve_rel, options.propagation.rel_tolerance);
  EXPECT_EQ(summary.tolerances->check_rel, options.reintegration.rel_tolerance);
  EXPECT_EQ(summary.tolerances->position, options.position_tolerance);
  EXPECT_NE(summary.FullReport().find("\n  tolerances            RKF78 solve 1.0e-13/1.0e-13, "
                                      "check 1.0e-14/1.0e-14 (abs/rel); pos 1.0e-09 LU"),
            std::string::npos)
      << summary.FullReport();
  EXPECT_TRUE(NearRelative(s.tf, e.tf, kRecovery));
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(NearRelative(s.lambda0[i], e.lambda[i], kRecovery, e.lambda.norm()))
        << "lambda" << i << ": " << s.lambda0[i] << " vs " << e.lambda[i];
  }
  // The transversality conditions hold on the re-integration too, to the solve's accuracy scaled
  // by |lambda| (the multiplier-1 form).
  constexpr double kTransversality = 1e-8;
  EXPECT_LT(std::abs(s.reintegration.lm_tf), kTransversality * e.lambda.norm());
  EXPECT_LT(std::abs(s.reintegration.h0), kTransversality * e.lambda.norm());
  // H is conserved along the extremal to the RKF78 error of the re-integration at 1e-14.
  constexpr double kDrift = 1e-9;
  EXPECT_LT(s.reintegration.h_drift, kDrift * e.lambda.norm());
  EXPECT_NEAR(s.m_p, e.problem.engine.MassFlow() * s.tf, 1e-15);
  EXPECT_FALSE(s.trajectory.empty());
}

// "Converged" is checked, not assumed: the verdict is the tight re-integration's, whatever Ceres
// says of its own loosely integrated residuals. From the exact costates, Ceres cannot meet its
// residual tolerance through the integration noise, yet the answer is converged; from a guess
// 1e-3 off, Ceres stops near the loose integration's solution, which misses the target.
TEST(ShootingSolverTest, TheReintegrationDecidesNotCeres) {
  constexpr double kLooseTolerance = 1e-7;  // RKF78 per step: ~1e-6 noise in the residuals
  constexpr double kPerturbation = 1e-3;
  const Extremal e = DrawExtremal(kSeed, kTf);
  ShootingSolver::Options options;
  options.propagation = cr3bp::IntegratorOptions::WithTolerance(kLooseTolerance);
  const ShootingSolver solver(e.problem, options);
  ShootingSolver::Summary summary;
  IndirectSolution s = solver.Solve(e.lambda, e.tf, &summary);
  std::printf("exact: %s\n", summary.BriefReport().c_str());
  EXPECT_GT(summary.final_residual_norm, options.residual_tolerance);
  EXPECT_EQ(summary.status, ShootingStatus::kConverged);
  EXPECT_TRUE(s.converged);

  std::mt19937_64 engine(kSeed + 1);
  std::normal_distribution<double> normal;
  Costate guess = e.lambda;
  for (int i = 0; i < 7; ++i) guess[i] *= 1.0 + kPerturbation * normal(engine);
  s = solver.Solve(guess, e.tf * (1.0 + kPerturbation), &summary);
  std::printf("perturbed: %s\n", summary.BriefReport().c_str());
  EXPECT_EQ(summary.status, ShootingStatus::kNotConverged);
  EXPECT_FALSE(s.converged);
  EXPECT_GT(s.reintegration.pos_err, options.position_tolerance);
}

// SolveTighter's chain: each solve's integration 10 times tighter than the last and its check 10
// times tighter still, the check never below kFinestCheckTolerance (1e-16, where RKF78's end
// point stops converging), down to the tightening's tightest solve. A verdict no integration can
// give (1e-30 LU and VU) runs the chain to its end: from the defaults (solve 1e-13, check 1e-14)
// the default tightening stops at a solve at 1e-14 checked at 1e-15, one tightened to 1e-16 goes
// on to 1e-15 and 1e-16, both checked at 1e-16.
TEST(ShootingSolverTest, TighteningStopsItsCheckAtTheFinestTolerance) {
  const Extremal e = DrawExtremal(kSeed, kTf);
  ShootingSolver::Options options;
  options.position_tolerance = options.velocity_tolerance = 1e-30;
  const auto chain = [&](const Tightening& tightening) {
    ShootingSolver::Summary summary;
    IndirectSolution s = ShootingSolver(e.problem, options).Solve(e.lambda, e.tf, &summary);
    EXPECT_EQ(summary.status, ShootingStatus::kNotConverged) << summary.message;
    std::vector<std::string> lines;
    s = SolveTighter(
        e.problem, options, tightening, std::move(s), &summary, [&](const std::string& l) {
          lines.push_back(l.substr(0, l.find(':')));
        });
    EXPECT_FALSE(s.converged);
    EXPECT_TRUE(summary.tolerances.has_value());
    return std::make_pair(lines, summary.tolerances.value_or(SolveTolerances{}));
  };
  const auto [default_lines, default_last] = chain(Tightening{});
  EXPECT_EQ(default_lines,
            std::vector<std::string>{"solve again with the integration at 1e-14 (check at 1e-15)"});
  EXPECT_DOUBLE_EQ(default_last.check_rel, 1e-15);
  Tightening finest;
  finest.tightest_solve_tolerance = kFinestCheckTolerance;
  const auto [lines, last] = chain(finest);
  EXPECT_EQ(
      lines,
      (std::vector<std::string>{"solve again with the integration at 1e-14 (check at 1e-15)",
                                "solve again with the integration at 1e-15 (check at 1e-16)",
                                "solve again with the integration at 1e-16 (check at 1e-16)"}));
  EXPECT_DOUBLE_EQ(last.solve_rel, 1e-16);
  EXPECT_EQ(last.check_rel, kFinestCheckTolerance);
}

// METHOD.md §5: random costates almost never converge on the real 10 N transfer. The solver
// must say so as a status with a reason within its iteration cap, not throw or report success.
TEST(ShootingSolverTest, RandomCostatesFailWithAReason) {
  constexpr int kIterationCap = 15;
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  std::mt19937_64 engine(kSeed);
  std::normal_distribution<double> normal;
  Costate guess;
  for (int i = 0; i < 7; ++i) guess[i] = normal(engine);
  ShootingSolver::Options options;
  options.max_iterations = kIterationCap;
  const ShootingSolver solver(ShootingProblem::FromCase(c), options);
  ShootingSolver::Summary summary;
  const IndirectSolution s = solver.Solve(guess, 1.8, &summary);
  std::printf("%s\n", summary.BriefReport().c_str());
  EXPECT_FALSE(s.converged);
  EXPECT_NE(summary.status, ShootingStatus::kConverged);
  EXPECT_FALSE(summary.message.empty());
  EXPECT_LE(summary.iterations, kIterationCap + 1);  // Ceres counts the initial evaluation as 0
}

// The fallback of lt3b shoot: from a guess 3e-2 off, whose own extremal ends far from the
// target, the continuation on the target state walks to the extremal and recovers it.
TEST(TargetContinuationTest, ReachesTheTargetFromAFarGuess) {
  constexpr double kPerturbation = 3e-2;
  // The last solve starts close to the answer and stops at |residual| <= 1e-10, as in
  // RecoversASyntheticExtremal.
  constexpr double kRecovery = 1e-6;
  const Extremal e = DrawExtremal(kSeed, kTf);
  std::mt19937_64 engine(kSeed + 2);
  std::normal_distribution<double> normal;
  Costate guess = e.lambda;
  for (int i = 0; i < 7; ++i) guess[i] *= 1.0 + kPerturbation * normal(engine);
  const ShootingSolver::Options options;
  const int n_rev = ShootingSolver(e.problem, options).Reintegrate(e.lambda, e.tf, nullptr).n_rev;
  ContinuationSummary summary;
  const IndirectSolution s = SolveByTargetContinuation(
      e.problem, options, ContinuationOptions{}, guess, e.tf, n_rev, &summary);
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_EQ(summary.termination, ContinuationTermination::kReachedTarget);
  EXPECT_TRUE(s.converged);
  EXPECT_TRUE(NearRelative(s.tf, e.tf, kRecovery));
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(NearRelative(s.lambda0[i], e.lambda[i], kRecovery, e.lambda.norm()))
        << "lambda" << i << ": " << s.lambda0[i] << " vs " << e.lambda[i];
  }
}

TEST(TargetContinuationTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ContinuationOptions{}.IsValid(&error)) << error;
  ContinuationOptions bad;
  bad.arclength.max_step = 0.01;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error,
            "ContinuationOptions::arclength: ArclengthOptions::initial_step must be in "
            "[min_step, max_step], got 0.05");
}

// A target continuation's summary carries its end as a status, as every Summary does: not run
// until called, and a bad option is its own status before anything is propagated.
TEST(TargetContinuationTest, TheSummarySaysHowItEnded) {
  const ContinuationSummary not_run;
  EXPECT_EQ(not_run.termination, ContinuationTermination::kNotRun);
  EXPECT_FALSE(not_run.IsSolutionUsable());
  EXPECT_EQ(not_run.BriefReport(),
            "stopped at s = 0.0000: 0 Ceres iterations, 0.000 s; SolveByTargetContinuation was not "
            "called");
  EXPECT_NE(not_run.FullReport().find("\n  termination   not run\n"), std::string::npos);

  const Extremal e = DrawExtremal(kSeed, kTf);
  ContinuationOptions bad;
  bad.start_tolerance = 0.0;
  ContinuationSummary summary;
  const IndirectSolution s = SolveByTargetContinuation(
      e.problem, ShootingSolver::Options{}, bad, e.lambda, e.tf, std::nullopt, &summary);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(summary.termination, ContinuationTermination::kInvalidOptions);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_EQ(summary.message, "ContinuationOptions::start_tolerance must be > 0, got 0");
}

TEST(ShootingSolverTest, InvalidGuessIsAStatus) {
  const Extremal e = DrawExtremal(kSeed, kTf);
  const ShootingSolver solver(e.problem, ShootingSolver::Options{});
  ShootingSolver::Summary summary;
  solver.Solve(e.lambda, -1.0, &summary);
  EXPECT_EQ(summary.status, ShootingStatus::kInvalidGuess);
  EXPECT_EQ(
      summary.message,
      "the guess does not propagate to tf: tf <= 0, |lv(0)| = 0, non-finite or a primary hit");
}

}  // namespace
}  // namespace lt3b::shooting
