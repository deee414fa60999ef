// The lt3b executable's handling of bad input: one line on stderr naming the file, the field and
// what is allowed, exit code 2, and no output file written. Each test is one class of
// bad input, from the command line, a case file or a solution file.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "approx/optimizer.h"
#include "tests/run_lt3b.h"

namespace {

using Run = lt3b::testing::Lt3bRun;
using lt3b::testing::ExpectBadInput;
using lt3b::testing::ReadText;
using lt3b::testing::RunLt3b;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The stored 10 N approx solution with one edit, written to a temporary file.
std::string EditedApprox(const std::string& name,
                         const std::function<void(nlohmann::json&)>& edit,
                         const std::string& stored = "10N_seed1_approx.json") {
  nlohmann::json j =
      nlohmann::json::parse(ReadText(std::string(LT3B_SOURCE_DIR) + "/tests/data/" + stored));
  edit(j);
  return Write(name, j.dump());
}

// cases/10N.toml with its only occurrence of `from` replaced by `to`.
std::string EditedCase(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadText(std::string(LT3B_SOURCE_DIR) + "/cases/10N.toml");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  return Write(name, text.replace(at, from.size(), to));
}

// ---- command line ----

TEST(CliTest, UnknownCaseNameIsBadInput) {
  ExpectBadInput("approx --case 11N",
                 "unknown built-in case '11N' (built-in cases: 10N, 5N, 2N; or give the path of a "
                 ".toml case file)");
}

// Refused at parsing, before any stage runs (verify's swarm would take minutes first).
TEST(CliTest, UnknownArrivalIsBadInput) {
  for (const char* command : {"approx", "shoot", "verify", "scan --nrev 5"}) {
    ExpectBadInput(std::string(command) + " --case 10N --arrival foo",
                   "--arrival: must be point or halo, got 'foo'");
  }
}

TEST(CliTest, MalformedOrderIsBadInput) {
  ExpectBadInput("approx --case 10N --order 5",
                 "--order must be ND,NP (two integers in [0, 60]), got '5'");
  ExpectBadInput("approx --case 10N --order 5,61",
                 "--order: each order must be an integer in [0, 60], got '61'");
  ExpectBadInput("approx --case 10N --order 5,8,1",
                 "--order: each order must be an integer in [0, 60], got '8,1'");
}

TEST(CliTest, NegativeMinimumAltitudeIsBadInput) {
  ExpectBadInput("approx --case 10N --min-altitude-km -5",
                 "--min-altitude-km must be a finite number >= 0 or 'off', got '-5'");
}

TEST(CliTest, NonFiniteMinimumAltitudeIsBadInput) {
  ExpectBadInput("approx --case 10N --min-altitude-km nan",
                 "--min-altitude-km must be a finite number >= 0 or 'off', got 'nan'");
  ExpectBadInput("approx --case 10N --min-altitude-km 1e999",
                 "--min-altitude-km must be a finite number >= 0 or 'off', got '1e999'");
}

TEST(CliTest, MinimumAltitudeAboveTheStartIsBadInput) {
  ExpectBadInput("approx --case 10N --min-altitude-km 500",
                 "--min-altitude-km: 500 km is above the initial state's altitude (400.0 km), "
                 "which no thrust law can change");
}

TEST(CliTest, NrevOutOfRangeIsBadInput) {
  ExpectBadInput("approx --case 10N --nrev -1", "--nrev must be an integer in [0, 200], got -1");
  ExpectBadInput("verify --case 10N --nrev 201", "--nrev must be an integer in [0, 200], got 201");
}

TEST(CliTest, MalformedNrevRangeIsBadInput) {
  ExpectBadInput("scan --case 10N --nrev 3-8",
                 "--nrev must be A..B or A with integers in [0, 200], got '3-8'");
  ExpectBadInput("scan --case 10N --nrev 3..",
                 "--nrev must be A..B or A with integers in [0, 200], got '3..'");
  ExpectBadInput("scan --case 10N --nrev 8..3", "--nrev A..B needs A <= B, got '8..3'");
  // scan.md goes beside the JSON under the same stem, so --out must be the JSON.
  ExpectBadInput("scan --case 10N --nrev 5 --out scan.md",
                 "--out must name a .json file, got 'scan.md'");
  ExpectBadInput("scan --case 10N --nrev 3..201",
                 "--nrev must be A..B or A with integers in [0, 200], got '3..201'");
}

// CLI11 alone reads "-1" into the unsigned seed as 2^64 - 1, and 2^64 as well, and runs the swarm
// with it. Every subcommand that takes a seed reads it through app/options.h.
TEST(CliTest, SeedOutsideUint64IsBadInput) {
  for (const std::string command : {"approx --case 10N",
                                    "scan --case 10N --nrev 4..5",
                                    "verify --case 10N",
                                    "fuel --case 10N"}) {
    ExpectBadInput(command + " --seed -1", "--seed: must be an integer in [0, 2^64 - 1], got '-1'");
    ExpectBadInput(command + " --seed 18446744073709551616",
                   "--seed: must be an integer in [0, 2^64 - 1], got '18446744073709551616'");
    ExpectBadInput(command + " --seed 1e3",
                   "--seed: must be an integer in [0, 2^64 - 1], got '1e3'");
  }
}

// --case is declared and read in one place (app/options.h) by every subcommand that takes it.
TEST(CliTest, UnknownCaseIsTheSameLineInEverySubcommand) {
  const std::string approx = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  for (const std::string& command : std::vector<std::string>{"approx",
                                                             "guess --from " + approx,
                                                             "shoot --from " + approx,
                                                             "verify",
                                                             "scan --nrev 4..5",
                                                             "fuel",
                                                             "halo",
                                                             "plot " + approx,
                                                             "export --from " + approx +
                                                                 " --format oem --epoch "
                                                                 "2027-01-15T00:00:00 --out " +
                                                                 ::testing::TempDir() + "x.oem"}) {
    ExpectBadInput(command + " --case 11N",
                   "unknown built-in case '11N' (built-in cases: 10N, 5N, 2N; or give the path of "
                   "a .toml case file)");
  }
}

TEST(CliTest, ThreadsOutOfRangeIsBadInput) {
  ExpectBadInput("approx --case 10N --threads 300", "--threads: Value 300 not in range 0 to 256");
}

TEST(CliTest, NonPositiveWallBudgetIsBadInput) {
  ExpectBadInput("verify --case 10N --max-wall-s 0",
                 "--max-wall-s: must be a number of seconds in (0, 2.6e+06], got '0'");
  ExpectBadInput("approx --case 10N --max-wall-s nan",
                 "--max-wall-s: must be a number of seconds in (0, 2.6e+06], got 'nan'");
}

TEST(CliTest, UnknownOptimizerIsBadInput) {
  ExpectBadInput(
      "approx --case 10N --optimizer bogus",
      "--optimizer: must be one of " + lt3b::approx::OptimizerNameList() + ", got bogus");
}

TEST(CliTest, PagmoOptimizerWithoutPagmoIsBadInput) {
  if (lt3b::approx::IsBuilt(lt3b::approx::Optimizer::kCmaes)) GTEST_SKIP() << "built with pagmo";
  ExpectBadInput("verify --case 10N --optimizer cmaes",
                 "--optimizer: cmaes needs pagmo, and this build has none (LT3B_WITH_PAGMO=ON "
                 "scripts/bootstrap builds it)");
}

TEST(CliTest, UnknownOptionIsBadInput) {
  ExpectBadInput("approx --case 10N --bogus", "The following argument was not expected: --bogus");
}

TEST(CliTest, OutputDirectoryThatIsAFileIsBadInput) {
  const std::string path = Write("lt3b_cli_plain_file", "not a directory\n");
  ExpectBadInput("verify --case 10N --out " + path,
                 "--out: cannot create " + path + ": Not a directory");
}

// ---- case files ----

TEST(CliTest, CaseFileErrorsNameTheFileAndField) {
  const std::string path =
      EditedCase("lt3b_cli_bad_case.toml", "thrust_n = 10.0", "thrust_n = -10.0");
  ExpectBadInput("approx --case " + path,
                 path + ": spacecraft.thrust_n must be a finite number > 0, got -10.0");
}

TEST(CliTest, CaseFileThatIsADirectoryIsBadInput) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/cases/";
  ExpectBadInput("approx --case " + path, "cannot read " + path + ": Is a directory");
}

