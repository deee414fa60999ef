// lt3b sweep: a plan's tasks (sweep/plan.h) run one, a shard or all of them, resumably
// (sweep/runner.h), and `lt3b sweep collect DIR`, their table and trade plots (sweep/collect.h).
// scripts/slurm/ runs the same commands as a Slurm job array.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "sweep/collect.h"
#include "sweep/plan.h"
#include "sweep/runner.h"

namespace lt3b::app {
namespace {

// "I/N" with 0 <= I < N.
std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto integer = [](const std::string& part, long* value) {
    if (part.empty() || part.size() > 9 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *value = std::strtol(part.c_str(), nullptr, 10);
    return true;
  };
  long index = 0, count = 0;
  if (slash == std::string::npos || !integer(text.substr(0, slash), &index) ||
      !integer(text.substr(slash + 1), &count) || count < 1 || index >= count) {
    throw InputError("--shard must be I/N with integers 0 <= I < N, got '" + text + "'");
  }
  return {static_cast<int>(index), static_cast<int>(count)};
}

}  // namespace

Action AddSweepCommand(CLI::App& app) {
  struct Flags {
    std::string plan;
    std::string out;
    bool list = false;
    std::optional<int> task;
    std::string shard;
    int jobs = 1;
    bool retry_failed = false;
    bool repair = false;
    std::optional<int> threads;
    std::string collect_dir;
    bool no_plots = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "run a plan's tasks (one, a shard or all), resumably; `sweep collect DIR` tabulates");
  cmd->add_option("plan", flags->plan, "the plan file (TOML, sweep/plan.h)");
  cmd->add_option("--out", flags->out, "the results directory (DIR/tasks/<id>/)");
  cmd->add_flag("--list", flags->list, "print the tasks, one line each: id, axes, command");
  cmd->add_option("--task", flags->task, "run the task of this id only (a Slurm array element)");
  cmd->add_option("--shard", flags->shard, "I/N: run tasks I, I + N, I + 2N, ...");
  cmd->add_option("--jobs", flags->jobs, "tasks at a time on this machine (default 1)");
  cmd->add_flag("--retry-failed", flags->retry_failed, "run failed tasks again (done ones never)");
  cmd->add_flag("--repair",
                flags->repair,
                "run no task: reach each failed verify level by continuation in thrust from the "
                "nearest solved level of its family (sweep/README.md)");
  cmd->add_option("--threads", flags->threads, "passed to each task's command as --threads");
  CLI::App* collect = cmd->add_subcommand(
      "collect", "sweep.csv, sweep.md and the trade plots of a results directory");
  collect->add_option("dir", flags->collect_dir, "the results directory")->required();
  collect->add_flag("--no-plots", flags->no_plots, "skip the gnuplot trade plots");

  return [flags, collect]() {
    if (collect->parsed()) {
      const sweep::Collection c = sweep::Collect(flags->collect_dir);
      const std::filesystem::path dir(flags->collect_dir);
      WriteFileAtomically((dir / "sweep.csv").string(), sweep::ToCsv(c));
      WriteFileAtomically((dir / "sweep.md").string(), sweep::ToMarkdown(c));
      int done = 0, failed = 0, repaired = 0;
      for (const sweep::Row& r : c.rows) {
        done += r.status == sweep::TaskStatus::kDone;
        failed += r.status == sweep::TaskStatus::kFailed;
        repaired += r.repaired;
      }
      std::printf(
          "%zu tasks: %d done, %d failed (%d reached by continuation in thrust), %zu missing; "
          "wrote sweep.csv, sweep.md in %s\n",
          c.rows.size(),
          done,
          failed,
          repaired,
          c.rows.size() - done - failed,
          dir.string().c_str());
      if (!flags->no_plots) std::printf("%s\n", sweep::PlotTrades(c).message.c_str());
      return 0;
    }
    if (flags->plan.empty()) {
      throw InputError("sweep: give a plan file (lt3b sweep PLAN.toml --out DIR), or collect DIR");
    }
    const sweep::Plan plan = sweep::LoadPlan(flags->plan);
    const std::vector<sweep::Task> tasks = sweep::Tasks(plan);
    const int count = static_cast<int>(tasks.size());
    if (flags->list) {
      // With --out, also the check a run would make (scripts/slurm/submit asks before queueing).
      if (!flags->out.empty()) sweep::CheckOutDir(plan, flags->out, "--out");
      for (const sweep::Task& task : tasks) {
        std::string command = "lt3b";
        for (const std::string& a : task.args) command += " " + a;
        std::printf("%d  %s  %s\n", task.id, task.Label().c_str(), command.c_str());
      }
      return 0;
    }
    // Every check before anything is written.
    if (flags->out.empty()) throw InputError("--out DIR is required to run a plan's tasks");
    if (flags->task && !flags->shard.empty()) {
      throw InputError("--task and --shard: give one of them");
    }
    if (flags->repair && (flags->task || !flags->shard.empty())) {
      throw InputError(
          "--repair runs over the whole plan (each repair may start from another's "
          "level): not with --task or --shard");
    }
    if (flags->repair) sweep::CheckRepairable(plan);
    if (flags->task && (*flags->task < 0 || *flags->task >= count)) {
      throw InputError("--task must be a task id in [0, " + std::to_string(count - 1) +
                       "] (the plan has " + std::to_string(count) + " tasks), got " +
                       std::to_string(*flags->task));
    }
    if (flags->jobs < 1) {
      throw InputError("--jobs must be an integer >= 1, got " + std::to_string(flags->jobs));
    }
    if (flags->threads && *flags->threads < 1) {
      throw InputError("--threads must be an integer >= 1, got " + std::to_string(*flags->threads));
    }
    std::vector<int> ids;
    if (flags->task) {
      ids = {*flags->task};
    } else if (!flags->shard.empty()) {
      const auto [index, shards] = ParseShard(flags->shard);
      for (int id = index; id < count; id += shards) ids.push_back(id);
    } else {
      for (int id = 0; id < count; ++id) ids.push_back(id);
    }
    sweep::CheckOutDir(plan, flags->out, "--out");
    sweep::PrepareOutDir(plan, tasks, flags->out);

    sweep::RunOptions options;
    options.executable = "/proc/self/exe";  // sweep::RunOptions says why
    options.jobs = flags->jobs;
    options.retry_failed = flags->retry_failed;
    options.threads = flags->threads;
    if (flags->repair) {
      const sweep::RunSummary r = sweep::RepairTasks(plan, tasks, flags->out, options);
      int unsolved = 0;
      for (const sweep::Task& task : tasks) {
        unsolved += sweep::ReadTaskState(flags->out, task.id).status != sweep::TaskStatus::kDone &&
                    sweep::ReadRepairState(flags->out, task.id).status != sweep::TaskStatus::kDone;
      }
      std::printf(
          "sweep: repairs: %d done now, %d failed now, %d complete before, %.1f s; %d of %d "
          "levels unsolved\n",
          r.done,
          r.failed,
          r.skipped,
          r.wall_s,
          unsolved,
          count);
      if (r.interrupted_by) return 128 + r.interrupted_by;
      return unsolved > 0 ? kExitRunFailed : 0;
    }
    const sweep::RunSummary s = sweep::RunTasks(plan, tasks, ids, flags->out, options);
    std::printf(
        "sweep: %zu task(s) of %d: %d done now, %d failed now, %d complete before, %.1f s\n",
        ids.size(),
        count,
        s.done,
        s.failed,
        s.skipped,
        s.wall_s);
    if (s.interrupted_by) return 128 + s.interrupted_by;
    return s.failed > 0 ? kExitRunFailed : 0;
  };
}

}  // namespace lt3b::app
