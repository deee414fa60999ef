// The free insertion phase on the halo (shooting/README.md, "The free insertion phase"): the tau
// column and the transversality row of the shooting Jacobian against central differences, and a
// free-phase solve from a committed fixed-point extremal whose end point an independent
// propagation of the halo confirms.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/halo.h"
#include "cr3bp/integrator.h"
#include "cr3bp/json_io.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"
#include "tests/shooting_extremal.h"
#include "tests/test_util.h"

namespace lt3b::shooting {
namespace {

using lt3b::testing::CentralDifference;
using lt3b::testing::NearRelative;

constexpr int kFreeRows = kResidualSize + 1;

// The 10 N case's halo, as `--arrival halo` builds it.
HaloArrival TenNewtonHalo() {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const cr3bp::CaseHalo halo = cr3bp::CorrectCaseTarget(c, cr3bp::HaloCorrectorOptions{}, c.mu);
  EXPECT_TRUE(halo.correction.summary.IsSolutionUsable()) << halo.correction.summary.BriefReport();
  return {halo.correction.orbit, halo.target_tau};
}

// Every column (z, tf, tau) of every row, the transversality row included, against fourth-order
// central differences at the synthetic extremal (tests/shooting_extremal.h) with the 10 N halo as
// its arrival, at a phase a quarter period from the reference crossing (where f(X_h) has all its
// components and the tau derivatives are not small). The end point is not on the halo: the
// Jacobian is exact everywhere, not only at a solution.
TEST(FreePhaseTest, JacobianMatchesCentralDifferences) {
  // As tests/shooting_test.cc: steps 1e-3 of |[lr, lv]| for the costates and of 1 for tf; tau's
  // step is 1e-3 TU (the orbit's flow is smooth on that scale: period ~2.7 TU).
  constexpr double kRelativeStep = 1e-3;
  constexpr double kTauStep = 1e-3;
  constexpr double kAgreement = 1e-5;  // relative to the largest entry of each row
  constexpr double kTf = 1.0;
  const lt3b::testing::ShootingExtremal e = lt3b::testing::DrawShootingExtremal(2024, kTf);
  ShootingProblem problem = e.problem;
  problem.arrival = TenNewtonHalo();
  const double tau = 0.25 * problem.arrival->orbit.period();
  const ShootingCostFunction cost(problem, cr3bp::IntegratorOptions::WithTolerance(1e-13));
  ASSERT_EQ(cost.rows(), kFreeRows);
  const UnitCostate z = ToUnitForm(e.lambda);
  const double costate_scale = z.segment<6>(1).norm();

  using Rows = Eigen::Matrix<double, kFreeRows, 1>;
  Rows r;
  Eigen::Matrix<double, kFreeRows, kUnitCostateSize, Eigen::RowMajor> jz;
  Rows jt, jtau;
  const double tf = kTf;
  const double* parameters[] = {z.data(), &tf, &tau};
  double* jacobians[] = {jz.data(), jt.data(), jtau.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
  // Independently of the cost function: the end rows are x(tf) - X_h(tau) and the last row
  // [lr, lv](tf) . f(X_h(tau)) / z[0], from the orbit's own X_h and a plain propagation.
  const std::optional<cr3bp::Vector6> x_h = problem.arrival->orbit.StateAt(tau);
  ASSERT_TRUE(x_h.has_value());
  const indirect::MinTimePropagator propagator(
      indirect::MinTimeSystem(problem.engine, problem.mu, 0.0),
      cr3bp::IntegratorOptions::WithTolerance(1e-13),
      problem.lu_km);
  indirect::StateCostate y0;
  y0 << problem.initial, 1.0, z.tail<7>();
  const indirect::Propagation run = propagator.Propagate(y0, 0.0, tf);
  // The cost function's propagation carries the STM, whose error control takes other steps than
  // this plain one: the two end points differ by ~2e-11 on this 1 TU arc (measured).
  constexpr double kSameIntegration = 1e-10;
  EXPECT_LT((r.head<6>() - (run.final_state.head<6>() - *x_h)).norm(), kSameIntegration);
  EXPECT_NEAR(
      r[kResidualSize],
      run.final_state.segment<6>(indirect::kLr).dot(cr3bp::BallisticDerivative(*x_h, problem.mu)) /
          z[0],
      kSameIntegration * std::abs(r[kResidualSize]) + kSameIntegration);

  auto residual_at = [&](const UnitCostate& zz, double t, double phase) {
    Rows out;
    const double* p[] = {zz.data(), &t, &phase};
    EXPECT_TRUE(cost.Evaluate(p, out.data(), nullptr));
    return out;
  };
  Eigen::Matrix<double, kFreeRows, kUnitCostateSize + 2> numeric, analytic;
  for (int j = 0; j < kUnitCostateSize; ++j) {
    numeric.col(j) = CentralDifference(
        [&](double h) {
          UnitCostate zz = z;
          zz[j] += h;
          return residual_at(zz, tf, tau);
        },
        kRelativeStep * (j == 0 ? z[0] : costate_scale));
  }
  numeric.col(kUnitCostateSize) =
      CentralDifference([&](double h) { return residual_at(z, tf + h, tau); }, kRelativeStep);
  numeric.col(kUnitCostateSize + 1) =
      CentralDifference([&](double h) { return residual_at(z, tf, tau + h); }, kTauStep);
  analytic << jz, jt, jtau;
  for (int i = 0; i < kFreeRows; ++i) {
    const double row_scale = analytic.row(i).cwiseAbs().maxCoeff();
    for (int j = 0; j < kUnitCostateSize + 2; ++j) {
      EXPECT_TRUE(NearRelative(analytic(i, j), numeric(i, j), kAgreement, row_scale))
          << "d r" << i << " / d p" << j << ": " << analytic(i, j) << " vs " << numeric(i, j);
    }
  }
  // The tau column of the end rows is -dX_h/dtau: not zero, so the test above tests something.
  EXPECT_GT(jtau.head<6>().norm(), 0.1);
}

// With a touch of the altitude bound (the multi-arc problem): the transversality row in every
// column (the touch's t and nu included) and tau's column in every row, at the committed 10 N
// N_rev 5 extremal under 200 km (tests/data/10N_verify_indirect.json, one touch) with tau at 0.3
// TU, near its free-phase optimum. Steps as tests/altitude_bound_test.cc takes them on its
// multi-arc Jacobian (1e-6 of each block's size: five revolutions after the touch amplify
// second-order terms).
TEST(FreePhaseTest, MultiArcJacobianMatchesCentralDifferences) {
  constexpr double kRelativeStep = 1e-6;
  constexpr double kTauStep = 1e-6;
  constexpr double kAgreement = 1e-5;  // relative to the largest entry of each row
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect.json";
  const RecordedExtremal file =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  ASSERT_EQ(file.solution.touches.size(), 1u);
  ShootingProblem problem = ShootingProblem::FromCase(c);
  problem.arrival = TenNewtonHalo();
  const ShootingCostFunction cost(problem,
                                  cr3bp::IntegratorOptions::WithTolerance(1e-13),
                                  ShootingCostFunction::Clock::time_point::max(),
                                  1);
  constexpr int kRows = kResidualSize + 2 + 1;
  ASSERT_EQ(cost.rows(), kRows);
  const UnitCostate z = ToUnitForm(file.solution.lambda0);
  const double tf = file.solution.tf;
  // nu in z's scale, as the solver hands it to the cost function.
  const double touch[2] = {file.solution.touches[0].t, file.solution.touches[0].nu * z[0]};
  const double tau = 0.3;

  const auto residual_at = [&](const UnitCostate& zz, double t, const double* k, double phase) {
    Eigen::Matrix<double, kRows, 1> out;
    const double* p[] = {zz.data(), &t, k, &phase};
    EXPECT_TRUE(cost.Evaluate(p, out.data(), nullptr));
    return out;
  };
  Eigen::Matrix<double, kRows, 1> r, jt, jtau;
  Eigen::Matrix<double, kRows, kUnitCostateSize, Eigen::RowMajor> jz;
  Eigen::Matrix<double, kRows, 2, Eigen::RowMajor> jk;
  const double* parameters[] = {z.data(), &tf, touch, &tau};
  double* jacobians[] = {jz.data(), jt.data(), jk.data(), jtau.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
  constexpr int kColumns = kUnitCostateSize + 4;
  Eigen::Matrix<double, kRows, kColumns> analytic, numeric;
  analytic << jz, jt, jk, jtau;
  const double lr_scale = z.segment<3>(1).norm();
  const double lv_scale = z.segment<3>(4).norm();
  for (int j = 0; j < kColumns; ++j) {
    const double size = j == 0 || j == 7 ? std::abs(z[j])
                        : j < 4          ? lr_scale
                        : j < 7          ? lv_scale
                        : j == 8         ? tf
                        : j == 9         ? 1e-2
                        : j == 10        ? std::abs(touch[1])
                                         : kTauStep / kRelativeStep;
    numeric.col(j) = CentralDifference(
        [&](double h) {
          UnitCostate zz = z;
          double t = tf, phase = tau;
          double k[2] = {touch[0], touch[1]};
          if (j < 8) zz[j] += h;
          if (j == 8) t += h;
          if (j == 9 || j == 10) k[j - 9] += h;
          if (j == 11) phase += h;
          return residual_at(zz, t, k, phase);
        },
        kRelativeStep * size);
  }
  const int transversality_row = kRows - 1;
  for (int i = 0; i < kRows; ++i) {
    const double row_scale = analytic.row(i).cwiseAbs().maxCoeff();
    for (int j = 0; j < kColumns; ++j) {
      if (i != transversality_row && j != kColumns - 1) continue;  // the fixed point's own test
      EXPECT_TRUE(NearRelative(analytic(i, j), numeric(i, j), kAgreement, row_scale))
          << "d r" << i << " / d p" << j << ": " << analytic(i, j) << " vs " << numeric(i, j);
    }
  }
}

// From the committed 10 N N_rev 4 fixed-point extremal (tests/data/10N_scan_n3_indirect.json, which
// stays above 400 km: no touch), the free-phase solve converges; its end point is on the halo at
// its tau by an independent propagation of the halo's initial state (the core's DOPRI5, which
// shares no stages with the RKF78 of HaloOrbit::StateAt), the transversality holds on the
// re-integration, and tf is not longer than the fixed point's.
TEST(FreePhaseTest, SolvesFromTheFixedPointOntoTheHalo) {
  // 1e-9 is "converged" (LU, VU); DOPRI5 at 1e-14 over |tau| < 1 TU of the halo is good to
  // ~1e-12, far inside it.
  constexpr double kOnTheHalo = 1e-9;
  constexpr double kTransversality = 1e-9;
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_scan_n3_indirect.json";
  const RecordedExtremal file =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  ASSERT_TRUE(file.solution.touches.empty());
  ShootingProblem problem = ShootingProblem::FromCase(c);
  problem.arrival = TenNewtonHalo();
  const ShootingSolver solver(problem, ShootingSolver::Options{});
  ShootingSolver::Summary summary;
  const IndirectSolution s = solver.Solve(file.solution.lambda0, file.solution.tf, &summary);
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(s.converged) << summary.message;
  ASSERT_TRUE(s.tau.has_value());
  EXPECT_LE(s.tf, file.solution.tf);
  EXPECT_LT(std::abs(s.reintegration.transversality), kTransversality);

  cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-14);
  o.stepper = cr3bp::StepperKind::kDopri5;
  cr3bp::BallisticState x0;
  for (int i = 0; i < 6; ++i) x0[i] = problem.arrival->orbit.initial()[i];
  const cr3bp::Model model{cr3bp::Frame::kSynodic, c.mu, c.units.lu_km, 0.0};
  const auto halo = cr3bp::Propagate(cr3bp::BallisticSystem{c.mu}, model, x0, 0.0, *s.tau, o);
  ASSERT_TRUE(halo.ok()) << halo.Message();
  const cr3bp::Vector6 x_h = Eigen::Map<const cr3bp::Vector6>(halo.y.data());
  const cr3bp::Vector6 end = s.trajectory.samples.back().state;
  std::printf("tau %.9f TU, tf %.9f (fixed point %.9f); |r - r_h| %.2e, |v - v_h| %.2e\n",
              *s.tau,
              s.tf,
              file.solution.tf,
              (end.head<3>() - x_h.head<3>()).norm(),
              (end.tail<3>() - x_h.tail<3>()).norm());
  EXPECT_LT((end.head<3>() - x_h.head<3>()).norm(), kOnTheHalo);
  EXPECT_LT((end.tail<3>() - x_h.tail<3>()).norm(), kOnTheHalo);
}

// What the transversality residual means, checked by solving fixed-point problems only (no tau
// unknown, no transversality row): with the cost multiplier 1, dtf/dtau along the halo is
// -lambda(tf) . f(X_h(tau)) (METHOD.md §5), and the free phase is a minimum of tf over tau.
TEST(FreePhaseTest, TransversalityIsMinusTheSlopeOfTfAlongTheHalo) {
  // Fourth-order central differences with 0.01 TU steps of tau: the truncation (h^4 times tf's
  // fifth derivative in tau) and the solves' tf error (~1e-10, over 0.01) are both well below
  // 1e-4 of the slope (~3e-2); measured agreement 6e-8.
  constexpr double kTauStep = 0.01;
  constexpr double kSlopeAgreement = 1e-4;
  constexpr double kAway = 0.03;  // TU of tau on either side of the free phase's optimum
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_scan_n3_indirect.json";
  const RecordedExtremal file =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  const HaloArrival halo = TenNewtonHalo();
  ShootingProblem fixed = ShootingProblem::FromCase(c);
  // tf of the fixed-point extremal of this family to X_h(tau), solved from `from`.
  const auto tf_to = [&](double tau, const indirect::Costate& lambda, double tf) {
    ShootingProblem p = fixed;
    p.target = halo.orbit.StateAt(tau).value();
    ShootingSolver::Summary summary;
    const IndirectSolution s =
        ShootingSolver(p, ShootingSolver::Options{}).Solve(lambda, tf, &summary);
    EXPECT_TRUE(s.converged) << "tau " << tau << ": " << summary.message;
    return s;
  };
  const IndirectSolution at_zero = tf_to(0.0, file.solution.lambda0, file.solution.tf);
  ShootingProblem free = fixed;
  free.arrival = halo;
  const double transversality = ShootingSolver(free, ShootingSolver::Options{})
                                    .Reintegrate(at_zero.lambda0, at_zero.tf, nullptr, {}, 0.0)
                                    .transversality;
  const double slope = CentralDifference(
      [&](double h) { return tf_to(h, at_zero.lambda0, at_zero.tf).tf; }, kTauStep);
  std::printf("at tau 0: dtf/dtau %.9e by fixed-point solves, -lambda(tf) . f %.9e\n",
              slope,
              -transversality);
  EXPECT_TRUE(NearRelative(slope, -transversality, kSlopeAgreement));

  ShootingSolver::Summary summary;
  const IndirectSolution best =
      ShootingSolver(free, ShootingSolver::Options{}).Solve(at_zero.lambda0, at_zero.tf, &summary);
  ASSERT_TRUE(best.converged) << summary.message;
  for (double away : {-kAway, kAway}) {
    const IndirectSolution beside = tf_to(*best.tau + away, best.lambda0, best.tf);
    std::printf("tau %.6f: tf %.12f against the free phase's %.12f\n",
                *best.tau + away,
                beside.tf,
                best.tf);
    EXPECT_GT(beside.tf, best.tf);
  }
}

// A fixed-target problem refuses an arrival phase, with a status that says why.
TEST(FreePhaseTest, APhaseForAFixedTargetIsInvalid) {
  const ShootingProblem problem = ShootingProblem::FromCase(cr3bp::BuiltinCase("10N"));
  ShootingSolver::Summary summary;
  ShootingSolver(problem, ShootingSolver::Options{})
      .Solve(indirect::Costate(indirect::Costate::Ones()), 1.0, &summary, {}, 0.0);
  EXPECT_EQ(summary.status, ShootingStatus::kInvalidOptions);
  EXPECT_EQ(summary.message, "an arrival phase given to a problem with a fixed target");
}

}  // namespace
}  // namespace lt3b::shooting
