// lt3b follow, run as a user runs it: the 10 N N_rev 5 family carried to 9.5 N, and bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "tests/run_lt3b.h"
#include "tests/test_util.h"

namespace lt3b::testing {
namespace {

const std::string kSource = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_";

// The file it writes is a converged extremal at the new thrust by lt3b's own reader (which
// re-integrates it), of the same count; its tf is the start's plus the integral of dtf/dT over
// the path (the points' tangents, by the trapezoid rule), which ties the path's tf to its
// derivatives computed apart from them.
TEST(FollowCliTest, CarriesTheTenNewtonFamilyToNineAndAHalf) {
  const std::string out = ::testing::TempDir() + "follow_9.5N.json";
  const std::string csv = ::testing::TempDir() + "follow_path.csv";
  std::filesystem::remove(out);
  const Lt3bRun run =
      RunLt3b("follow --case 10N --from " + kSource +
              "indirect_unconstrained.json --to-thrust-n 9.5 --out " + out + " --path-csv " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.stdout_text << run.stderr_text;
  const cr3bp::Case at = cr3bp::CaseAtThrust(cr3bp::BuiltinCase("10N"), 9.5, "thrust");
  const shooting::RecordedExtremal e =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadText(out), out), at, out);
  EXPECT_TRUE(e.IsConverged());
  EXPECT_TRUE(e.solution.converged);
  EXPECT_EQ(e.solution.reintegration.n_rev, 5);
  const nlohmann::json j = json_io::Parse(ReadText(out), out);
  EXPECT_EQ(j.at("method"), "thrust continuation from 10 N");
  EXPECT_EQ(j.at("thrust_continuation").at("termination"), "converged");

  std::istringstream lines(ReadText(csv));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "thrust_n,tf_tu,dtf_dthrust_tu_per_n,corrector_iterations,turning");
  std::vector<double> thrust, tf, slope;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string field;
    std::vector<double> row;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    ASSERT_EQ(row.size(), 5u) << line;
    thrust.push_back(row[0]);
    tf.push_back(row[1]);
    slope.push_back(row[2]);
  }
  ASSERT_GE(thrust.size(), 3u);
  EXPECT_DOUBLE_EQ(thrust.front(), 10.0);
  EXPECT_NEAR(thrust.back(), 9.5, 1e-12);
  // The final solves' noise, 1e-8 TU, beside the trapezoid's error (tests/test_util.h).
  const Trapezoid trapezoid = TrapezoidOfSlope(thrust, slope);
  EXPECT_NEAR(tf.back() - tf.front(), trapezoid.integral, trapezoid.error_bound + 1e-8);
  EXPECT_NEAR(e.solution.tf, tf.back(), 1e-8);  // the final solve moved the curve's end little
}

TEST(FollowCliTest, BadInputIsExitTwoAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "follow_bad.json";
  ExpectBadInput("follow --case 10N --from " + kSource + "indirect.json --to-thrust-n 9",
                 "--from: " + kSource +
                     "indirect.json touches the altitude bound; the continuation follows the "
                     "family without it: give its unconstrained file",
                 out);
  ExpectBadInput(
      "follow --case 10N --from " + kSource + "indirect_unconstrained.json --to-thrust-n 0.4",
      "--to-thrust-n must be a thrust in (0.5, 50] N, got 0.4",
      out);
  ExpectBadInput("follow --case 10N --from " + kSource + "approx.json --to-thrust-n 9",
                 kSource + "approx.json: kind must be \"indirect\", got \"approx\"",
                 out);
  ExpectBadInput(
      "follow --case 5N --from " + kSource + "indirect_unconstrained.json --to-thrust-n 9",
      kSource + "indirect_unconstrained.json: engine does not match case 5N",
      out);
}

}  // namespace
}  // namespace lt3b::testing