TEST(CliTest, CaseWithTargetInsideTheEarthIsBadInput) {
  const std::string path = EditedCase("lt3b_cli_target_in_earth.toml",
                                      "0.8233851820674670, 0.0, -0.0222775562732323,",
                                      "0.0, 0.0, 0.0,");
  ExpectBadInput("approx --case " + path,
                 path +
                     ": boundary.target must not lie inside the Earth (radius 6378.137 km), "
                     "got a position 4670.744 km from its centre");
}

TEST(CliTest, CaseWithNanStateIsBadInput) {
  const std::string path = EditedCase("lt3b_cli_nan_state.toml", "-0.0194885114586668,", "nan,");
  ExpectBadInput("approx --case " + path,
                 path + ": boundary.initial[0] must be a finite number, got nan");
}

// The mass m = 1 - (tmax/c) t reaches 0 at c/tmax: the swarm must not try times beyond it.
TEST(CliTest, CaseWithTimesBeyondThePropellantIsBadInput) {
  const std::string path =
      EditedCase("lt3b_cli_burnout.toml", "tf_bounds = [1.2, 2.4]", "tf_bounds = [1.2, 12.0]");
  ExpectBadInput("approx --case " + path,
                 path +
                     ": approx.tf_bounds must end before the propellant runs out at c/tmax = "
                     "11.7468 TU, got [1.2, 12]");
}

