// `lt3b halo` (app/halo_command.cc): the file it writes, and its bad input (one line on stderr
// naming the option or field, exit 2, no output file) and numerical failure (exit 1, no file).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/run_lt3b.h"

namespace {

using lt3b::testing::Lt3bRun;
using lt3b::testing::ReadText;
using lt3b::testing::RunLt3b;

std::string TempPath(const std::string& suffix) {
  // One file per test: ctest -j runs the tests side by side.
  return testing::TempDir() + "lt3b_halo_" +
         testing::UnitTest::GetInstance()->current_test_info()->name() + suffix;
}

// The paper's target with the mu of its source, with which it is periodic (METHOD.md §5).
constexpr double kPublishedMu = 0.0121506683;

TEST(HaloCommandTest, CaseTargetCorrectedOntoItsHalo) {
  // The corrector stops at |(vx, vz)| <= 1e-11 at the half period; x0 and vy0 follow to ~1e-12.
  constexpr double kCorrected = 1e-10;
  const std::string out = TempPath(".json");
  std::filesystem::remove(out);
  const Lt3bRun run = RunLt3b("halo --case 10N --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(ReadText(out));
  EXPECT_EQ(j["kind"], "halo");
  EXPECT_EQ(j["lagrange"], "L1");
  EXPECT_EQ(j["branch"], "south");
  EXPECT_EQ(j["hold"], "z0");
  EXPECT_EQ(j["mu"].get<double>(), 0.012150582);
  EXPECT_EQ(j["mu_source"], "case");
  // z0 held: the case's, exactly.
  EXPECT_EQ(j["initial"][2].get<double>(), -0.0222775562732323);
  EXPECT_EQ(j["initial"][1].get<double>(), 0.0);
  // With the paper's mu the target is not quite periodic (METHOD.md §5): the nearest halo lies a
  // few 1e-7 LU from it, and the target itself drifts ~1e-3 away in one period.
  EXPECT_GT(j["target_offset"]["pos"].get<double>(), 1e-8);
  EXPECT_LT(j["target_offset"]["pos"].get<double>(), 1e-5);
  EXPECT_GT(j["target_return_error"]["pos"].get<double>(), 1e-4);
  EXPECT_LT(j["return_error"]["dopri5"].get<double>(), 1e-10);
  EXPECT_GT(j["stability_index"].get<double>(), 500.0);
  EXPECT_LE(j["correction"]["residuals"].back().get<double>(), kCorrected);
  for (const char* key : {"period", "period_days", "jacobi", "az_km", "monodromy", "units"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(HaloCommandTest, PublishedMuMakesTheTargetPeriodic) {
  // METHOD.md §5: with mu = 0.0121506683 the target crosses y = 0 again perpendicularly (vx ~
  // 3e-13): the correction leaves it where it is, to the corrector's tolerance.
  constexpr double kPeriodic = 1e-10;
  const std::string out = TempPath(".json");
  const Lt3bRun run = RunLt3b("halo --case 10N --mu 0.0121506683 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(ReadText(out));
  EXPECT_EQ(j["mu"].get<double>(), kPublishedMu);
  EXPECT_EQ(j["mu_source"], "given");
  EXPECT_LT(j["target_offset"]["pos"].get<double>(), kPeriodic);
  EXPECT_LT(j["target_offset"]["vel"].get<double>(), kPeriodic);
  EXPECT_EQ(j["correction"]["iterations"].get<int>(), 0);
}

TEST(HaloCommandTest, RichardsonGuessCorrected) {
  const std::string out = TempPath(".json");
  const Lt3bRun run = RunLt3b("halo --lagrange L2 --branch north --az-km 15000 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(ReadText(out));
  EXPECT_EQ(j["lagrange"], "L2");
  EXPECT_EQ(j["branch"], "north");
  EXPECT_GT(j["initial"][0].get<double>(), 1.0);
  // The northern L2 halo rises highest half a period from its reference crossing, where it is
  // below z = 0.
  EXPECT_LT(j["initial"][2].get<double>(), 0.0);
  EXPECT_GT(j["az_km"].get<double>(), 15000.0);
  EXPECT_TRUE(j["target_offset"].is_null());
  EXPECT_EQ(j["richardson"]["az_km"].get<double>(), 15000.0);
  EXPECT_LT(j["return_error"]["dopri5"].get<double>(), 1e-10);
}

void ExpectBadInput(const std::string& arguments, const std::string& message) {
  lt3b::testing::ExpectBadInput(arguments, message, TempPath(".json"));
}

TEST(HaloCommandTest, LagrangePointOtherThanL1OrL2IsBadInput) {
  ExpectBadInput("halo --lagrange L3 --az-km 10000",
                 "--lagrange must be L1 or L2 (the collinear points with halo families that lt3b "
                 "builds), got 'L3'");
}

TEST(HaloCommandTest, UnknownBranchIsBadInput) {
  ExpectBadInput("halo --branch east --az-km 10000", "--branch must be north or south, got 'east'");
}

TEST(HaloCommandTest, AmplitudeOutsideTheFamilysRangeIsBadInput) {
  ExpectBadInput("halo --az-km 50000",
                 "--az-km must be in [1160.4, 23208.0] km for L1 (Richardson's guess: Az / gamma "
                 "in [0.02, 0.4]), got 50000");
  ExpectBadInput("halo --az-km -3",
                 "--az-km must be in [1160.4, 23208.0] km for L1 (Richardson's guess: Az / gamma "
                 "in [0.02, 0.4]), got -3");
}

TEST(HaloCommandTest, BranchWithoutAmplitudeIsBadInput) {
  ExpectBadInput("halo --branch south",
                 "--lagrange and --branch build Richardson's guess and need --az-km");
  ExpectBadInput("halo",
                 "halo needs --case (to correct its target) or --az-km (Richardson's guess)");
}

TEST(HaloCommandTest, BadMuAndHoldAreBadInput) {
  ExpectBadInput("halo --case 10N --mu 0.7", "--mu must be in (0, 0.5], got 0.7");
  ExpectBadInput("halo --case 10N --hold y0", "--hold must be z0 or x0, got 'y0'");
}

TEST(HaloCommandTest, CorrectionThatDoesNotConvergeExitsOneAndWritesNothing) {
  const std::string out = TempPath(".json");
  std::filesystem::remove(out);
  const Lt3bRun run = RunLt3b("halo --az-km 10000 --max-iterations 1 --out " + out);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_NE(run.stdout_text.find("correction did not converge after 1 iteration"),
            std::string::npos)
      << run.stdout_text;
}

TEST(HaloCommandTest, CaseTargetThatIsBothAStateAndAHaloIsBadInput) {
  const std::string path = TempPath(".toml");
  std::ofstream(path, std::ios::binary)
      << ReadText(std::string(LT3B_SOURCE_DIR) + "/cases/10N.toml")
      << "\n[target]\nhalo = { lagrange = \"L1\", branch = \"south\", az_km = 8000, phase = 0 }\n";
  ExpectBadInput("halo --case " + path,
                 path + ": boundary.target and target.halo both name the target: give one of them");
}

// --arrival halo on a case whose target corrects onto no halo (a crossing far from L1, which
// `lt3b halo --case` does not converge from either): one line and exit 1, before the swarm runs,
// and no output.
TEST(HaloCommandTest, ArrivalOnATargetOffAnyHaloFailsBeforeTheSwarm) {
  const std::string path = TempPath(".toml");
  const std::string out = TempPath("_out");
  std::filesystem::remove_all(out);
  std::string text = ReadText(std::string(LT3B_SOURCE_DIR) + "/cases/10N.toml");
  const std::string target = "target = [0.8233851820674670, 0.0, -0.0222775562732323,";
  const std::string velocity = "0.0, 0.1341841702624370, 0.0]";
  ASSERT_NE(text.find(target), std::string::npos);
  ASSERT_NE(text.find(velocity), std::string::npos);
  text.replace(text.find(target), target.size(), "target = [0.5, 0.0, -0.3,");
  text.replace(text.find(velocity), velocity.size(), "0.0, 0.9, 0.0]");
  std::ofstream(path, std::ios::binary) << text;
  for (const std::string command : {"approx", "verify", "scan"}) {
    SCOPED_TRACE(command);
    const std::string tail = command == "scan"     ? "/scan.json --nrev 5..5"
                             : command == "verify" ? " --no-plots"
                                                   : "";
    const Lt3bRun run =
        RunLt3b(command + " --case " + path + " --arrival halo --out " + out + tail);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(
        run.stderr_text.rfind(
            "lt3b: error: --arrival halo: the case's target does not correct onto a halo: ", 0),
        0u)
        << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << run.stderr_text;
    EXPECT_EQ(run.stdout_text.find("approximate solution"), std::string::npos);
    EXPECT_EQ(run.stdout_text.find("search box"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
