// `lt3b sweep` end to end with the real executable: its bad inputs (one line, exit
// 2, nothing written), a local run of real verify tasks with --jobs 2, its rerun (nothing runs
// again) and `sweep collect`; a scan plan and a fuel plan of seconds, collected.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/format.h"
#include "sweep/collect.h"
#include "sweep/plan.h"
#include "tests/run_lt3b.h"

namespace {

namespace fs = std::filesystem;

using lt3b::testing::ExpectBadInput;
using lt3b::testing::Lt3bRun;
using lt3b::testing::ReadText;
using lt3b::testing::RunLt3b;

class SweepCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("lt3b_sweep_cli_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = (root_ / "out").string();
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string WritePlan(const std::string& text) {
    const std::string path = (root_ / "plan.toml").string();
    std::ofstream(path) << text;
    return path;
  }

  fs::path root_;
  std::string out_;
};

const std::string kHead = "command = \"verify\"\ncase = \"10N\"\n";

TEST_F(SweepCliTest, BadPlansWriteNothing) {
  std::string plan = WritePlan(kHead + "[axes]\nspeed = [1]\n");
  ExpectBadInput(
      "sweep " + plan + " --out " + out_,
      plan + ": axes.speed is not an axis (axes: thrust_n, seed, nrev, min_altitude_km)");
  plan = WritePlan(kHead + "[axes]\nseed = []\n");
  ExpectBadInput("sweep " + plan + " --out " + out_,
                 plan + ": axes.seed is empty: an axis needs at least one value");
  plan = WritePlan(kHead + "[axes]\nthrust_n = [10, 50.5]\n");
  ExpectBadInput("sweep " + plan + " --out " + out_,
                 plan + ": axes.thrust_n[1] must be a thrust in (0.5, 50] N, got 50.5");
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(SweepCliTest, BadSelectionsWriteNothing) {
  const std::string plan = WritePlan(kHead + "[axes]\nseed = [1, 2]\n");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --task 2",
                 "--task must be a task id in [0, 1] (the plan has 2 tasks), got 2");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --task -1",
                 "--task must be a task id in [0, 1] (the plan has 2 tasks), got -1");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --shard 3/2",
                 "--shard must be I/N with integers 0 <= I < N, got '3/2'");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --shard 1/0",
                 "--shard must be I/N with integers 0 <= I < N, got '1/0'");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --jobs 0",
                 "--jobs must be an integer >= 1, got 0");
  ExpectBadInput("sweep " + plan, "--out DIR is required to run a plan's tasks");
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(SweepCliTest, AnotherPlansDirectoryIsRefusedUnchanged) {
  const std::string plan = WritePlan(kHead + "[axes]\nseed = [1, 2]\n");
  fs::create_directories(out_ + "/tasks");
  const std::string other = R"({"kind": "sweep_plan", "hash": "0123456789abcdef"})";
  std::ofstream(out_ + "/plan.json") << other;
  const std::string hash = lt3b::sweep::LoadPlan(plan).hash;
  ExpectBadInput("sweep " + plan + " --out " + out_,
                 "--out: " + out_ + " holds the tasks of another plan (its plan.json has hash " +
                     "0123456789abcdef, " + plan + " is " + hash + ")");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --list",
                 "--out: " + out_ + " holds the tasks of another plan (its plan.json has hash " +
                     "0123456789abcdef, " + plan + " is " + hash + ")");
  EXPECT_EQ(ReadText(out_ + "/plan.json"), other);
  EXPECT_TRUE(fs::is_empty(out_ + "/tasks"));
}