// It used to abort in the swarm's allocation (bad_alloc, exit 134).
TEST(CliTest, CaseWithHugeSwarmIsBadInput) {
  const std::string path =
      EditedCase("lt3b_cli_huge_swarm.toml", "swarm_size = 60", "swarm_size = 2147483647");
  ExpectBadInput("approx --case " + path,
                 path + ": approx.swarm_size must be an integer in [2, 10000], got 2147483647");
}

TEST(CliTest, CaseWithUnknownKeyIsBadInput) {
  const std::string path = EditedCase("lt3b_cli_typo.toml", "isp_s = ", "isp = ");
  ExpectBadInput("approx --case " + path,
                 path + ": unknown key 'spacecraft.isp' (known keys: mass_kg, isp_s, thrust_n)");
}

// ---- solution (guess) files ----

TEST(CliTest, UnreadableSolutionFileIsBadInputAndWritesNothing) {
  const std::string out = testing::TempDir() + "lt3b_cli_never_written.json";
  std::filesystem::remove(out);
  ExpectBadInput("approx --case 10N --from /nonexistent/approx.json --out " + out,
                 "cannot read /nonexistent/approx.json: No such file or directory");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliTest, SolutionFileThatIsADirectoryIsBadInput) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/cases";
  ExpectBadInput("approx --case 10N --from " + path, "cannot read " + path + ": Is a directory");
}

TEST(CliTest, TruncatedSolutionFileIsBadInput) {
  const std::string path = Write("lt3b_cli_truncated.json", "{\"kind\": \"approx\", \"tf\": ");
  ExpectBadInput("shoot --case 10N --from " + path,
                 path +
                     ": not valid JSON ([json.exception.parse_error.101] parse error at line "
                     "1, column 26: syntax error while parsing value - unexpected end of "
                     "input; expected '[', '{', or a literal)");
}

// nlohmann::json throws out_of_range, not parse_error, for a number beyond a double.
TEST(CliTest, NumberBeyondADoubleIsBadInput) {
  const std::string path = Write("lt3b_cli_overflow.json", "{\"tf\": 1e999}");
  ExpectBadInput("shoot --case 10N --from " + path,
                 path +
                     ": not valid JSON ([json.exception.out_of_range.406] number overflow "
                     "parsing '1e999')");
}

TEST(CliTest, SolutionFileThatIsNotAnObjectIsBadInput) {
  const std::string path = Write("lt3b_cli_array.json", "[1, 2, 3]");
  ExpectBadInput("guess --case 10N --from " + path, path + ": the file must be a JSON object");
}

TEST(CliTest, SolutionFileOfAnotherCaseIsBadInput) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/5N_seed1_approx.json";
  ExpectBadInput("shoot --case 10N --from " + path, path + ": engine does not match case 10N");
}

// shoot --thrust-n rescales the 10 N case as verify's does; the built-in 5 N case is the same
// problem written out in its own file, so both read the 5 N approximate file alike and shoot the
// same extremal from it, to the last digit.
TEST(CliTest, ShootAtAnotherThrustIsTheCaseAtThatThrust) {
  const std::string from = std::string(LT3B_SOURCE_DIR) + "/tests/data/5N_seed1_approx.json";
  const std::string scaled = testing::TempDir() + "lt3b_cli_shoot_10N_at_5.json";
  const std::string builtin = testing::TempDir() + "lt3b_cli_shoot_5N.json";
  const lt3b::testing::Lt3bRun a =
      RunLt3b("shoot --case 10N --thrust-n 5 --from " + from + " --out " + scaled);
  const lt3b::testing::Lt3bRun b = RunLt3b("shoot --case 5N --from " + from + " --out " + builtin);
  ASSERT_EQ(a.exit_code, 0) << a.stdout_text << a.stderr_text;
  ASSERT_EQ(b.exit_code, 0) << b.stdout_text << b.stderr_text;
  const nlohmann::json ja = nlohmann::json::parse(ReadText(scaled));
  const nlohmann::json jb = nlohmann::json::parse(ReadText(builtin));
  EXPECT_EQ(ja.at("tf"), jb.at("tf"));
  EXPECT_EQ(ja.at("lambda0"), jb.at("lambda0"));
  EXPECT_EQ(ja.at("engine"), jb.at("engine"));
  ExpectBadInput("shoot --case 10N --thrust-n 0.1 --from " + from,
                 "--thrust-n must be a thrust in (0.5, 50] N, got 0.1");
}

