#include "shooting/revolution_continuation.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/solution_io.h"

namespace lt3b::shooting {
namespace {

// A whole turn returns the target itself, to round-off.
TEST(RevolutionContinuationTest, AWholeTurnReturnsTheTarget) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const cr3bp::Vector6 turned = RotatedAboutEarth(c.target, c.mu, 2.0 * std::numbers::pi);
  EXPECT_LT((turned - c.target).norm(), 1e-15);
  // A quarter turn about the Earth takes (x + mu, y) to (-y, x + mu).
  const cr3bp::Vector6 quarter = RotatedAboutEarth(c.target, c.mu, 0.5 * std::numbers::pi);
  EXPECT_NEAR(quarter[0] + c.mu, -c.target[1], 1e-15);
  EXPECT_NEAR(quarter[1], c.target[0] + c.mu, 1e-15);
  EXPECT_NEAR(quarter[3], -c.target[4], 1e-15);
}

// The extremal of N_rev 5 in docs/10N (verify --case 10N) turned by one revolution either way
// reaches the neighbouring families of the 10 N scan (docs/results.md: N_rev 4 at 1.54475301 TU,
// from `verify --seed 2`; N_rev 6 at 1.72469222 TU, from the scan's N_rev 6 row), each found there
// by its own approximate guide, not by rotation.
TEST(RevolutionContinuationTest, FillsBothNeighboursOfTheTenNewtonExtremal) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";
  const RecordedExtremal file =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  ASSERT_EQ(file.solution.reintegration.n_rev, 5);
  const ShootingProblem problem = ShootingProblem::FromCase(c);
  const ShootingSolver::Options options;
  Family guide;
  guide.n_rev = 5;
  guide.route = "guide";
  ShootingSolver::Summary summary;
  guide.solution =
      ShootingSolver(problem, options).Solve(file.solution.lambda0, file.solution.tf, &summary);
  ASSERT_TRUE(guide.solution.converged) << summary.BriefReport();
  const RotationFill fill =
      FillByRotation(problem,
                     options,
                     RevolutionContinuationOptions{},
                     {guide},
                     4,
                     6,
                     [](const std::string& line) { std::printf("%s\n", line.c_str()); });
  EXPECT_TRUE(fill.failed.empty());
  const std::vector<Family>& families = fill.families;
  ASSERT_EQ(families.size(), 3u);
  const double expected_tf[3] = {1.54475301, 1.63737321, 1.72469222};
  for (int k = 0; k < 3; ++k) {
    const Family& f = families[k];
    EXPECT_EQ(f.solution.reintegration.n_rev, 4 + k);
    EXPECT_TRUE(f.solution.converged);
    EXPECT_EQ(f.solution.reintegration.n_rev, 4 + k);
    // Converged extremals (re-integrated to 1e-9) of one family: tf to the scan's 8 decimals.
    EXPECT_NEAR(f.solution.tf, expected_tf[k], 5e-9) << k;
    EXPECT_EQ(f.route, k == 1 ? "guide" : "rotation from N_rev 5") << k;
    // The guide's was never run; a rotation's says it converged.
    EXPECT_EQ(f.rotation.termination,
              k == 1 ? RevolutionContinuationTermination::kNotRun
                     : RevolutionContinuationTermination::kConverged)
        << k;
    if (k != 1) {
      EXPECT_TRUE(f.rotation.IsSolutionUsable());
      EXPECT_TRUE(f.rotation.curve.IsSolutionUsable());
      EXPECT_EQ(f.rotation.curve.path.back().w[kUnitCostateSize + 1], 1.0);
    }
  }

  // Under the case's 200 km bound, as lt3b scan applies it to a family it reached by rotation:
  // N_rev 4 stays 400 km up (its lowest point is the start), and N_rev 6 ends on the extremal
  // that the other route (the N_rev 6 guide, direct, then the bound) committed in
  // docs/10N/bound_n6_indirect.json, one touch and the same tf to 1e-8.
  const std::string bound_path = std::string(LT3B_SOURCE_DIR) + "/docs/10N/bound_n6_indirect.json";
  const RecordedExtremal bound_file =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(bound_path), bound_path), c, bound_path);
  ASSERT_EQ(bound_file.solution.touches.size(), 1u);
  const PipelineOptions pipeline;
  for (const int k : {0, 2}) {
    std::optional<IndirectSolution> unconstrained;
    AltitudeContinuationSummary altitude;
    SolveRecord record;
    const IndirectSolution bounded = RespectAltitudeBound(
        problem, pipeline, families[k].solution, &unconstrained, &altitude, &record);
    if (k == 0) {
      EXPECT_EQ(altitude.termination, AltitudeContinuationTermination::kNotNeeded);
      EXPECT_FALSE(unconstrained.has_value());
      EXPECT_EQ(bounded.tf, families[k].solution.tf);
      continue;
    }
    ASSERT_TRUE(bounded.converged) << altitude.BriefReport();
    ASSERT_TRUE(unconstrained.has_value());
    EXPECT_EQ(bounded.touches.size(), 1u);
    EXPECT_NEAR(bounded.tf, bound_file.solution.tf, kSameFamilyTf);
    EXPECT_NEAR(bounded.touches[0].t, bound_file.solution.touches[0].t, 1e-6);
    EXPECT_GE(bounded.reintegration.min_altitude.earth_km, 200.0 - 1e-6);
  }
}

}  // namespace
}  // namespace lt3b::shooting
