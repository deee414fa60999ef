// The lt3b executable's handling of bad input: one line on stderr naming the field, exit code 2,
// and no output file written.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace {

struct Run {
  int exit_code = -1;
  std::string stderr_text;
};

Run RunLt3b(const std::string& arguments) {
  const std::string err = testing::TempDir() + "lt3b_cli_stderr.txt";
  const std::string command =
      std::string(LT3B_BINARY_DIR) + "/app/lt3b " + arguments + " > /dev/null 2> " + err;
  const int status = std::system(command.c_str());
  Run run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  run.stderr_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return run;
}

void ExpectBadInput(const std::string& arguments, const std::string& message) {
  const Run run = RunLt3b(arguments);
  EXPECT_EQ(run.exit_code, 2) << arguments;
  EXPECT_EQ(run.stderr_text, "lt3b: error: " + message + "\n") << arguments;
}

TEST(CliTest, UnknownCaseNameIsBadInput) {
  ExpectBadInput("approx --case 11N",
                 "unknown built-in case '11N' (built-in cases: 10N, 5N, 2N; or give the path of a "
                 ".toml case file)");
}

TEST(CliTest, MalformedOrderIsBadInput) {
  ExpectBadInput("approx --case 10N --order 5",
                 "--order must be ND,NP (two integers in [0, 30]), got '5'");
  ExpectBadInput("approx --case 10N --order 5,31",
                 "--order: each order must be an integer in [0, 30], got '31'");
}

TEST(CliTest, NegativeMinimumAltitudeIsBadInput) {
  ExpectBadInput("approx --case 10N --min-altitude-km -5",
                 "--min-altitude-km must be a finite number >= 0 or 'off', got '-5'");
}

TEST(CliTest, MinimumAltitudeAboveTheStartIsBadInput) {
  ExpectBadInput("approx --case 10N --min-altitude-km 500",
                 "--min-altitude-km: 500 km is above the initial state's altitude (400.0 km), "
                 "which no thrust law can change");
}

TEST(CliTest, NegativeNrevIsBadInput) {
  ExpectBadInput("approx --case 10N --nrev -1", "--nrev must be >= 0, got -1");
}

TEST(CliTest, MalformedNrevRangeIsBadInput) {
  ExpectBadInput("scan --case 10N --nrev 3-8",
                 "--nrev must be A..B or A with integers in [0, 200], got '3-8'");
  ExpectBadInput("scan --case 10N --nrev 3..",
                 "--nrev must be A..B or A with integers in [0, 200], got '3..'");
  ExpectBadInput("scan --case 10N --nrev 8..3", "--nrev A..B needs A <= B, got '8..3'");
}

TEST(CliTest, UnreadableSolutionFileIsBadInputAndWritesNothing) {
  const std::string out = testing::TempDir() + "lt3b_cli_never_written.json";
  std::filesystem::remove(out);
  ExpectBadInput("approx --case 10N --from /nonexistent/approx.json --out " + out,
                 "cannot read /nonexistent/approx.json: No such file or directory");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliTest, CaseFileErrorsNameTheFileAndField) {
  const std::string path = testing::TempDir() + "lt3b_cli_bad_case.toml";
  std::ifstream good(std::string(LT3B_SOURCE_DIR) + "/cases/10N.toml");
  std::string text((std::istreambuf_iterator<char>(good)), std::istreambuf_iterator<char>());
  text.replace(text.find("thrust_n = 10.0"), 15, "thrust_n = -10.0");
  std::ofstream(path) << text;
  ExpectBadInput("approx --case " + path,
                 path + ": spacecraft.thrust_n must be a finite number > 0, got -10.0");
}

}  // namespace