TEST(CliTest, SolutionFileOfAnotherKindIsBadInput) {
  const std::string path =
      EditedApprox("lt3b_cli_kind.json", [](auto& j) { j["kind"] = "indirect"; });
  ExpectBadInput("shoot --case 10N --from " + path,
                 path + ": kind must be \"approx\", got \"indirect\"");
}

TEST(CliTest, SolutionTimeBeyondThePropellantIsBadInput) {
  const std::string path = EditedApprox("lt3b_cli_tf.json", [](auto& j) { j["tf"] = 20.0; });
  ExpectBadInput("approx --case 10N --from " + path,
                 path +
                     ": tf must be < 11.7468 TU, when the propellant of case 10N runs out "
                     "(c/tmax), got 20");
}

TEST(CliTest, SolutionNrevBeyondAnIntIsBadInput) {
  const std::string path =
      EditedApprox("lt3b_cli_nrev.json", [](auto& j) { j["n_rev"] = 3000000000LL; });
  ExpectBadInput("approx --case 10N --from " + path,
                 path + ": n_rev must be an integer in [0, 200], got 3000000000");
}

TEST(CliTest, SolutionWithoutFourierTermsIsBadInput) {
  const std::string path = EditedApprox(
      "lt3b_cli_fourier.json", [](auto& j) { j["fourier"]["a"] = nlohmann::json::array(); });
  ExpectBadInput("guess --case 10N --from " + path, path + ": fourier.a must hold 1 to 61 numbers");
}

TEST(CliTest, SolutionWithWrongVectorLengthIsBadInput) {
  const std::string path =
      EditedApprox("lt3b_cli_initial.json", [](auto& j) { j["initial"].erase(5); });
  ExpectBadInput("shoot --case 10N --from " + path, path + ": initial must hold 6 numbers, got 5");
}

TEST(CliTest, SolutionWithHigherOrdersThanTheRunIsBadInput) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  ExpectBadInput("approx --case 10N --order-cap off --order 4,8 --from " + path,
                 path +
                     ": fourier orders (5, 8) exceed the orders (4, 8) of the case, --order or "
                     "--order-cap");
}

TEST(CliTest, OrderCapBelowTheOrdersIsBadInput) {
  ExpectBadInput("approx --case 10N --order 6,9 --order-cap 6,8",
                 "--order-cap: the cap (6, 8) is below the orders (6, 9) (each must be at least "
                 "its order)");
}

TEST(CliTest, OrderCapThatIsNotAPairOfIntegersIsBadInput) {
  ExpectBadInput("approx --case 10N --order-cap 20,x",
                 "--order-cap: each order must be an integer in [0, 60], got 'x'");
  ExpectBadInput("approx --case 10N --order-cap 61,61",
                 "--order-cap: each order must be an integer in [0, 60], got '61'");
  ExpectBadInput("approx --case 10N --order-cap 20",
                 "--order-cap must be ND,NP (two integers in [0, 60]), got '20'");
}

