// lt3b verify end to end from a stored approximate solution: the files it writes and what they
// say, checked against the re-integration rule and the arithmetic of the report.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "tests/run_lt3b.h"
#include "tests/test_util.h"

namespace lt3b {
namespace {

TEST(VerifyTest, FromAStoredApproxSolutionItConvergesAndReportsIt) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "lt3b_verify";
  std::filesystem::remove_all(dir);
  const std::string approx = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_seed1_approx.json";
  const testing::Lt3bRun run =
      testing::RunLt3b("verify --case 10N --no-plots --from " + approx + " --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  for (const char* name :
       {"approx.json", "approx.csv", "indirect.json", "indirect.csv", "report.json", "report.md"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string indirect_path = (dir / "indirect.json").string();
  const json_io::Json indirect = json_io::Parse(ReadFile(indirect_path), indirect_path);
  const shooting::RecordedExtremal file =
      shooting::IndirectSolutionFromJson(indirect, c, indirect_path);
  EXPECT_TRUE(file.IsConverged());
  // Converged means the re-integration meets the target to 1e-9, as the file says.
  EXPECT_LT(indirect.at("reintegration").at("pos_err").get<double>(), 1e-9);
  EXPECT_LT(indirect.at("reintegration").at("vel_err").get<double>(), 1e-9);
  // Always-on thrust: the propellant of tf from the spacecraft in SI.
  EXPECT_NEAR(indirect.at("m_p").get<double>(),
              testing::PropellantFromSi(c.spacecraft, c.units, file.solution.tf),
              testing::kSiRounding);

  const std::string report_path = (dir / "report.json").string();
  const json_io::Json report = json_io::Parse(ReadFile(report_path), report_path);
  // The report's column says what the indirect file says, and its error is their arithmetic.
  EXPECT_EQ(report.at("indirect").at("tf").get<double>(), file.solution.tf);
  EXPECT_EQ(report.at("indirect").at("converged"), true);
  const double approx_tf = report.at("approx").at("tf").get<double>();
  EXPECT_NEAR(report.at("errors").at("approx_vs_indirect").at("tf_pct").get<double>(),
              100.0 * (approx_tf - file.solution.tf) / file.solution.tf,
              1e-12);
}

TEST(VerifyTest, AnUnreadableApproxFileIsBadInput) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "lt3b_verify_bad";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(testing::RunLt3b("verify --case 10N --from /nonexistent.json --out " + dir.string())
                .exit_code,
            2);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace lt3b
