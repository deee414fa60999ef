// `lt3b sweep` end to end with the real executable: its bad inputs (one line, exit
// 2, nothing written), a local run of real verify tasks with --jobs 2, its rerun (nothing runs
// again) and `sweep collect`; a scan plan and a fuel plan of seconds, collected.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/format.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "sweep/collect.h"
#include "sweep/plan.h"
#include "tests/run_lt3b.h"
#include "tests/test_util.h"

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
  // A guide that produced no extremal names no indirect file and leaves none (its tf and
  // costates would be zeros that scripts/check_indirect.py cannot integrate).
  for (const nlohmann::json& guide : scan["rows"]) {
    const std::string stem =
        out_ + "/tasks/0/scan_n" + std::to_string(guide["n_rev"].get<int>()) + "_indirect.json";
    if (guide["tf"].is_null()) {
      EXPECT_EQ(guide["file"], "") << guide.dump();
      EXPECT_FALSE(fs::exists(stem)) << stem;
    } else {
      EXPECT_TRUE(fs::exists(out_ + "/tasks/0/" + guide["file"].get<std::string>()));
    }
  }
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

// The short-swarm case at seed 3 (tests/data/sweep_small.toml, the options of the Slurm test):
// at 9.5 N the costate estimate's extremal hits a primary, so the direct route fails; at 9 N it
// converges (N_rev 6). --repair carries 9 N's family to 9.5 N by continuation in thrust. The
// repaired extremal is checked apart from the route: lt3b's reader re-integrates it at 9.5 N,
// its count is the source's, and its tf without the bound is the source's plus the integral of
// dtf/dT over the path (the trapezoid, tests/test_util.h), the slopes coming from the curve's
// tangents, not from its tf. A rerun repairs nothing again; collect lists the level repaired.
TEST_F(SweepCliTest, AFailedLevelIsReachedByContinuationFromItsSolvedNeighbour) {
  const std::string plan =
      WritePlan("command = \"verify\"\ncase = \"" LT3B_SOURCE_DIR
                "/tests/data/sweep_small.toml\"\n"
                "[axes]\nthrust_n = [9, 9.5]\nseed = [3]\n[options]\nno_polish = true\n"
                "max_iterations = 30\nno_plots = true\nthreads = 1\n");
  const Lt3bRun run = RunLt3b("sweep " + plan + " --out " + out_ + " --jobs 2");
  ASSERT_EQ(run.exit_code, 1) << run.stderr_text;  // the 9.5 N task failed
  ASSERT_EQ(ReadText(out_ + "/tasks/0/status"), "done\n");
  ASSERT_EQ(ReadText(out_ + "/tasks/1/status").rfind("failed: ", 0), 0u);

  const Lt3bRun repair = RunLt3b("sweep " + plan + " --out " + out_ + " --repair");
  ASSERT_EQ(repair.exit_code, 0) << repair.stdout_text << repair.stderr_text;
  EXPECT_NE(repair.stderr_text.find("sweep: task 1 (thrust_n=9.5 seed=3) failed: continuation in "
                                    "thrust from task 0 (9 N)"),
            std::string::npos)
      << repair.stderr_text;
  const std::string dir = out_ + "/repairs/1/";
  EXPECT_EQ(ReadText(dir + "status"), "done\n");
  const nlohmann::json record = nlohmann::json::parse(ReadText(dir + "task.json"));
  EXPECT_EQ(record["kind"], "sweep_repair");
  EXPECT_EQ(record["source"]["task"], 0);
  EXPECT_EQ(record["source"]["thrust_n"], 9.0);

  const lt3b::cr3bp::Case small =
      lt3b::cr3bp::LoadCase(LT3B_SOURCE_DIR "/tests/data/sweep_small.toml");
  const lt3b::cr3bp::Case at = lt3b::cr3bp::CaseAtThrust(small, 9.5, "thrust");
  const std::string file = dir + "indirect.json";
  const lt3b::shooting::RecordedExtremal e = lt3b::shooting::IndirectSolutionFromJson(
      lt3b::json_io::Parse(ReadText(file), file), at, file);
  EXPECT_TRUE(e.IsConverged() && e.solution.converged);
  const nlohmann::json source = nlohmann::json::parse(ReadText(out_ + "/tasks/0/indirect.json"));
  EXPECT_EQ(e.solution.reintegration.n_rev, source["n_rev"].get<int>());
  // The bound is active at both levels here (one touch each): the path is the unconstrained
  // family's, from 9 N's unconstrained file to 9.5 N's.
  const nlohmann::json repaired = nlohmann::json::parse(ReadText(file));
  const std::string method = repaired.at("method");
  EXPECT_EQ(method.rfind("thrust continuation from 9 N", 0), 0u) << method;
  const nlohmann::json& path = repaired.at("thrust_continuation").at("path");
  ASSERT_GE(path.size(), 3u);
  std::vector<double> thrust, slope;
  for (const nlohmann::json& point : path) {
    thrust.push_back(point.at("thrust_n").get<double>());
    slope.push_back(point.at("dtf_dthrust").get<double>());
  }
  EXPECT_DOUBLE_EQ(thrust.front(), 9.0);
  EXPECT_NEAR(thrust.back(), 9.5, 1e-12);
  const double tf_9 =
      nlohmann::json::parse(ReadText(out_ + "/tasks/0/indirect_unconstrained.json"))["tf"];
  const double tf_95 = nlohmann::json::parse(ReadText(dir + "indirect_unconstrained.json"))["tf"];
  // Beside the trapezoid's error: the path's ends are the start corrected onto the curve and the
  // curve's last point, each within 1e-8 TU of the files' extremals (the bound
  // tests/follow_cli_test.cc holds the final solve's move to).
  const lt3b::testing::Trapezoid trapezoid = lt3b::testing::TrapezoidOfSlope(thrust, slope);
  EXPECT_NEAR(tf_95 - tf_9, trapezoid.integral, trapezoid.error_bound + 2e-8);
  EXPECT_LT(tf_95, tf_9);  // more thrust, a shorter transfer

  const Lt3bRun again = RunLt3b("sweep " + plan + " --out " + out_ + " --repair");
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(again.stdout_text.find("repairs: 0 done now, 0 failed now, 1 complete before"),
            std::string::npos)
      << again.stdout_text;

  ASSERT_EQ(RunLt3b("sweep collect " + out_ + " --no-plots").exit_code, 0);
  const lt3b::sweep::Collection c = lt3b::sweep::Collect(out_);
  ASSERT_EQ(c.rows.size(), 2u);
  const lt3b::sweep::Row& row = c.rows[1];
  EXPECT_TRUE(row.repaired);
  EXPECT_EQ(*row.source_task, 0);
  EXPECT_EQ(*row.tf, e.solution.tf);
  EXPECT_TRUE(row.feasible);
  EXPECT_EQ(row.route->rfind("thrust continuation from 9 N", 0), 0u);
  const std::string csv = ReadText(out_ + "/sweep.csv");
  EXPECT_NE(csv.find("\n1,9.5,3,9.5N,repaired,"), std::string::npos) << csv;
  EXPECT_NE(ReadText(out_ + "/sweep.md")
                .find("2 tasks: 1 done, 1 failed (1 of them reached by "
                      "continuation in thrust), 0 missing"),
            std::string::npos);
}

TEST_F(SweepCliTest, RepairIsForAWholeVerifyPlan) {
  std::string plan = WritePlan(kHead + "[axes]\nthrust_n = [9, 10]\n");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --repair --task 0",
                 "--repair runs over the whole plan (each repair may start from another's "
                 "level): not with --task or --shard");
  plan = WritePlan("command = \"scan\"\ncase = \"10N\"\n[axes]\nthrust_n = [9, 10]\n");
  ExpectBadInput("sweep " + plan + " --out " + out_ + " --repair",
                 "--repair: only a verify plan's failed levels are reached by continuation in "
                 "thrust; " +
                     plan + " runs scan");
  EXPECT_FALSE(fs::exists(out_));
}

}  // namespace