TEST_F(SweepCliTest, ThrustOutsideTheRangeIsBadInput) {
  ExpectBadInput("verify --case 10N --thrust-n 60 --out " + out_,
                 "--thrust-n must be a thrust in (0.5, 50] N, got 60");
  ExpectBadInput("approx --case 10N --thrust-n 0.5",
                 "--thrust-n must be a thrust in (0.5, 50] N, got 0.5");
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(SweepCliTest, ListPrintsOneLinePerTaskWithStableIds) {
  const std::string plan = WritePlan(kHead + "[axes]\nthrust_n = [5, 20]\nseed = [3, 4]\n");
  const Lt3bRun run = RunLt3b("sweep " + plan + " --list");
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_EQ(run.stdout_text,
            "0  thrust_n=5 seed=3  lt3b verify --case 10N --thrust-n 5 --seed 3\n"
            "1  thrust_n=5 seed=4  lt3b verify --case 10N --thrust-n 5 --seed 4\n"
            "2  thrust_n=20 seed=3  lt3b verify --case 10N --thrust-n 20 --seed 3\n"
            "3  thrust_n=20 seed=4  lt3b verify --case 10N --thrust-n 20 --seed 4\n");
}

TEST_F(SweepCliTest, LocalRunRerunAndCollect) {
  // Two real verify tasks from the stored 10 N approximate solution (shooting only, ~1 s each).
  const std::string plan =
      WritePlan(kHead + "[axes]\nseed = [1, 2]\n[options]\nno_plots = true\n" +
                "from = \"" LT3B_SOURCE_DIR "/tests/data/10N_seed1_approx.json\"\n");
  const Lt3bRun first = RunLt3b("sweep " + plan + " --out " + out_ + " --jobs 2");
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  EXPECT_NE(first.stderr_text.find("sweep: task 0: == approximate solution =="), std::string::npos)
      << first.stderr_text;
  EXPECT_NE(first.stderr_text.find("sweep: done 2, running 0, failed 0, left 0"),
            std::string::npos);
  for (const char* id : {"0", "1"}) {
    EXPECT_EQ(ReadText(out_ + "/tasks/" + id + "/status"), "done\n");
    EXPECT_TRUE(fs::exists(out_ + "/tasks/" + id + "/indirect.json"));
  }
  const auto status_time = fs::last_write_time(out_ + "/tasks/0/status");

  const Lt3bRun again = RunLt3b("sweep " + plan + " --out " + out_);
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(again.stdout_text.find("0 done now, 0 failed now, 2 complete before"),
            std::string::npos)
      << again.stdout_text;
  EXPECT_EQ(fs::last_write_time(out_ + "/tasks/0/status"), status_time);

  const Lt3bRun collect = RunLt3b("sweep collect " + out_ + " --no-plots");
  ASSERT_EQ(collect.exit_code, 0) << collect.stderr_text;
  const std::string csv = ReadText(out_ + "/sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  // The extremal the stored solution leads to, as the task's own indirect.json holds it.
  const double tf = nlohmann::json::parse(ReadText(out_ + "/tasks/1/indirect.json"))["tf"];
  EXPECT_NE(csv.find(lt3b::Format(",%.17g,5,", tf)), std::string::npos) << csv;
  EXPECT_NE(ReadText(out_ + "/sweep.md").find("2 tasks: 2 done, 0 failed, 0 missing"),
            std::string::npos);
}

// A scan plan through the real lt3b: one count of the short-swarm case at Fourier orders 2,3,
// the cheapest guide (~4 s of CPU; seeds 1 to 4 all end at the costate estimate, so the scan
// reaches no family and exits 1). Whatever the scan finds, the row must say what its scan.json
// says: its counts, its families, and its fastest feasible family when it has one.
TEST_F(SweepCliTest, ScanPlanIsCollectedFromItsScanJson) {
  const std::string plan = WritePlan(
      "command = \"scan\"\ncase = \"" LT3B_SOURCE_DIR
      "/tests/data/sweep_small.toml\"\n"
      "[axes]\nnrev = [5]\n[options]\norder = \"2,3\"\nmax_iterations = 30\nno_rotation = true\n"
      "quiet = true\nthreads = 1\n");
  const Lt3bRun run = RunLt3b("sweep " + plan + " --out " + out_);
  // 1: the task failed (no feasible family), which is complete all the same.
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.stderr_text;
  const nlohmann::json scan = nlohmann::json::parse(ReadText(out_ + "/tasks/0/scan.json"));
  ASSERT_EQ(RunLt3b("sweep collect " + out_ + " --no-plots").exit_code, 0);
  EXPECT_TRUE(fs::exists(out_ + "/sweep.csv"));
  const lt3b::sweep::Collection c = lt3b::sweep::Collect(out_);
  ASSERT_EQ(c.rows.size(), 1u);
  const lt3b::sweep::Row& row = c.rows[0];
  EXPECT_EQ(*row.counts, static_cast<int>(scan["rows"].size()));
  int converged = 0;
  for (const nlohmann::json& family : scan["families"]) converged += family["converged"] == true;
  EXPECT_EQ(*row.families, converged);
  // scan's own verdict: it exits 0 exactly when it has a fastest feasible family.
  const nlohmann::json& fastest = scan["fastest_feasible_n_rev"];
  EXPECT_EQ(row.status == lt3b::sweep::TaskStatus::kDone, !fastest.is_null());
  EXPECT_EQ(row.feasible, !fastest.is_null());
  if (fastest.is_null()) {
    EXPECT_FALSE(row.tf.has_value());
    EXPECT_NE(row.reason.find("none feasible"), std::string::npos) << row.reason;
  } else {
    EXPECT_EQ(*row.n_rev, fastest.get<int>());
  }
}

// A fuel plan from the stored 10 N N_rev 5 extremal at tf = tf_min (0.05 s of homotopy): there the
// only transfer is the minimum-time one (shooting/README.md, "Minimum fuel"), thrust on
// throughout, so no switches and m_p = (tmax / c) tf_min.
TEST_F(SweepCliTest, FuelPlanIsCollectedFromItsFuelJson) {
  const std::string from = LT3B_SOURCE_DIR "/tests/data/10N_verify_indirect_unconstrained.json";
  const std::string plan = WritePlan("command = \"fuel\"\ncase = \"10N\"\n[options]\nfrom = \"" +
                                     from + "\"\ntf_ratio = 1.0\nno_plots = true\n");
  const Lt3bRun run = RunLt3b("sweep " + plan + " --out " + out_);
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(RunLt3b("sweep collect " + out_ + " --no-plots").exit_code, 0);
  const lt3b::sweep::Collection c = lt3b::sweep::Collect(out_);
  ASSERT_EQ(c.rows.size(), 1u);
  const lt3b::sweep::Row& row = c.rows[0];
  const nlohmann::json extremal = nlohmann::json::parse(ReadText(from));
  const double tf_min = extremal["tf"];
  EXPECT_EQ(row.status, lt3b::sweep::TaskStatus::kDone);
  EXPECT_TRUE(*row.converged);
  EXPECT_EQ(*row.tf, tf_min);
  EXPECT_EQ(*row.tf_ratio, 1.0);
  EXPECT_EQ(*row.switches, 0);
  // RKF78 integrates the mass, linear in t at full thrust, to round-off over 1.6 TU.
  constexpr double kLinearMassTolerance = 1e-12;
  EXPECT_NEAR(
      *row.m_p, lt3b::cr3bp::BuiltinCase("10N").engine().MassFlow() * tf_min, kLinearMassTolerance);
  // This family without the bound passes below the Earth's surface (docs/10N/report.md), and the
  // fuel problem has no bound: not feasible.
  // Two re-integrations of one path at 1e-13 and 1e-14 locate its perigee to ~1e-9 km; 1e-6 km
  // is the touch tolerance of the altitude bound (ShootingSolver::Options).
  constexpr double kSamePerigeeKm = 1e-6;
  EXPECT_NEAR(*row.min_altitude_earth_km,
              extremal["min_altitude_km"]["earth"].get<double>(),
              kSamePerigeeKm);
  EXPECT_LT(*row.min_altitude_earth_km, 0.0);
  EXPECT_FALSE(row.feasible);
}

}  // namespace
