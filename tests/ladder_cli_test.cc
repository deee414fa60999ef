// lt3b ladder, run as a user runs it: the levels of a range, a short ladder from 10 N to 9 N read
// back by lt3b's own reader, its resumption, and bad input.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "tests/run_lt3b.h"
#include "tests/test_util.h"
#include "validation/ladder.h"

namespace lt3b::testing {
namespace {

// The range: descending, both ends, the case's thrust and every level of the published
// table inside it, no two levels within 1 % of each other, and the log-spaced ones at three
// significant digits (the folders' names).
TEST(LadderLevelsTest, HoldTheRangeTheCaseAndThePublishedLevels) {
  validation::LadderOptions o;
  o.first_thrust_n = 0.6;
  o.last_thrust_n = 20.0;
  o.points = 12;
  const std::vector<double> levels = validation::LadderLevels(o, 10.0);
  ASSERT_GE(levels.size(), 12u);
  EXPECT_EQ(levels.front(), 20.0);
  EXPECT_EQ(levels.back(), 0.6);
  for (std::size_t k = 1; k < levels.size(); ++k) {
    EXPECT_LT(levels[k], levels[k - 1] * 0.99) << k;
  }
  const auto has = [&](double t) {
    return std::find(levels.begin(), levels.end(), t) != levels.end();
  };
  EXPECT_TRUE(has(10.0));
  for (const validation::PublishedLadderLevel& p : validation::ZhengTopputoFuelLadder()) {
    EXPECT_TRUE(has(p.thrust_n)) << p.thrust_n;
  }
  for (const double t : levels) {
    const double scale = std::pow(10.0, std::floor(std::log10(t)) - 2.0);
    EXPECT_NEAR(t / scale, std::round(t / scale), 1e-9) << t;
    // ladder.json prints each as its three digits, not the binary noise of a scaled product
    // (1.1400000000000001): at most three significant digits in its JSON text.
    std::string text = nlohmann::json(t).dump();
    if (text.ends_with(".0")) text.resize(text.size() - 2);
    std::string digits;
    for (const char ch : text) {
      if (std::isdigit(static_cast<unsigned char>(ch)) && !(digits.empty() && ch == '0')) {
        digits += ch;
      }
    }
    EXPECT_LE(digits.size(), 3u) << text;
  }
  // A range without the case's thrust is widened to it: the walk starts there.
  o.first_thrust_n = 5.0;
  o.last_thrust_n = 2.0;
  o.points = 2;
  EXPECT_EQ(validation::LadderLevels(o, 10.0).front(), 10.0);
}

// 10 N to 9 N with the window of one family (the start scan at N_rev 5 only): each row's file is a
// converged extremal by lt3b's reader, which re-integrates it at the row's thrust; the 9 N row's
// tf is the 10 N family's plus the integral of dtf/dT over its thrust path (the trapezoid, with
// the same error bound as tests/follow_cli_test.cc), and the rotation to N_rev 6 at 9 N is kept
// because N_rev 5 is the fastest and the window's edge. A rerun reads it all back, and computes
// again a level that no family reached.
TEST(LadderCliTest, TenToNineNewtonsIsReadBackAndResumed) {
  const std::string dir = ::testing::TempDir() + "ladder_10_9";
  std::filesystem::remove_all(dir);
  const std::string command =
      "ladder --case 10N --thrust-n 10..9 --points 2 --families 1 --scan-nrev 5 --out " + dir;
  const Lt3bRun run = RunLt3b(command);
  ASSERT_EQ(run.exit_code, 0) << run.stdout_text << run.stderr_text;
  const std::string ladder_path = dir + "/ladder.json";
  const nlohmann::json ladder = json_io::Parse(ReadText(ladder_path), ladder_path);
  ASSERT_EQ(ladder.at("fastest").size(), 2u);
  const cr3bp::Case ten = cr3bp::BuiltinCase("10N");
  double tf10 = 0.0;
  bool rotated = false;
  for (const nlohmann::json& row : ladder.at("rows")) {
    ASSERT_TRUE(row.at("converged").get<bool>()) << row.dump();
    const double thrust = row.at("thrust_n").get<double>();
    const cr3bp::Case at = cr3bp::CaseAtThrust(ten, thrust, "thrust");
    for (const char* key : {"file", "unconstrained_file"}) {
      const std::string path = dir + "/" + row.at(key).get<std::string>();
      const shooting::RecordedExtremal e =
          shooting::IndirectSolutionFromJson(json_io::Parse(ReadText(path), path), at, path);
      EXPECT_TRUE(e.IsConverged() && e.solution.converged) << path;
      EXPECT_EQ(e.solution.reintegration.n_rev, row.at("n_rev").get<int>()) << path;
    }
    const int n_rev = row.at("n_rev").get<int>();
    if (thrust == 10.0 && n_rev == 5) {
      tf10 = row.at("tf").get<double>();
    }
    if (thrust == 9.0 && n_rev == 6) rotated = true;
  }
  EXPECT_TRUE(rotated);
  // The 9 N N_rev 5 family's unconstrained file and its path from 10 N; the start's tf without
  // the bound from the 10 N file beside the bounded one.
  const std::string path9 = dir + "/9N/n5_indirect.json";
  const nlohmann::json nine = json_io::Parse(ReadText(path9), path9);
  const nlohmann::json& path = nine.at("thrust_continuation").at("path");
  ASSERT_GE(path.size(), 3u);
  std::vector<double> thrust, slope;
  for (const nlohmann::json& point : path) {
    thrust.push_back(point.at("thrust_n").get<double>());
    slope.push_back(point.at("dtf_dthrust").get<double>());
  }
  const Trapezoid trapezoid = TrapezoidOfSlope(thrust, slope);
  const double tf_start = path.front().at("tf").get<double>();
  const double tf_end = path.back().at("tf").get<double>();
  EXPECT_NEAR(tf_end - tf_start, trapezoid.integral, trapezoid.error_bound + 1e-8);
  EXPECT_LT(tf_start, tf10);  // the bound costs time at 10 N: the path starts without it

  // The rerun does nothing new: the same rows, in a fraction of the first run's time.
  const Lt3bRun again = RunLt3b(command);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(again.stderr_text.find("resuming " + ladder_path + ": 2 levels done"),
            std::string::npos)
      << again.stderr_text;
  const nlohmann::json resumed = json_io::Parse(ReadText(ladder_path), ladder_path);
  EXPECT_EQ(resumed.at("rows"), ladder.at("rows"));
  EXPECT_LT(resumed.at("wall_s").get<double>(), 0.5 * ladder.at("wall_s").get<double>());

  // A ladder written while the levels were rounded by scaling held them an ulp or two off
  // (1.1400000000000001): such a file resumes its levels as they are now, none added beside.
  nlohmann::json old = resumed;
  for (nlohmann::json& row : old.at("rows")) {
    const double t = row.at("thrust_n").get<double>();
    row.at("thrust_n") = std::nextafter(std::nextafter(t, 2.0 * t), 2.0 * t);
  }
  std::ofstream(ladder_path) << old.dump(2);
  const Lt3bRun from_old = RunLt3b(command);
  ASSERT_EQ(from_old.exit_code, 0) << from_old.stderr_text;
  EXPECT_NE(from_old.stderr_text.find("resuming " + ladder_path + ": 2 levels done"),
            std::string::npos)
      << from_old.stderr_text;
  EXPECT_EQ(json_io::Parse(ReadText(ladder_path), ladder_path).at("rows"), ladder.at("rows"));

  // A level that no family reached is where an earlier run stopped: a rerun tries it again
  // instead of stopping there, and computes the rows the first run did.
  nlohmann::json stopped = json_io::Parse(ReadText(ladder_path), ladder_path);
  for (nlohmann::json& row : stopped.at("rows")) {
    if (row.at("thrust_n").get<double>() != 9.0) continue;
    row.at("converged") = false;
    row.at("file") = row.at("unconstrained_file") = "";
    row.at("route") = "thrust continuation from 10 N: the curve stopped";
  }
  std::ofstream(ladder_path) << stopped.dump(2);
  const Lt3bRun retried = RunLt3b(command);
  ASSERT_EQ(retried.exit_code, 0) << retried.stderr_text;
  EXPECT_NE(retried.stderr_text.find("level 9 N from 10 N"), std::string::npos)
      << retried.stderr_text;
  EXPECT_EQ(json_io::Parse(ReadText(ladder_path), ladder_path).at("rows"), ladder.at("rows"));

  // Other settings on the same directory are refused, the ladder left as it was.
  const Lt3bRun other = RunLt3b(
      "ladder --case 10N --thrust-n 10..8 --points 2 --families 1 --scan-nrev 5 --out " + dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(other.stderr_text,
            "lt3b: error: --out: " + ladder_path +
                " is a ladder of other settings (case, --thrust-n, --points, --families or "
                "--from); rerun with those, or give another --out\n");
  EXPECT_EQ(json_io::Parse(ReadText(ladder_path), ladder_path).at("rows"), ladder.at("rows"));
}

TEST(LadderCliTest, BadInputIsExitTwoAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "ladder_bad";
  ExpectBadInput("ladder --case 10N --thrust-n 20..",
                 "--thrust-n must be A..B with two thrusts in N, got '20..'",
                 out);
  ExpectBadInput("ladder --case 10N --thrust-n a..b",
                 "--thrust-n must be A..B with two thrusts in N, got 'a..b'",
                 out);
  ExpectBadInput("ladder --case 10N --thrust-n 20",
                 "--thrust-n must be A..B with two thrusts in N, got '20'",
                 out);
  ExpectBadInput(
      "ladder --case 10N --thrust-n 5..5", "--thrust-n: the range 5..5 is one point", out);
  ExpectBadInput("ladder --case 10N --thrust-n 20..0.4",
                 "--thrust-n: each end must be a thrust in (0.5, 50] N, got 0.4",
                 out);
  ExpectBadInput(
      "ladder --case 10N --thrust-n 20..1 --points 1", "--points must be >= 2, got 1", out);
  ExpectBadInput(
      "ladder --case 10N --thrust-n 20..1 --families 0", "--families must be >= 1, got 0", out);
  const std::string fixture = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_";
  ExpectBadInput(
      "ladder --case 5N --thrust-n 5..4 --from " + fixture + "indirect_unconstrained.json",
      fixture + "indirect_unconstrained.json: engine does not match case 5N",
      out);
  ExpectBadInput("ladder --case 10N --thrust-n 10..4 --from " + fixture + "indirect.json",
                 "--from: " + fixture +
                     "indirect.json must be a converged extremal without touches (the family "
                     "without the bound: the _unconstrained file beside a bounded one)",
                 out);
}

}  // namespace
}  // namespace lt3b::testing
