// The sweep's task runner (sweep/runner.h) and collection (sweep/collect.h) on a stand-in for
// lt3b: a shell script whose behaviour the task's --seed chooses (done, a numerical failure, a
// long run to interrupt, a kill from outside, a crash), so that every path of the runner is
// exercised in milliseconds. tests/sweep_cli_test.cc runs the real lt3b.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "sweep/collect.h"
#include "sweep/plan.h"
#include "sweep/runner.h"
#include "validation/compare.h"
#include "validation/report_io.h"

namespace lt3b::sweep {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class SweepRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("lt3b_sweep_runner_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dir_ = (root_ / "out").string();
    counter_ = root_ / "invocations";
    // seed 1: done; 2: a numerical failure; 3: a long run; 4: killed from outside; 5: a crash;
    // 6: verify's failure without an extremal, its report the test's no_extremal.json.
    // --thrust-n T copies tests/data/sweep_outputs/<T>N/report.json (docs/<T>N's, as verify
    // wrote it), or for a scan <T>N/scan.json to the --out file, for fuel <T>N/fuel/fuel.json.
    script_ = (root_ / "fake_lt3b").string();
    std::ofstream(script_)
        << "#!/bin/sh\n"
           "command=$1; out=; seed=; thrust=\n"
           "while [ $# -gt 0 ]; do\n"
           "  case \"$1\" in --out) out=$2; shift;; --seed) seed=$2; shift;;\n"
           "  --thrust-n) thrust=$2; shift;; esac; shift\n"
           "done\n"
           "echo \"$seed\" >> '" +
               counter_.string() +
               "'\n"
               "echo '== stage one =='\n"
               "docs='" LT3B_SOURCE_DIR
               "/tests/data/sweep_outputs/'\"$thrust\"N\n"
               "case $command in\n"
               "  scan) cp \"$docs/scan.json\" \"$out\"; exit 0;;\n"
               "  fuel) cp \"$docs/fuel/fuel.json\" \"$out/\"; exit 0;;\n"
               "esac\n"
               "[ -n \"$thrust\" ] && cp \"$docs/report.json\" \"$out/\"\n"
               "case $seed in\n"
               "  1) echo result > \"$out/result.txt\"; exit 0;;\n"
               "  2) echo 'lt3b: error: no convergence' >&2; exit 1;;\n"
               "  3) exec sleep 30;;\n"
               "  4) kill -9 $$;;\n"
               "  5) kill -SEGV $$;;\n"
               "  6) cp '" +
               (root_ / "no_extremal.json").string() +
               "' \"$out/report.json\"\n"
               "     echo 'indirect (ours): NOT converged, no extremal: invalid guess'\n"
               "     exit 1;;\n"
               "esac\n";
    fs::permissions(script_, fs::perms::owner_all);
  }
  void TearDown() override { fs::remove_all(root_); }

  Plan MakePlan(const std::string& axes, const std::string& command = "verify") {
    return ParsePlan(
        "command = \"" + command + "\"\ncase = \"10N\"\n[axes]\n" + axes, "plan.toml", ".");
  }
  RunSummary Run(const Plan& plan, bool retry_failed = false) {
    const std::vector<Task> tasks = Tasks(plan);
    std::vector<int> ids;
    for (const Task& t : tasks) ids.push_back(t.id);
    PrepareOutDir(plan, tasks, dir_);
    RunOptions options;
    options.executable = script_;
    options.jobs = 2;
    options.retry_failed = retry_failed;
    options.progress = nullptr;
    return RunTasks(plan, tasks, ids, dir_, options);
  }
  std::string Invocations() { return ReadText(counter_); }
  int Temporaries() {
    int n = 0;
    for (const auto& e : fs::directory_iterator(fs::path(dir_) / "tasks")) {
      n += e.path().filename().string()[0] == '.';
    }
    return n;
  }

  fs::path root_;
  std::string dir_;
  fs::path counter_;
  std::string script_;
};

