// Minimum-fuel shooting (shooting/fuel_shooting.h): the residuals' exact Jacobian (costates, tf,
// eps; smoothed and bang-bang across switches) against central differences on the 10 N N_rev 5
// extremal, the fuel solution at tf = tf_min (the minimum-time one), the committed fuel extremal
// re-integrated and re-solved, and the input checks.

#include "shooting/fuel_shooting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "tests/ten_n_rev5.h"

namespace lt3b::shooting {
namespace {

using Extremal = testing::TenNRev5Extremal;
using testing::TenNRev5;

TEST(FuelShootingTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(FuelOptions{}.IsValid(&error)) << error;
  FuelOptions o;
  o.eps_min = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "FuelOptions::eps_min must be in (0, 1), got 1");
  o = FuelOptions{};
  o.start_scale = 0.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "FuelOptions::start_scale must be > 1, got 0.5");
}

// Central differences of the residuals against EvaluateFuel's Jacobian, relative to the column.
double WorstColumnError(
    const Extremal& e, const indirect::Costate& lambda, double tf, double eps, int* switches) {
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-14);
  const FuelEvaluation base = EvaluateFuel(e.problem, o, lambda, tf, eps, true);
  EXPECT_TRUE(base.ok) << base.detail;
  *switches = base.switches;
  double worst = 0.0;
  auto check = [&](const FuelVector& analytic, const FuelVector& fd, const char* what, int i) {
    const double err = (analytic - fd).norm() / std::max(1.0, fd.norm());
    if (err > worst) std::printf("  column %s %d: %.2e\n", what, i, err);
    worst = std::max(worst, err);
  };
  for (int i = 0; i < 7; ++i) {
    const double h = 1e-7 * std::max(1.0, std::abs(lambda[i]));
    indirect::Costate a = lambda, b = lambda;
    a[i] += h;
    b[i] -= h;
    const FuelVector fd = (EvaluateFuel(e.problem, o, a, tf, eps, false).residual -
                           EvaluateFuel(e.problem, o, b, tf, eps, false).residual) /
                          (2 * h);
    check(base.d_lambda.col(i), fd, "lambda", i);
  }
  const double h = 1e-7;
  check(base.d_tf,
        (EvaluateFuel(e.problem, o, lambda, tf + h, eps, false).residual -
         EvaluateFuel(e.problem, o, lambda, tf - h, eps, false).residual) /
            (2 * h),
        "tf",
        0);
  if (eps > 0.0) {
    check(base.d_eps,
          (EvaluateFuel(e.problem, o, lambda, tf, eps + h, false).residual -
           EvaluateFuel(e.problem, o, lambda, tf, eps - h, false).residual) /
              (2 * h),
          "eps",
          0);
  }
  return worst;
}

// Over 1.7 TU the residuals' sensitivities reach ~1e4: at h = 1e-7 the integration noise (1e-14
// relative) gives ~1e-7 relative, the switch location (1e-13 in time) ~1e-6.
constexpr double kJacobianTolerance = 1e-4;

// BriefReport is one line, as every Summary's; FullReport adds one line per stage.
TEST(FuelShootingTest, TheBriefReportIsOneLineAndTheFullOneListsTheStages) {
  FuelSummary summary;
  EXPECT_EQ(summary.BriefReport(),
            "Fuel homotopy: not run (SolveFuel was not called); last tf 0.00000000, eps 1; 0.00 s");
  summary.stages.push_back({"scale", "reached the target", 3, 10, 0.25});
  summary.stages.push_back({"bang-bang", "converged", 4, 5, 0.5});
  EXPECT_EQ(summary.BriefReport().find('\n'), std::string::npos);
  EXPECT_EQ(summary.FullReport(),
            summary.BriefReport() +
                "\n  scale     reached the target             3 points,   10 evaluations, 0.25 s"
                "\n  bang-bang converged                      4 points,    5 evaluations, 0.50 s");
}

TEST(FuelShootingTest, SmoothJacobianMatchesCentralDifferences) {
  const Extremal e = TenNRev5();
  const double k_star =
      MinimumTimeScale(e.problem, cr3bp::IntegratorOptions::WithTolerance(1e-13), e.lambda, e.tf);
  ASSERT_TRUE(std::isfinite(k_star));
  int switches = 0;
  // Below k* the throttle is partial near the minimum of c |lv| / m + lm.
  const double worst = WorstColumnError(e, 0.8 * k_star * e.lambda, 1.05 * e.tf, 0.5, &switches);
  std::printf("smoothed eps 0.5: worst column %.2e\n", worst);
  EXPECT_LT(worst, kJacobianTolerance);
}

TEST(FuelShootingTest, BangBangJacobianMatchesCentralDifferences) {
  const Extremal e = TenNRev5();
  const double k_star =
      MinimumTimeScale(e.problem, cr3bp::IntegratorOptions::WithTolerance(1e-13), e.lambda, e.tf);
  int switches = 0;
  const double worst = WorstColumnError(e, 0.4 * k_star * e.lambda, e.tf, 0.0, &switches);
  std::printf("bang-bang across %d switches: worst column %.2e\n", switches, worst);
  ASSERT_GE(switches, 2);
  EXPECT_LT(worst, kJacobianTolerance);
}

