#include "shooting/thrust_continuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/solution_io.h"

namespace lt3b::shooting {
namespace {

RecordedExtremal ReadExtremal(const cr3bp::Case& c, const std::string& name) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_" + name;
  return IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
}

// Residuals of the cost function at problem's thrust scaled by exp(p).
Eigen::VectorXd ResidualsAt(const ShootingProblem& problem,
                            const cr3bp::IntegratorOptions& propagation,
                            int touches,
                            double const* const* parameters,
                            double p) {
  const ShootingCostFunction cost(WithThrustRatio(problem, std::exp(p)),
                                  propagation,
                                  ShootingCostFunction::Clock::time_point::max(),
                                  touches);
  Eigen::VectorXd r(cost.rows());
  EXPECT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
  return r;
}

void ExpectThrustDerivativeMatchesCentralDifference(const ShootingProblem& problem,
                                                    int touches,
                                                    double const* const* parameters) {
  const cr3bp::IntegratorOptions propagation = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  const ShootingCostFunction cost(
      problem, propagation, ShootingCostFunction::Clock::time_point::max(), touches);
  Eigen::VectorXd r(cost.rows()), derivative(cost.rows());
  ASSERT_TRUE(cost.EvaluateWithThrustDerivative(parameters, r.data(), nullptr, derivative.data()));
  // Central difference in ln tmax. Its truncation C h^2 is large over 5 revolutions (measured at
  // 10 N: C ~ 5e5 on |F'| ~ 65, from the differences 0.49, 5e-3 and 5e-5 at h = 1e-3, 1e-4,
  // 1e-5), and the propagation's noise (~1e-13 / h) is ~1e-7 at h = 1e-6, where both stay
  // below 1e-6 of the column's norm.
  const double h = 1e-6;
  const Eigen::VectorXd difference = (ResidualsAt(problem, propagation, touches, parameters, h) -
                                      ResidualsAt(problem, propagation, touches, parameters, -h)) /
                                     (2.0 * h);
  EXPECT_LT((derivative - difference).norm(), 1e-6 * derivative.norm());
  EXPECT_GT(derivative.norm(), 1e-2);  // not a vanishing column compared with itself
}

// The mass-scaling column against central differences of the residuals in thrust: the 10 N
// N_rev 5 extremal without the bound, and the same family under the bound with its touch (the
// column then crosses the touch's jump).
TEST(ThrustContinuationTest, ThrustDerivativeMatchesCentralDifference) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ShootingProblem problem = ShootingProblem::FromCase(c);
  {
    const RecordedExtremal e = ReadExtremal(c, "indirect_unconstrained.json");
    const UnitCostate z = ToUnitForm(e.solution.lambda0);
    const double tf = e.solution.tf;
    const double* parameters[2] = {z.data(), &tf};
    ExpectThrustDerivativeMatchesCentralDifference(problem, 0, parameters);
  }
  {
    const RecordedExtremal e = ReadExtremal(c, "indirect.json");
    ASSERT_EQ(e.solution.touches.size(), 1u);
    const UnitCostate z = ToUnitForm(e.solution.lambda0);
    const double tf = e.solution.tf;
    // nu in z's scale: the file's (multiplier 1) times z[0].
    const double touch[2] = {e.solution.touches[0].t, e.solution.touches[0].nu * z[0]};
    const double* parameters[3] = {z.data(), &tf, touch};
    ExpectThrustDerivativeMatchesCentralDifference(problem, 1, parameters);
  }
}