TEST_F(SweepRunnerTest, DoneAndFailedAreCompleteAndSkippedOnRerun) {
  const Plan plan = MakePlan("seed = [1, 2]\n");
  const RunSummary first = Run(plan);
  EXPECT_EQ(first.done, 1);
  EXPECT_EQ(first.failed, 1);
  EXPECT_EQ(ReadText(fs::path(dir_) / "tasks/0/status"), "done\n");
  EXPECT_EQ(ReadText(fs::path(dir_) / "tasks/0/result.txt"), "result\n");
  EXPECT_NE(ReadText(fs::path(dir_) / "tasks/0/log").find("== stage one =="), std::string::npos);
  EXPECT_EQ(ReadText(fs::path(dir_) / "tasks/1/status"),
            "failed: a numerical failure: lt3b: error: no convergence\n");
  const nlohmann::json record =
      nlohmann::json::parse(ReadText(fs::path(dir_) / "tasks/1/task.json"));
  EXPECT_EQ(record["exit_code"], 1);
  EXPECT_EQ(record["axes"]["seed"], "2");
  EXPECT_EQ(Temporaries(), 0);

  const RunSummary again = Run(plan);
  EXPECT_EQ(again.skipped, 2);
  EXPECT_EQ(again.done + again.failed, 0);
  EXPECT_EQ(Invocations().size(), 4u);  // "1\n2\n" in either order: nothing ran again

  const RunSummary retry = Run(plan, /*retry_failed=*/true);
  EXPECT_EQ(retry.skipped, 1);
  EXPECT_EQ(retry.failed, 1);
  EXPECT_EQ(Invocations().size(), 6u);  // the failed one only
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(SweepRunnerTest, KilledFromOutsideIsLeftMissingACrashFails) {
  const Plan plan = MakePlan("seed = [4, 5]\n");
  const RunSummary s = Run(plan);
  EXPECT_EQ(s.done, 0);
  EXPECT_EQ(s.failed, 1);
  EXPECT_FALSE(fs::exists(fs::path(dir_) / "tasks/0"));
  EXPECT_EQ(ReadTaskState(dir_, 0).status, TaskStatus::kMissing);
  EXPECT_EQ(ReadTaskState(dir_, 1).status, TaskStatus::kFailed);
  EXPECT_EQ(ReadTaskState(dir_, 1).reason, "killed by signal 11 (Segmentation fault)");
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(SweepRunnerTest, SigtermStopsTheRunAndLeavesTheTaskToRunAgain) {
  const Plan plan = MakePlan("seed = [3]\n");
  // SIGTERM to this process once the task's temporary exists: RunTasks's handler is installed
  // before any task starts and removed after the last ends, so the signal cannot reach gtest.
  std::thread killer([this] {
    for (int i = 0; i < 500; ++i) {
      if (fs::exists(counter_)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(::getpid(), SIGTERM);
  });
  const auto start = std::chrono::steady_clock::now();
  const RunSummary s = Run(plan);
  killer.join();
  EXPECT_EQ(s.interrupted_by, SIGTERM);
  // The sleep of 30 s was stopped, not waited for.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_EQ(ReadTaskState(dir_, 0).status, TaskStatus::kMissing);
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(SweepRunnerTest, StaleTemporaryOfAKilledRunnerIsReplaced) {
  const Plan plan = MakePlan("seed = [1]\n");
  PrepareOutDir(plan, Tasks(plan), dir_);
  // What a runner killed with SIGKILL leaves: a temporary named for a process that is gone.
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const fs::path stale = fs::path(dir_) / "tasks" / (".0.tmp." + std::string(host) + ".999999999");
  fs::create_directories(stale);
  std::ofstream(stale / "log") << "half\n";
  EXPECT_EQ(ReadTaskState(dir_, 0).status, TaskStatus::kMissing);
  EXPECT_EQ(Run(plan).done, 1);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(Temporaries(), 0);
}

// The source of a repair (runner.h, RepairTasks): the nearest solved level in |ln T| of the
// same family (the other axes equal), its unconstrained file where it has one, a repaired level
// as well as a done one, and none where the family has no solved level. Task ids: thrust
// slowest, seed fastest, so (5 N, 1) 0, (5 N, 2) 1, (7 N, 1) 2, (7 N, 2) 3, (10 N, 1) 4, (10 N, 2)
// 5; ln(7 / 5) = 0.336 < ln(10 / 7) = 0.357.
TEST_F(SweepRunnerTest, ARepairStartsFromTheNearestSolvedLevelOfItsFamily) {
  const Plan plan = MakePlan("thrust_n = [5, 7, 10]\nseed = [1, 2]\n");
  const std::vector<Task> tasks = Tasks(plan);
  PrepareOutDir(plan, tasks, dir_);
  auto complete = [this](const char* area, int id, const char* status, const char* file) {
    const fs::path d = fs::path(dir_) / area / std::to_string(id);
    fs::create_directories(d);
    std::ofstream(d / "status") << status << "\n";
    if (file != nullptr) std::ofstream(d / file) << "{}\n";
  };
  complete("tasks", 0, "done", "indirect.json");
  complete("tasks", 2, "failed: a numerical failure", nullptr);
  complete("tasks", 4, "done", "indirect_unconstrained.json");
  complete("tasks", 3, "failed: a numerical failure", nullptr);
  std::optional<RepairSource> source = NearestSolvedLevel(tasks, dir_, 2);
  ASSERT_TRUE(source.has_value());
  EXPECT_EQ(source->task, 0);
  EXPECT_EQ(source->thrust_n, 5.0);
  EXPECT_FALSE(source->repaired);
  EXPECT_EQ(fs::path(source->file).filename(), "indirect.json");
  // 5 N's seed 2 is not solved and 10 N's seed 2 never ran: seed 2's 7 N has no source.
  EXPECT_FALSE(NearestSolvedLevel(tasks, dir_, 3).has_value());
  // Without 5 N, 10 N's unconstrained file.
  fs::remove_all(fs::path(dir_) / "tasks" / "0");
  source = NearestSolvedLevel(tasks, dir_, 2);
  ASSERT_TRUE(source.has_value());
  EXPECT_EQ(source->task, 4);
  EXPECT_EQ(fs::path(source->file).filename(), "indirect_unconstrained.json");
  // A failed task whose repair is done is a solved level: 7 N is the source of 5 N.
  complete("tasks", 0, "failed: a numerical failure", nullptr);
  complete("repairs", 2, "done", "indirect.json");
  source = NearestSolvedLevel(tasks, dir_, 0);
  ASSERT_TRUE(source.has_value());
  EXPECT_EQ(source->task, 2);
  EXPECT_TRUE(source->repaired);
  EXPECT_EQ(ReadRepairState(dir_, 2).status, TaskStatus::kDone);
}

TEST_F(SweepRunnerTest, AnotherPlansDirectoryIsRefusedUnchanged) {
  const Plan plan = MakePlan("seed = [1]\n");
  Run(plan);
  const std::string before = ReadText(fs::path(dir_) / "plan.json");
  const Plan other = MakePlan("seed = [1, 2]\n");
  try {
    CheckOutDir(other, dir_, "--out");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--out: " + dir_ + " holds the tasks of another plan (its plan.json has hash " +
                  plan.hash + ", plan.toml is " + other.hash + ")");
  }
  EXPECT_EQ(ReadText(fs::path(dir_) / "plan.json"), before);
  EXPECT_NO_THROW(CheckOutDir(plan, dir_, "--out"));
}

TEST_F(SweepRunnerTest, CollectTabulatesTheReportsAndTheFailures) {
  // Task 0: 5 N done, 1: 5 N failed, 2: 10 N done, 3: 10 N failed.
  const Plan plan = MakePlan("thrust_n = [5, 10]\nseed = [1, 2]\n");
  Run(plan);
  const Collection c = Collect(dir_);
  ASSERT_EQ(c.rows.size(), 4u);
  // The figures as the committed reports hold them, read here without validation/report_io.
  const nlohmann::json five =
      nlohmann::json::parse(ReadText(LT3B_SOURCE_DIR "/tests/data/sweep_outputs/5N/report.json"));
  const nlohmann::json ten =
      nlohmann::json::parse(ReadText(LT3B_SOURCE_DIR "/tests/data/sweep_outputs/10N/report.json"));
  EXPECT_EQ(c.rows[0].status, TaskStatus::kDone);
  EXPECT_EQ(*c.rows[0].tf, five["indirect"]["tf"].get<double>());
  EXPECT_EQ(*c.rows[0].approx_tf, five["approx"]["tf"].get<double>());
  EXPECT_EQ(*c.rows[2].tf, ten["indirect"]["tf"].get<double>());
  EXPECT_EQ(*c.rows[2].n_rev, ten["indirect"]["n_rev"].get<int>());
  // 5 N's extremal keeps 400 km; 10 N's touches the case's 200 km bound (docs/10N/report.md;
  // its unconstrained extremal passes 30 km below the surface).
  EXPECT_TRUE(c.rows[0].feasible);
  EXPECT_TRUE(c.rows[2].feasible);
  EXPECT_EQ(c.rows[1].status, TaskStatus::kFailed);
  EXPECT_EQ(c.rows[1].reason, "a numerical failure: lt3b: error: no convergence");

  // docs/10N's extremal touches the bound once (docs/10N/report.md); its family without the
  // bound is docs/10N/indirect_unconstrained.json's.
  EXPECT_EQ(*c.rows[2].touches, static_cast<int>(ten["indirect"]["touches"].size()));
  EXPECT_EQ(*c.rows[2].unconstrained_tf, ten["indirect_unconstrained"]["tf"].get<double>());
  EXPECT_FALSE(c.rows[0].unconstrained_tf.has_value());

  const std::string csv = ToCsv(c);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,thrust_n,seed,case,status,approx_tf,approx_n_rev,approx_m_p,tf,n_rev,m_p,"
            "min_altitude_earth_km,touches,route,source_task,unconstrained_tf,"
            "unconstrained_min_altitude_earth_km,"
            "converged,feasible,wall_s,reason");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string md = ToMarkdown(c);
  EXPECT_NE(md.find("4 tasks: 2 done, 2 failed, 0 missing"), std::string::npos);
  EXPECT_NE(md.find("- task 1 (5N): failed: a numerical failure"), std::string::npos);
  // The only feasible level is 5 N's, with its N_rev 8 extremal (docs/5N/report.md).
  EXPECT_NE(md.find("| 5 | 2.88379674 | 8 |"), std::string::npos) << md;

  const validation::PlotResult plots = PlotTrades(c);
  if (plots.gnuplot_found) {
    EXPECT_TRUE(fs::exists(fs::path(dir_) / "trade_tf.png")) << plots.message;
    EXPECT_TRUE(fs::exists(fs::path(dir_) / "trade_propellant.svg")) << plots.message;
    EXPECT_TRUE(fs::exists(fs::path(dir_) / "trade_fastest.png")) << plots.message;
  }
}

// A verify task whose costate estimate failed: its report has no extremal, and collect lists it
// with the report's reason (it used to refuse the report, whose indirect.tf was 0).
TEST_F(SweepRunnerTest, CollectListsATaskWithoutAnExtremalWithItsReason) {
  validation::Report report =
      validation::Compare(cr3bp::BuiltinCase("10N"), approx::ApproxSolution{}, std::nullopt);
  report.approx->tf = 2.222003;
  report.approx->n_rev = 6;
  report.no_extremal = validation::NoExtremal{
      shooting::ShootingStatus::kInvalidGuess, "costate estimate failed", 0.1};
  WriteFileAtomically((root_ / "no_extremal.json").string(),
                      json_io::Dump(validation::ToJson(report)));
  Run(MakePlan("seed = [6]\n"));
  const Collection c = Collect(dir_);
  ASSERT_EQ(c.rows.size(), 1u);
  const Row& row = c.rows[0];
  EXPECT_EQ(row.status, TaskStatus::kFailed);
  EXPECT_EQ(row.reason,
            "a numerical failure: indirect (ours): NOT converged, no extremal: invalid guess "
            "(no extremal: invalid guess)");
  EXPECT_EQ(*row.approx_tf, report.approx->tf);
  EXPECT_EQ(*row.approx_n_rev, 6);
  EXPECT_FALSE(*row.converged);
  EXPECT_FALSE(row.tf.has_value());
  EXPECT_FALSE(row.feasible);
  EXPECT_NE(ToMarkdown(c).find("- task 0 (10N): failed: a numerical failure"), std::string::npos);
}

// A scan task is one row: the fastest feasible family of its scan.json, the committed 10 N scan
// here (docs/10N/scan.md: N_rev 4, reached from the N_rev 3 guide, the only family above 200 km).
TEST_F(SweepRunnerTest, CollectReadsAScanAsItsFastestFeasibleFamily) {
  Run(MakePlan("thrust_n = [10]\nnrev = [\"3..8\"]\n", "scan"));
  const Collection c = Collect(dir_);
  ASSERT_EQ(c.rows.size(), 1u);
  const nlohmann::json scan =
      nlohmann::json::parse(ReadText(LT3B_SOURCE_DIR "/tests/data/sweep_outputs/10N/scan.json"));
  // The scan's own verdict, against which collect's reading (by CheckAltitudes) is checked.
  const int fastest = scan["fastest_feasible_n_rev"];
  const Row& row = c.rows[0];
  EXPECT_EQ(row.status, TaskStatus::kDone);
  ASSERT_TRUE(row.n_rev.has_value());
  EXPECT_EQ(*row.n_rev, fastest);
  for (const nlohmann::json& family : scan["families"]) {
    if (family["n_rev"] != fastest) continue;
    EXPECT_EQ(*row.tf, family["tf"].get<double>());
    EXPECT_EQ(*row.m_p, family["m_p"].get<double>());
    EXPECT_EQ(*row.min_altitude_earth_km, family["min_altitude_km"].get<double>());
  }
  EXPECT_EQ(*row.approx_tf, scan["rows"][0]["approx_tf"].get<double>());
  EXPECT_EQ(*row.approx_n_rev, 3);
  EXPECT_EQ(*row.families, static_cast<int>(scan["families"].size()));
  EXPECT_EQ(*row.counts, 6);  // 3..8
  EXPECT_TRUE(row.feasible);
  const std::string csv = ToCsv(c);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,thrust_n,nrev,case,status,families,counts,approx_tf,approx_n_rev,approx_m_p,tf,"
            "n_rev,m_p,min_altitude_earth_km,converged,feasible,wall_s,reason");
}

// Fields scan.json may gain (the lead's move of the scan into the library) do not disturb it,
// and a field it needs, missing, is named.
TEST_F(SweepRunnerTest, CollectToleratesAddedScanFieldsAndNamesMissingOnes) {
  Run(MakePlan("thrust_n = [10]\nnrev = [\"3..8\"]\n", "scan"));
  const fs::path file = fs::path(dir_) / "tasks/0/scan.json";
  nlohmann::json scan = nlohmann::json::parse(ReadText(file));
  scan["schema"] = 2;
  scan["families"][0]["touches"] = nlohmann::json::array();
  scan["rows"][0]["wall_s"] = 12.5;
  std::ofstream(file) << scan.dump();
  EXPECT_EQ(*Collect(dir_).rows[0].n_rev, 4);
  scan["families"][0].erase("tf");
  std::ofstream(file) << scan.dump();
  try {
    Collect(dir_);
    ADD_FAILURE() << "accepted a family without tf";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": families[0].tf is missing");
  }
}

// A fuel task's row from its fuel.json: the committed 10 N N_rev 5 solution at 1.1 tf_min.
TEST_F(SweepRunnerTest, CollectReadsAFuelSolution) {
  Run(MakePlan("thrust_n = [10]\n", "fuel"));
  const Collection c = Collect(dir_);
  ASSERT_EQ(c.rows.size(), 1u);
  const nlohmann::json fuel = nlohmann::json::parse(
      ReadText(LT3B_SOURCE_DIR "/tests/data/sweep_outputs/10N/fuel/fuel.json"));
  const Row& row = c.rows[0];
  EXPECT_EQ(*row.tf, fuel["tf"].get<double>());
  EXPECT_EQ(*row.m_p, fuel["m_p"].get<double>());
  EXPECT_EQ(*row.tf_ratio, fuel["tf_ratio"].get<double>());
  EXPECT_EQ(*row.switches, static_cast<int>(fuel["switches"].size()));
  EXPECT_EQ(*row.min_time_m_p, fuel["min_time_m_p"].get<double>());
  EXPECT_TRUE(*row.converged);
  EXPECT_TRUE(row.feasible);
  // shooting/README.md: minimum fuel at 1.1 tf_min saves propellant against minimum time.
  EXPECT_LT(*row.m_p, *row.min_time_m_p);
  const std::string csv = ToCsv(c);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,thrust_n,case,status,tf_ratio,tf,n_rev,m_p,min_time_m_p,switches,"
            "min_altitude_earth_km,converged,feasible,wall_s,reason");
}

}  // namespace
}  // namespace lt3b::sweep
