// PipelineOptions::family (`--nrev N` of verify, shoot and fuel): a shot that lands on another
// count is rotated to the one asked for, and a route that stops says where.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/solution_io.h"
#include "tests/run_lt3b.h"

namespace lt3b::testing {
namespace {

const std::string kExtremal =
    std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";

// The guess is the converged 10 N N_rev 5 extremal itself and the target continuation is off, so
// the direct solve lands on N_rev 5 and only the rotation can reach 6. Its extremal must be the
// N_rev 6 family that `lt3b scan` reaches from the N_rev 6 guide by a direct solve, a route that
// shares nothing with this one: tf 1.72469222 TU (docs/10N/scan.md, 8 digits).
TEST(FamilyRequestTest, AShotOnAnotherCountIsRotatedToTheOneAskedFor) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const shooting::RecordedExtremal start = shooting::IndirectSolutionFromJson(
      json_io::Parse(ReadText(kExtremal), kExtremal), c, kExtremal);
  shooting::ShootingProblem problem = shooting::ShootingProblem::FromCase(c);
  problem.min_altitude_km.reset();
  indirect::CostateGuess guess;
  guess.status = indirect::EstimateStatus::kSuccess;
  guess.lambda0 = start.solution.lambda0;
  guess.tf = start.solution.tf;
  shooting::PipelineOptions options;
  options.continuation = false;
  options.family = 6;
  shooting::PipelineSummary summary;
  const shooting::IndirectSolution s =
      shooting::ShootFromGuess(problem, guess, 5, options, &summary);
  ASSERT_TRUE(s.converged) << summary.FullReport();
  EXPECT_TRUE(summary.family_missed.empty()) << summary.family_missed;
  EXPECT_EQ(s.reintegration.n_rev, 6);
  EXPECT_NEAR(s.tf, 1.72469222, 5e-9);
  EXPECT_EQ(summary.record.method, "direct + rotation from N_rev 5 to 6");
  ASSERT_EQ(summary.rotations.size(), 1u);

  // Stopped before the rotation: the N_rev 5 extremal comes back, and family_missed says so.
  options.interrupt = [] { return true; };
  shooting::PipelineSummary stopped;
  const shooting::IndirectSolution five =
      shooting::ShootFromGuess(problem, guess, 5, options, &stopped);
  EXPECT_EQ(five.reintegration.n_rev, 5);
  EXPECT_NE(stopped.family_missed.find("N_rev 6 asked"), std::string::npos)
      << stopped.family_missed;
}

// The command line's side (`lt3b shoot --from FILE --nrev N`): a family the route cannot reach is
// exit 1, and stdout and the file name where the route stopped. Two Ceres iterations without the
// target continuation leave the 10 N guide's direct solve unconverged (its residual is 0.3 LU
// after one), so there is no extremal to rotate from: the route stops at its first stage, in
// half a second.
TEST(FamilyRequestTest, AnUnreachableFamilyIsExitOneAndSaysWhereTheRouteStopped) {
  const std::string out = ::testing::TempDir() + "family_unreached.json";
  std::filesystem::remove(out);
  const Lt3bRun run =
      RunLt3b("shoot --case 10N --from " + std::string(LT3B_SOURCE_DIR) +
              "/tests/data/10N_seed1_approx.json --nrev 6 --no-continuation --max-iterations 2 "
              "--out " +
              out);
  EXPECT_EQ(run.exit_code, 1) << run.stdout_text << run.stderr_text;
  const std::string where = "N_rev 6 asked; no extremal converged to rotate from";
  EXPECT_NE(run.stdout_text.find("family not reached: " + where), std::string::npos)
      << run.stdout_text;
  const nlohmann::json j = json_io::Parse(ReadText(out), out);
  EXPECT_EQ(j.at("family_missed"), where);
  EXPECT_EQ(j.at("converged"), false);
  EXPECT_EQ(j.at("n_rev"), 5);  // the guide's count, where the shot stayed
}

}  // namespace
}  // namespace lt3b::testing