TEST(CliTest, IndirectFileWithZeroPrimerIsBadInput) {
  nlohmann::json j = nlohmann::json::parse(
      ReadText(std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json"));
  j["kind"] = "indirect";
  j["converged"] = false;
  j["status"] = "not converged";
  j["lambda0"] = {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.5};
  const std::string path = Write("lt3b_cli_indirect.json", j.dump());
  ExpectBadInput("plot --case 10N " + path,
                 path +
                     ": lambda0 lv = lambda0[3:6] must not be zero: it sets the thrust "
                     "direction");
}

TEST(CliTest, ApproxFileGivenAsGuessNamesItsFlag) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  ExpectBadInput("shoot --case 10N --guess " + path,
                 path + ": an approximate solution (kind approx) goes to --from, not --guess");
}

TEST(CliTest, GuessFileGivenAsApproxNamesItsFlag) {
  const std::string path =
      EditedApprox("lt3b_cli_guess_kind.json", [](auto& j) { j["kind"] = "costate_guess"; });
  ExpectBadInput("shoot --case 10N --from " + path,
                 path + ": a costate guess (kind costate_guess) goes to --guess, not --from");
}

TEST(CliTest, GuessFileOfAnotherCaseIsBadInput) {
  const std::string path = EditedApprox("lt3b_cli_guess_case.json", [](auto& j) {
    j["kind"] = "costate_guess";
    j["engine"]["tmax"] = 1.0;
  });
  ExpectBadInput("shoot --case 10N --guess " + path, path + ": engine does not match case 10N");
}

TEST(CliTest, GuessFileWithoutCostatesIsBadInput) {
  const std::string path = EditedApprox("lt3b_cli_guess_lambda.json", [](auto& j) {
    j["kind"] = "costate_guess";
    j["source"] = "approx.json";
    j["lambda0"] = {1.0, 2.0};
  });
  ExpectBadInput("shoot --case 10N --guess " + path, path + ": lambda0 must hold 7 numbers, got 2");
}

TEST(CliTest, ShootWithoutAnInputIsBadInput) {
  ExpectBadInput("shoot --case 10N",
                 "shoot needs --guess (a costate guess file) or --from (an approx file)");
}

// ---- the guess file as an input ----

// `guess --out` then `shoot --guess` starts the solve from the very lambda0 and tf that
// `shoot --from` estimates (the file holds them with 17 digits), so both land on one extremal.
TEST(CliTest, ShootFromTheGuessFileLandsOnTheExtremalOfShootFrom) {
  // Same start, same deterministic solve: only the last digits of the file's doubles may differ.
  constexpr double kSameExtremalTfTolerance = 1e-10;
  const std::string approx = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  const std::string dir = testing::TempDir();
  const std::string guess = dir + "lt3b_cli_guess.json";
  const std::string from_guess = dir + "lt3b_cli_shot_from_guess.json";
  const std::string from_approx = dir + "lt3b_cli_shot_from_approx.json";
  ASSERT_EQ(RunLt3b("guess --case 10N --from " + approx + " --out " + guess).exit_code, 0);
  ASSERT_EQ(RunLt3b("shoot --case 10N --guess " + guess + " --out " + from_guess).exit_code, 0);
  ASSERT_EQ(RunLt3b("shoot --case 10N --from " + approx + " --out " + from_approx).exit_code, 0);
  const nlohmann::json a = nlohmann::json::parse(ReadText(from_guess));
  const nlohmann::json b = nlohmann::json::parse(ReadText(from_approx));
  EXPECT_TRUE(a["converged"].get<bool>());
  EXPECT_NEAR(a["tf"].get<double>(), b["tf"].get<double>(), kSameExtremalTfTolerance);
  EXPECT_EQ(a["n_rev"], b["n_rev"]);
}

// ---- outputs ----

// A run that fails on its input leaves an existing output as it was, and no temporary beside it.
TEST(CliTest, FailedRunLeavesThePriorOutputUntouched) {
  const std::filesystem::path dir = testing::TempDir() + "lt3b_cli_prior_output";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "approx.json").string();
  const std::string prior = "{\"written\": \"by an earlier run\"}\n";
  Write("lt3b_cli_prior_output/approx.json", prior);
  const std::string bad = EditedApprox("lt3b_cli_prior_bad.json", [](auto& j) { j["tf"] = -1; });
  ExpectBadInput("approx --case 10N --no-polish --from " + bad + " --out " + out,
                 bad + ": tf must be > 0, got -1.000000");
  EXPECT_EQ(ReadText(out), prior);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
}

// A run past its --max-wall-s ends with its reason and exit 1, and writes nothing: the prior
// output stays, and no temporary is left. The swarm alone takes ~10 s, so 0.5 s always runs out
// in the approximate stage, and only the watchdog prints this line.
TEST(CliTest, RunPastItsWallBudgetWritesNothing) {
  const std::filesystem::path dir = testing::TempDir() + "lt3b_cli_budget";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string prior = "{\"written\": \"by an earlier run\"}\n";
  Write("lt3b_cli_budget/report.json", prior);
  const auto run =
      RunLt3b("verify --case 10N --quiet --no-plots --max-wall-s 0.5 --out " + dir.string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.stderr_text,
            "lt3b: error: the wall-clock budget ran out (--max-wall-s 0.5); nothing written\n");
  EXPECT_EQ(ReadText((dir / "report.json").string()), prior);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
}

}  // namespace
