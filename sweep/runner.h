#ifndef LT3B_SWEEP_RUNNER_H_
#define LT3B_SWEEP_RUNNER_H_

// The results directory of a sweep and the running of its tasks.
//
//   DIR/plan.json          the plan's hash, command, case and every task (id, axes, case name,
//                          thrust, arguments): what `collect` reads, and what makes a DIR
//                          holding another plan's tasks an error
//   DIR/tasks/<id>/        one task, complete: its command's files, `log` (the command's stdout
//                          and stderr), `task.json` (id, axes, arguments, exit code, wall time,
//                          host) and `status` ("done", or "failed: <reason>")
//   DIR/tasks/.<id>.tmp.<host>.<pid>/   a task being run; renamed to <id> once its status is
//                          written, so that <id> is whole or absent. One left by a killed run
//                          is removed by the next run of that task on the same host.
//   DIR/repairs/<id>/      a failed verify task reached by continuation in thrust from the
//                          nearest solved level of its family (RepairTasks): the same files as a
//                          task's, its task.json naming the source; written as a task is
//
// A task runs its command as a child process of the lt3b executable (isolation: a crash, a
// leak or an exit() of the command cannot touch the runner or the other tasks), its output into
// its log. "done" and "failed" are both complete: a rerun skips them (failed ones too, unless
// retry_failed: a numerical failure is deterministic, so running it again only costs time). A
// task whose command was killed (a signal, scancel, the runner's own SIGTERM) gets no status
// and stays missing.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "sweep/plan.h"

namespace lt3b::sweep {

// Checks that dir holds no other plan's tasks (its plan.json names another hash, or it has a
// tasks/ without a plan.json); throws InputError naming flag and dir otherwise. Writes nothing.
void CheckOutDir(const Plan& plan, const std::string& dir, const std::string& flag);
// CheckOutDir, then creates dir/tasks and writes dir/plan.json if absent.
void PrepareOutDir(const Plan& plan, const std::vector<Task>& tasks, const std::string& dir);

enum class TaskStatus {
  kMissing,  // never run, being run, or interrupted
  kDone,
  kFailed,
};
struct TaskState {
  TaskStatus status = TaskStatus::kMissing;
  std::string reason;  // after "failed: "
};
TaskState ReadTaskState(const std::string& dir, int id);

struct RunOptions {
  // The lt3b program the tasks run. The app passes "/proc/self/exe": a forked child execs the
  // image its parent runs, so a rebuild of lt3b during a sweep cannot change (or, half linked,
  // break) the program of its later tasks.
  std::string executable;
  int jobs = 1;  // tasks at a time, >= 1
  bool retry_failed = false;
  // Passed to the command as --threads unless the plan's options set it (Slurm: CPUs per task).
  std::optional<int> threads;
  std::FILE* progress = stderr;  // one line per task start, stage and end, and the tally
  // The time between looks at the running tasks' logs and exits, seconds.
  double poll_s = 0.02;
};

struct RunSummary {
  int done = 0;            // ran now and done
  int failed = 0;          // ran now and failed
  int skipped = 0;         // complete before (done or failed)
  int interrupted_by = 0;  // the signal (SIGTERM, SIGINT) that stopped the run, 0 if none
  double wall_s = 0.0;
};

// Runs the tasks of ids (all of the plan's, in range: the caller checks) that are not complete,
// up to options.jobs at a time. On SIGTERM or SIGINT it passes the signal to the running
// commands, leaves their tasks missing and returns. dir must have been prepared.
RunSummary RunTasks(const Plan& plan,
                    const std::vector<Task>& tasks,
                    const std::vector<int>& ids,
                    const std::string& dir,
                    const RunOptions& options);

// The repair pass (`lt3b sweep PLAN --out DIR --repair`, after the tasks): a verify task whose
// direct route failed is run again as `verify ... --follow-from FILE`, FILE the extremal without
// the bound of the nearest solved level of its family, the tasks whose other axes (seed, nrev,
// min_altitude_km) are its own: the family followed in thrust to the task's level
// (shooting::WalkInThrust), its own approximate solution (the failed task's approx.json) kept
// for the report. A level is solved when its task is done or its repair is; repairs run one at a
// time, nearest first (|ln T - ln T_source|, then the lower id; a source above the task's thrust
// before one below at equal distance), so that a level repaired can be the source of the next
// and the pass is deterministic. A repair is complete as a task is (whole or absent, its status
// last); a rerun skips complete ones (failed ones too, unless options.retry_failed) and those
// whose task is now done.
struct RepairSource {
  int task = 0;           // the source level's task id
  double thrust_n = 0.0;  // its thrust
  bool repaired = false;  // reached by a repair itself (its files in repairs/<task>/)
  std::string file;       // its extremal without the bound
};
// The nearest solved level of task id's family, by the rule above; none when no level is solved.
std::optional<RepairSource> NearestSolvedLevel(const std::vector<Task>& tasks,
                                               const std::string& dir,
                                               int id);
TaskState ReadRepairState(const std::string& dir, int id);
// Throws InputError naming --repair unless plan runs verify (scan finds its families and fuel
// starts from an extremal file: neither has a direct route to repair).
void CheckRepairable(const Plan& plan);
// For a verify plan only (CheckRepairable): every failed task, as above.
// Its summary counts repairs, not tasks; a failed task without any solved level in its family
// is left as it is and named on options.progress.
RunSummary RepairTasks(const Plan& plan,
                       const std::vector<Task>& tasks,
                       const std::string& dir,
                       const RunOptions& options);

}  // namespace lt3b::sweep

#endif  // LT3B_SWEEP_RUNNER_H_
