// The fuel runner (validation/fuel_run.h): bad input is one InputError naming the library's field,
// with nothing written; at tf = tf_min it writes the minimum-time transfer (m_p = (tmax / c)
// tf_min); at 1.1 tf_min it reaches the command line's committed result and reports every
// accepted step of the homotopy.

#include "validation/fuel_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "tests/ten_n_rev5.h"

namespace lt3b::validation {
namespace {

using testing::TenNRev5;

// A run from the N_rev 5 extremal into a directory of the test's own.
FuelRunOptions FromTenNRev5(const std::string& test) {
  FuelRunOptions o;
  o.extremal = TenNRev5().solution;
  o.extremal_source = "10N N_rev 5";
  o.out = ::testing::TempDir() + "fuel_run_test_" + test;
  o.plots = false;
  std::filesystem::remove_all(o.out);
  return o;
}

void ExpectBadInput(const std::string& test,
                    const std::function<void(FuelRunOptions*)>& change,
                    const std::string& message) {
  FuelRunOptions o = FromTenNRev5(test);
  o.tf_ratio = 1.1;
  change(&o);
  try {
    RunFuel(TenNRev5().c, o);
    ADD_FAILURE() << "no InputError, expected: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
  EXPECT_FALSE(std::filesystem::exists(o.out)) << message;
}

TEST(FuelRunTest, ABadFlightTimeNamesItsField) {
  ExpectBadInput(
      "ratio",
      [](FuelRunOptions* o) { o->tf_ratio = 0.9; },
      "tf_ratio must be >= 1 (no transfer is faster than the minimum time), got 0.9");
  ExpectBadInput(
      "tf",
      [](FuelRunOptions* o) {
        o->tf_ratio.reset();
        o->tf = 0.0;
      },
      "tf must be > 0 TU, got 0");
  ExpectBadInput(
      "tf_days",
      [](FuelRunOptions* o) {
        o->tf_ratio.reset();
        o->tf_days = -3.0;
      },
      "tf_days must be > 0, got -3");
  ExpectBadInput(
      "two",
      [](FuelRunOptions* o) { o->tf = 2.0; },
      "fuel needs exactly one of tf_ratio, tf, tf_days and sweep");
  ExpectBadInput(
      "none",
      [](FuelRunOptions* o) { o->tf_ratio.reset(); },
      "fuel needs exactly one of tf_ratio, tf, tf_days and sweep");
}

TEST(FuelRunTest, ASweepOfOnePointOrBackwardsNamesItsField) {
  ExpectBadInput(
      "one_point",
      [](FuelRunOptions* o) {
        o->tf_ratio.reset();
        o->sweep = {{1.1, 1.2}};
        o->sweep_points = 1;
      },
      "sweep_points must be >= 2, got 1");
  ExpectBadInput(
      "backwards",
      [](FuelRunOptions* o) {
        o->tf_ratio.reset();
        o->sweep = {{1.2, 1.1}};
      },
      "sweep must be A..B with 1 <= A < B, got 1.2..1.1");
  ExpectBadInput(
      "ladder",
      [](FuelRunOptions* o) {
        o->extremal.reset();
        o->ladder = ::testing::TempDir();
        o->tf_ratio.reset();
        o->sweep = {{1.1, 1.2}};
      },
      "sweep follows one family: give it as from, not ladder");
}

TEST(FuelRunTest, TheStartIsGivenOnce) {
  ExpectBadInput(
      "neither",
      [](FuelRunOptions* o) { o->extremal.reset(); },
      "fuel needs a start: from, ladder or extremal");
  ExpectBadInput(
      "both",
      [](FuelRunOptions* o) {
        o->extremal.reset();
        o->from = TenNRev5().path;
        o->ladder = ::testing::TempDir();
      },
      "from and ladder both name the start: give one");
  ExpectBadInput(
      "file_and_extremal",
      [](FuelRunOptions* o) { o->from = TenNRev5().path; },
      "from and extremal both name the start: give one");
}

// The field names are the caller's: the command line's flags (tests/fuel_cli_test.cc).
TEST(FuelRunTest, TheCallerNamesTheFields) {
  ExpectBadInput(
      "named",
      [](FuelRunOptions* o) {
        o->tf_ratio_field = "--tf-ratio";
        o->tf_ratio = 0.5;
      },
      "--tf-ratio must be >= 1 (no transfer is faster than the minimum time), got 0.5");
}

TEST(FuelRunTest, AStartThatIsNoFuelStartIsBadInput) {
  const std::string bounded = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect.json";
  ExpectBadInput(
      "touches",
      [&](FuelRunOptions* o) {
        o->extremal = shooting::IndirectSolutionFromJson(
                          json_io::Parse(ReadFile(bounded), bounded), TenNRev5().c, bounded)
                          .solution;
      },
      "extremal: touches: the minimum-time extremal touches the altitude bound, and the fuel "
      "problem has no bound; give the family's unconstrained extremal (verify's "
      "indirect_unconstrained.json or scan's scan_nN_indirect_unconstrained.json)");
  // The family's minimum time, 1.63737321 TU, is the file's tf; its days at 375676.967 s a TU.
  ExpectBadInput(
      "below",
      [](FuelRunOptions* o) {
        o->tf_ratio.reset();
        o->tf = 1.6;
      },
      "tf must be >= the family's minimum time 1.63737321 TU (7.1195 days), got 1.6");
  ExpectBadInput(
      "no_out", [](FuelRunOptions* o) { o->out.clear(); }, "out must name the output directory");
}

TEST(FuelRunTest, BadHomotopySettingsAreBadInput) {
  ExpectBadInput(
      "settings",
      [](FuelRunOptions* o) { o->fuel.eps_min = 1.0; },
      "FuelOptions::eps_min must be in (0, 1), got 1");
  ExpectBadInput(
      "homotopy_max_s",
      [](FuelRunOptions* o) { o->fuel.max_wall_s = 0.0; },
      "homotopy_max_s must be > 0 s, got 0");
}

// At tf = tf_min the fuel transfer is the minimum-time one, full thrust throughout: m_p =
// (tmax / c) tf_min, to the re-integration's round-off, written to the run's three files.
TEST(FuelRunTest, AtTheMinimumTimeItWritesTheMinimumTimeTransfer) {
  const testing::TenNRev5Extremal e = TenNRev5();
  FuelRunOptions o = FromTenNRev5("tf_min");
  o.tf_ratio = 1.0;
  const FuelRunSummary summary = RunFuel(e.c, o);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  ASSERT_EQ(summary.families.size(), 1u);
  const FuelFamilyRun& run = summary.families.front();
  EXPECT_EQ(run.n_rev, 5);
  EXPECT_EQ(run.source, "10N N_rev 5");
  EXPECT_EQ(run.tf_min, e.tf);
  ASSERT_EQ(run.points.size(), 1u);
  const std::vector<std::string> files = {
      o.out + "/fuel.json", o.out + "/fuel_report.md", o.out + "/fuel.csv"};
  EXPECT_EQ(run.files, files);
  const std::string path = o.out + "/fuel.json";
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  EXPECT_NEAR(j.at("m_p").get<double>(), e.c.engine().MassFlow() * e.tf, 1e-13);
  EXPECT_EQ(j.at("source").get<std::string>(), "10N N_rev 5");
  EXPECT_TRUE(j.at("converged").get<bool>());
}

// At 1.1 tf_min from the file the command line started from when it wrote
// tests/data/10N_fuel.json (docs/10N/fuel): the same extremal, to the convergence tolerance of
// its end point (1e-8), and each stage's accepted points told to progress, one line each.
TEST(FuelRunTest, ItReachesTheCommittedTransferAndReportsEveryStep) {
  const testing::TenNRev5Extremal e = TenNRev5();
  FuelRunOptions o = FromTenNRev5("committed");
  o.extremal.reset();
  o.from = e.path;
  o.tf_ratio = 1.1;
  std::map<std::string, int> lines;  // per stage
  o.progress = [&lines](const std::string& line) {
    const std::string prefix = "N_rev 5: fuel ";
    ASSERT_EQ(line.rfind(prefix, 0), 0u) << line;
    ++lines[line.substr(prefix.size(), line.find(' ', prefix.size()) - prefix.size())];
  };
  const FuelRunSummary summary = RunFuel(e.c, o);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  const shooting::FuelSweepPoint& p = summary.families.front().points.back();
  const std::string committed = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_fuel.json";
  const json_io::Json j = json_io::Parse(ReadFile(committed), committed);
  constexpr double kEndPointTolerance = 1e-8;
  EXPECT_NEAR(
      1.0 - p.solution.reintegration.m_final, j.at("m_p").get<double>(), kEndPointTolerance);
  EXPECT_EQ(p.solution.reintegration.switches.size(), j.at("switches").size());
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(p.solution.lambda0[i],
                j.at("lambda0").at(i).get<double>(),
                kEndPointTolerance * p.solution.lambda0.norm());
  }
  // The continuations' points include their starts; Newton's points count its iterations, the
  // last one too when its line search failed, which accepted no step.
  std::map<std::string, int> points;
  for (const shooting::FuelStage& s : p.summary.stages) {
    points[s.name] += s.points - (s.termination.rfind("line search failed", 0) == 0);
  }
  EXPECT_EQ(lines, points);
}

}  // namespace
}  // namespace lt3b::validation