TEST(FuelShootingTest, AtTheMinimumTimeTheFuelSolutionIsTheMinimumTimeOne) {
  const Extremal e = TenNRev5();
  FuelSummary summary;
  const FuelSolution s =
      SolveFuelFromMinimumTime(e.problem, e.lambda, e.tf, e.tf, FuelOptions{}, &summary);
  EXPECT_TRUE(s.converged) << summary.BriefReport();
  EXPECT_TRUE(s.reintegration.switches.empty());
  // Full thrust throughout: m_p = (tmax / c) tf_min, to the integration's round-off.
  EXPECT_NEAR(1.0 - s.reintegration.m_final, e.c.engine().MassFlow() * e.tf, 1e-13);
  EXPECT_LT(s.reintegration.pos_err, 1e-9);
  EXPECT_LT(s.reintegration.vel_err, 1e-9);
}

TEST(FuelShootingTest, TfBelowTheMinimumTimeIsInvalidInput) {
  const Extremal e = TenNRev5();
  FuelSummary summary;
  const FuelSolution s =
      SolveFuelFromMinimumTime(e.problem, e.lambda, e.tf, 0.99 * e.tf, FuelOptions{}, &summary);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(summary.termination, FuelTermination::kInvalidInput);
  EXPECT_EQ(summary.message.rfind("tf must be finite and >= the family's minimum time", 0), 0u)
      << summary.message;
}

// A homotopy that runs out of time is a status with the last eps and tf reached, not an
// exception; its solution says converged: false.
TEST(FuelShootingTest, AStalledHomotopyIsNotConvergedWithTheLastEpsAndTf) {
  const Extremal e = TenNRev5();
  FuelOptions o;
  o.max_wall_s = 0.3;  // stage A and part of B on this extremal (~2 s in all for A and B)
  FuelSummary summary;
  const FuelSolution s =
      SolveFuelFromMinimumTime(e.problem, e.lambda, e.tf, 1.1 * e.tf, o, &summary);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(summary.termination, FuelTermination::kNotConverged) << summary.BriefReport();
  EXPECT_GE(summary.last_tf, e.tf);
  EXPECT_LT(summary.last_tf, 1.1 * e.tf);
  EXPECT_EQ(summary.last_eps, 1.0);
}

// A sweep's step: from the bang-bang solution at 1.1 tf_min to 1.2 tf_min through the smoothed
// solution it landed from, continued on tf at that eps. The next point is the same family's
// (N_rev 5), converged by the bang-bang re-integration, with S = 0 at its switches, and spends less
// than the one before.
TEST(FuelShootingTest, ASweepStepStaysInTheFamily) {
  const Extremal e = TenNRev5();
  FuelSummary first;
  const FuelSolution a =
      SolveFuelFromMinimumTime(e.problem, e.lambda, e.tf, 1.1 * e.tf, FuelOptions{}, &first);
  ASSERT_TRUE(a.converged) << first.BriefReport();
  ASSERT_GT(a.eps_smoothed, 0.0);
  ASSERT_LT(a.eps_smoothed, 1.0);
  FuelSummary next;
  const FuelSolution b = SolveFuelFromFuel(e.problem, a, 1.2 * e.tf, FuelOptions{}, &next);
  ASSERT_TRUE(b.converged) << next.BriefReport();
  ASSERT_FALSE(next.stages.empty());
  EXPECT_EQ(next.stages.front().name, "tf");
  EXPECT_EQ(b.reintegration.n_rev, a.reintegration.n_rev);
  EXPECT_LT(b.reintegration.max_switch_s, 1e-10);
  EXPECT_GT(b.reintegration.m_final, a.reintegration.m_final);
}

// The committed fuel extremal (docs/10N/fuel/fuel.json, N_rev 5 at 1.1 tf_min) from its numbers
// alone, and Newton on the bang-bang problem back to it from a perturbed start.
TEST(FuelShootingTest, TheCommittedFuelExtremalReintegratesAndResolves) {
  const Extremal e = TenNRev5();
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/docs/10N/fuel/fuel.json";
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  indirect::Costate lambda;
  for (int i = 0; i < 7; ++i) lambda[i] = j.at("lambda0").at(i).get<double>();
  const double tf = j.at("tf").get<double>();
  const FuelReintegration r =
      ReintegrateFuel(e.problem, cr3bp::IntegratorOptions::WithTolerance(1e-14), lambda, tf, 0.0);
  EXPECT_LT(r.pos_err, 1e-8);
  EXPECT_LT(r.vel_err, 1e-8);
  EXPECT_LT(std::abs(r.lm_tf), 1e-8);
  EXPECT_LT(r.max_switch_s, 1e-10);
  EXPECT_EQ(r.switches.size(), j.at("switches").size());
  EXPECT_NEAR(1.0 - r.m_final, j.at("m_p").get<double>(), 1e-10);
  // Below the family's minimum-time propellant.
  EXPECT_LT(1.0 - r.m_final, e.c.engine().MassFlow() * e.tf);

  indirect::Costate start = lambda;
  start *= 1.0 + 1e-7;
  FuelSummary summary;
  const FuelSolution s = SolveBangBang(e.problem, start, tf, FuelOptions{}, &summary);
  EXPECT_TRUE(s.converged) << summary.BriefReport();
  EXPECT_LT((s.lambda0 - lambda).norm(), 1e-6 * lambda.norm());
}

}  // namespace
}  // namespace lt3b::shooting
