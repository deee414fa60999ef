// lt3b scan writes each row as it ends and a rerun reads the rows back: the same
// scan.json without running them again, and rows of other settings refused.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cr3bp/json_io.h"
#include "tests/run_lt3b.h"

namespace lt3b::testing {
namespace {

TEST(ScanResumeCliTest, ARerunReadsTheRowsBack) {
  const std::string dir = ::testing::TempDir() + "scan_resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/scan.json";
  const std::string command = "scan --case 10N --nrev 5 --quiet --out " + out;
  const Lt3bRun first = RunLt3b(command);
  ASSERT_EQ(first.exit_code, 0) << first.stdout_text << first.stderr_text;
  const std::string ledger_path = dir + "/scan_n5_row.json";
  const nlohmann::json ledger = json_io::Parse(ReadText(ledger_path), ledger_path);
  EXPECT_EQ(ledger.at("kind"), "scan_row");
  EXPECT_EQ(ledger.at("n_rev"), 5);
  for (const nlohmann::json& file : ledger.at("files")) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file.get<std::string>())) << file;
  }
  const nlohmann::json scan = json_io::Parse(ReadText(out), out);

  const Lt3bRun again = RunLt3b(command);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(again.stdout_text.find("read back from scan_n5_row.json"), std::string::npos)
      << again.stdout_text;
  EXPECT_EQ(again.stdout_text.find("swarm ("), std::string::npos);  // no guide was run again
  EXPECT_EQ(json_io::Parse(ReadText(out), out), scan);

  const Lt3bRun other = RunLt3b(command + " --seed 2");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(other.stderr_text.rfind("lt3b: error: --out: the rows beside it were found with "
                                    "other settings (scan_n5_row.json: ",
                                    0),
            0u)
      << other.stderr_text;
  EXPECT_EQ(json_io::Parse(ReadText(out), out), scan);
}

}  // namespace
}  // namespace lt3b::testing