// The 10 N N_rev 5 family without the bound followed down to 9 N: the tangent's dtf/dT at each
// end against the closed form -lm(0) / (lambda0 T) of the extremal there, and at 9 N against
// central differences of the converged extremals at 9 N (1 +- 1e-3), solved directly from it.
TEST(ThrustContinuationTest, DtfDthrustAgreesWithTheMassCostateAndNeighbouringExtremals) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ShootingProblem problem = ShootingProblem::FromCase(c);
  const RecordedExtremal e = ReadExtremal(c, "indirect_unconstrained.json");
  const ShootingSolver::Options options;
  ThrustContinuationSummary summary;
  const IndirectSolution at_9 = SolveByThrustContinuation(
      problem,
      options,
      ThrustContinuationOptions{},
      e.solution.lambda0,
      e.solution.tf,
      10.0,
      9.0,
      &summary,
      [&](const ThrustPathPoint& p) {
        std::printf("T %.6f N, tf %.8f TU, dtf/dT %.6e TU/N\n", p.thrust_n, p.tf, p.dtf_dthrust);
      });
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  ASSERT_TRUE(at_9.converged);
  EXPECT_EQ(at_9.reintegration.n_rev, 5);  // the family keeps its count
  EXPECT_EQ(summary.n_rev, 5);
  ASSERT_GE(summary.path.size(), 3u);
  EXPECT_DOUBLE_EQ(summary.path.front().thrust_n, 10.0);
  EXPECT_NEAR(summary.path.back().thrust_n, 9.0, 1e-12);
  // The tangent is the null vector of the exact Jacobian at a point where |F| <= 1e-8, which
  // moves its direction by ~1e-8 relative (measured: 3e-11 at both ends).
  const double start_closed = -e.solution.lambda0[6] / 10.0;
  std::printf("dtf/dT at 10 N: tangent %.10e, closed form %.10e\n",
              summary.path.front().dtf_dthrust,
              start_closed);
  EXPECT_NEAR(summary.path.front().dtf_dthrust, start_closed, 1e-7 * std::abs(start_closed));
  const double end_closed = -at_9.lambda0[6] / 9.0;
  EXPECT_NEAR(summary.path.back().dtf_dthrust, end_closed, 1e-7 * std::abs(end_closed));
  // Converged neighbours: the central difference's truncation, (dT)^2 |d3tf/dT3| / 6 with
  // dT = 9e-3 N, is below 1e-5 of dtf/dT where tf changes by ~10 % per N (measured 1.1e-6); the
  // solves' 1e-9 TU noise adds 1e-7 TU/N.
  const double h = 9.0 * 1e-3;
  double tf_at[2];
  for (int k = 0; k < 2; ++k) {
    const double thrust = 9.0 + (k == 0 ? -h : h);
    ShootingSolver::Summary solve;
    const IndirectSolution neighbour =
        ShootingSolver(WithThrustRatio(problem, thrust / 10.0), options)
            .Solve(at_9.lambda0, at_9.tf, &solve);
    ASSERT_TRUE(neighbour.converged) << solve.BriefReport();
    EXPECT_EQ(neighbour.reintegration.n_rev, 5);
    tf_at[k] = neighbour.tf;
  }
  const double difference = (tf_at[1] - tf_at[0]) / (2.0 * h);
  std::printf("dtf/dT at 9 N: tangent %.10e, closed form %.10e, central difference %.10e\n",
              summary.path.back().dtf_dthrust,
              end_closed,
              difference);
  EXPECT_NEAR(summary.path.back().dtf_dthrust, difference, 1e-5 * std::abs(difference));
  // Less thrust, a longer transfer.
  EXPECT_GT(at_9.tf, e.solution.tf);
  EXPECT_LT(difference, 0.0);
}

// Going down in thrust the 10 N N_rev 4 family ends (its cost multiplier vanishes near 8.91 N,
// its tf doubled), and the walk rotates it to N_rev 5 halfway there and follows that to 8 N. The
// ladder reached 8 N's N_rev 5 by another route (docs/ladder: the 9 N level's N_rev 5 followed
// down, that from 10 N's by continuation and rotation at other levels): 1.858773782947763 TU
// (docs/ladder/8N/n5_indirect.json); one family, so the two ends agree to the solves' 1e-9.
TEST(ThrustWalkTest, AFamilyThatEndsHandsOverToTheNextCountByRotation) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_scan_n3_indirect.json";
  const RecordedExtremal start =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  ASSERT_EQ(start.solution.reintegration.n_rev, 4);
  const cr3bp::Case at_8 = cr3bp::CaseAtThrust(c, 8.0, "thrust_n");
  ThrustFollowSummary summary;
  const IndirectSolution walked = WalkInThrust(ShootingProblem::FromCase(at_8),
                                               start.solution,
                                               10.0,
                                               8.0,
                                               PipelineOptions{},
                                               ThrustContinuationOptions{},
                                               /*max_rotations=*/3,
                                               &summary);
  ASSERT_TRUE(summary.IsSolutionUsable())
      << summary.record.method << ": " << summary.record.message;
  EXPECT_TRUE(walked.converged);
  EXPECT_EQ(walked.reintegration.n_rev, 5);
  EXPECT_NEAR(walked.tf, 1.858773782947763, 1e-8);
  std::printf("route: %s; tf %.12f TU\n", summary.record.method.c_str(), walked.tf);
  EXPECT_NE(summary.record.method.find("N_rev 4 (ends at 8.9"), std::string::npos)
      << summary.record.method;
  EXPECT_NE(summary.record.method.find("rotation to 5 at"), std::string::npos)
      << summary.record.method;

  // No rotation allowed: the family's own end is where the walk stops.
  ThrustFollowSummary alone;
  WalkInThrust(ShootingProblem::FromCase(at_8),
               start.solution,
               10.0,
               8.0,
               PipelineOptions{},
               ThrustContinuationOptions{},
               /*max_rotations=*/0,
               &alone);
  EXPECT_FALSE(alone.IsSolutionUsable());
  EXPECT_EQ(alone.thrust.termination, ThrustContinuationTermination::kCurveStopped);
}

}  // namespace
}  // namespace lt3b::shooting
