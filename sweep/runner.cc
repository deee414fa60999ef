#include "sweep/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kPlanFile = "plan.json";
constexpr const char* kStatusFile = "status";
constexpr const char* kLogFile = "log";
constexpr const char* kTaskFile = "task.json";

// The signal that asked the run to stop; set by the handler, read by the loop.
volatile sig_atomic_t g_stop_signal = 0;
void OnStopSignal(int signal) { g_stop_signal = signal; }

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

// Where tasks and repairs live: DIR/tasks/<id>/, DIR/repairs/<id>/ (runner.h).
constexpr const char* kTasks = "tasks";
constexpr const char* kRepairs = "repairs";

fs::path AreaDir(const std::string& dir, const char* area, int id) {
  return fs::path(dir) / area / std::to_string(id);
}
fs::path TaskDir(const std::string& dir, int id) { return AreaDir(dir, kTasks, id); }

// ".<id>.<kind>.<host>.", the start of a task's hidden directories, built by appending (GCC 12's
// -Wrestrict warns, falsely, on "." + std::string).
std::string HiddenPrefix(int id, const char* kind, const std::string& host) {
  std::string name(1, '.');
  name += std::to_string(id);
  name += '.';
  name += kind;
  name += '.';
  name += host;
  name += '.';
  return name;
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

TaskState ReadState(const fs::path& task_dir) {
  std::ifstream in(task_dir / kStatusFile);
  TaskState state;
  std::string line;
  if (!in || !std::getline(in, line)) return state;
  line = Trimmed(line);
  if (line == "done") {
    state.status = TaskStatus::kDone;
  } else if (line.rfind("failed", 0) == 0) {
    state.status = TaskStatus::kFailed;
    state.reason = line.size() > 8 ? line.substr(8) : "";
  }
  return state;
}

// The line of the log that says why the command failed: its last "lt3b: " line (the one-line
// error of app/main.cc), else its last line that says "NOT converged" (verify's and scan's
// verdict on the shooting, which ends with exit 1 and no error line), else its last line.
std::string FailureLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, last_error, last_verdict;
  while (std::getline(in, line)) {
    line = Trimmed(line);
    if (line.empty()) continue;
    last = line;
    if (line.rfind("lt3b: ", 0) == 0) last_error = line;
    if (line.find("NOT converged") != std::string::npos) last_verdict = line;
  }
  return !last_error.empty() ? last_error : !last_verdict.empty() ? last_verdict : last;
}

std::string ExitMeaning(int code) {
  switch (code) {
    case 1:
      return "a numerical failure";
    case 2:
      return "bad input";
    case 3:
      return "an internal error";
    case 127:
      return "the program could not be run";
    default:
      return "exit " + std::to_string(code);
  }
}

// A signal that comes from outside (the runner's own stop, scancel, kill, a lost session)
// rather than from the command: its task is not complete, so it is left to be run again.
bool IsExternalSignal(int signal) {
  return signal == SIGTERM || signal == SIGKILL || signal == SIGINT || signal == SIGHUP;
}

void Print(std::FILE* progress, const std::string& line) {
  if (!progress) return;
  std::fprintf(progress, "%s\n", line.c_str());
  std::fflush(progress);
}

// Tasks of one family: the same values on every axis but thrust.
bool SameFamily(const Task& a, const Task& b) {
  if (a.axes.size() != b.axes.size()) return false;
  for (std::size_t k = 0; k < a.axes.size(); ++k) {
    if (a.axes[k].first != "thrust_n" && a.axes[k] != b.axes[k]) return false;
  }
  return true;
}

// A solved verify task's extremal without the bound: indirect_unconstrained.json where the bound
// changed the extremal, else indirect.json, which then has no touches. None when neither exists.
std::optional<std::string> UnboundedExtremalFile(const fs::path& task_dir) {
  std::error_code ec;
  for (const char* name : {"indirect_unconstrained.json", "indirect.json"}) {
    if (fs::exists(task_dir / name, ec)) return fs::absolute(task_dir / name, ec).string();
  }
  return std::nullopt;
}

struct Running {
  const Task* task = nullptr;
  pid_t pid = -1;
  fs::path temp;
  Clock::time_point start;
  std::streamoff log_offset = 0;
  std::string partial_line;  // a log line not yet ended
};

// Runs tasks in one area (kTasks, or kRepairs with the source of the one repair it runs).
class Runner {
 public:
  Runner(const Plan& plan,
         const std::string& dir,
         const RunOptions& options,
         const char* area = kTasks,
         const RepairSource* source = nullptr)
      : plan_(plan),
        dir_(dir),
        options_(options),
        host_(HostName()),
        area_(area),
        source_(source) {}

  // Runs every task of to_run; skipped is the count of complete ones left out by the caller.
  RunSummary Run(const std::vector<const Task*>& to_run, int skipped) {
    const Clock::time_point start = Clock::now();
    std::deque<const Task*> pending(to_run.begin(), to_run.end());
    summary_.skipped = skipped;

    struct sigaction action {
    }, old_term{}, old_int{};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: a signal ends the sleep between polls at once
    g_stop_signal = 0;
    ::sigaction(SIGTERM, &action, &old_term);
    ::sigaction(SIGINT, &action, &old_int);

    std::vector<Running> running;
    while ((!pending.empty() || !running.empty()) && g_stop_signal == 0) {
      while (!pending.empty() && static_cast<int>(running.size()) < options_.jobs) {
        running.push_back(Start(*pending.front()));
        pending.pop_front();
      }
      bool ended = false;
      for (std::size_t i = 0; i < running.size();) {
        ReadStages(running[i]);
        int status = 0;
        if (::waitpid(running[i].pid, &status, WNOHANG) == running[i].pid) {
          ReadStages(running[i]);
          Finish(running[i], status);
          running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
          ended = true;
          Print("sweep: done %d, running %zu, failed %d, left %zu",
                summary_.done + summary_.skipped,
                running.size(),
                summary_.failed,
                pending.size());
        } else {
          ++i;
        }
      }
      if (!ended && g_stop_signal == 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_s));
      }
    }
    if (g_stop_signal != 0) {
      summary_.interrupted_by = g_stop_signal;
      for (Running& r : running) ::kill(r.pid, g_stop_signal);
      for (Running& r : running) {
        int status = 0;
        while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
        }
        std::error_code ec;
        fs::remove_all(r.temp, ec);
        Print("sweep: task %d (%s) stopped by signal %d: left to run again",
              r.task->id,
              r.task->Label().c_str(),
              summary_.interrupted_by);
      }
      Print("sweep: stopped by signal %d: done %d, failed %d, left %zu",
            summary_.interrupted_by,
            summary_.done + summary_.skipped,
            summary_.failed,
            pending.size() + running.size());
    }
    ::sigaction(SIGTERM, &old_term, nullptr);
    ::sigaction(SIGINT, &old_int, nullptr);
    summary_.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    return summary_;
  }

 private:
  template <typename... Args>
  void Print(const char* format, Args... args) {
    if (!options_.progress) return;
    std::fprintf(options_.progress, format, args...);
    std::fputc('\n', options_.progress);
    std::fflush(options_.progress);
  }

  // Removes the temporaries of this task that a killed run on this host left behind.
  void RemoveStaleTemporaries(int id) {
    const std::string prefix = HiddenPrefix(id, "tmp", host_);
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(dir_) / area_, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(prefix, 0) != 0) continue;
      const pid_t pid = static_cast<pid_t>(std::strtol(name.c_str() + prefix.size(), nullptr, 10));
      const bool alive = pid > 0 && pid != ::getpid() && (::kill(pid, 0) == 0 || errno == EPERM);
      if (!alive) {
        std::error_code remove_error;
        fs::remove_all(entry.path(), remove_error);
      }
    }
  }

  Running Start(const Task& task) {
    RemoveStaleTemporaries(task.id);
    Running r;
    r.task = &task;
    r.temp =
        fs::path(dir_) / area_ / (HiddenPrefix(task.id, "tmp", host_) + std::to_string(::getpid()));
    std::error_code ec;
    fs::remove_all(r.temp, ec);
    fs::create_directories(r.temp, ec);
    if (ec) throw InputError("--out: cannot create " + r.temp.string() + ": " + ec.message());

    std::vector<std::string> args = task.args;
    for (const std::string& a : OutArgs(plan_.command, r.temp.string())) args.push_back(a);
    const bool plan_sets_threads =
        std::any_of(plan_.options.begin(), plan_.options.end(), [](const auto& o) {
          return o.first == "--threads";
        });
    if (options_.threads && !plan_sets_threads) {
      args.push_back("--threads");
      args.push_back(std::to_string(*options_.threads));
    }
    std::vector<char*> argv;
    std::string program = options_.executable;
    argv.push_back(program.data());
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    const std::string log = (r.temp / kLogFile).string();
    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) throw InputError("--out: cannot write " + log + ": " + std::strerror(errno));
    const pid_t parent = ::getpid();
    r.start = Clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) {
      // The command must not outlive a runner killed with SIGKILL (its temporary would be
      // renamed by nobody, and it would hold a CPU that Slurm has given to another task).
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      const int null_fd = ::open("/dev/null", O_RDONLY);
      if (null_fd >= 0) ::dup2(null_fd, 0);
      ::dup2(log_fd, 1);
      ::dup2(log_fd, 2);
      ::execv(argv[0], argv.data());
      const std::string why =
          "lt3b sweep: cannot run " + program + ": " + std::strerror(errno) + "\n";
      (void)!::write(2, why.data(), why.size());
      ::_exit(127);
    }
    ::close(log_fd);
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    r.pid = pid;
    Print("sweep: %s %d (%s) started", Kind(), task.id, task.Label().c_str());
    return r;
  }

  // The command's stage headers ("== approximate solution ==") as they appear in its log.
  void ReadStages(Running& r) {
    std::ifstream in(r.temp / kLogFile, std::ios::binary);
    if (!in) return;
    in.seekg(r.log_offset);
    std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    r.log_offset += static_cast<std::streamoff>(chunk.size());
    r.partial_line += chunk;
    std::size_t newline;
    while ((newline = r.partial_line.find('\n')) != std::string::npos) {
      const std::string line = r.partial_line.substr(0, newline);
      r.partial_line.erase(0, newline + 1);
      if (line.rfind("== ", 0) == 0) Print("sweep: task %d: %s", r.task->id, line.c_str());
    }
  }

  void Finish(const Running& r, int wait_status) {
    const double wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
    std::error_code ec;
    if (WIFSIGNALED(wait_status) && IsExternalSignal(WTERMSIG(wait_status))) {
      fs::remove_all(r.temp, ec);
      Print("sweep: task %d (%s) killed by signal %d after %.1f s: left to run again",
            r.task->id,
            r.task->Label().c_str(),
            WTERMSIG(wait_status),
            wall_s);
      return;
    }
    std::string status = "done";
    int exit_code = 0;
    if (WIFSIGNALED(wait_status)) {
      exit_code = 128 + WTERMSIG(wait_status);
      status = "failed: killed by signal " + std::to_string(WTERMSIG(wait_status)) + " (" +
               strsignal(WTERMSIG(wait_status)) + ")";
    } else if (WEXITSTATUS(wait_status) != 0) {
      exit_code = WEXITSTATUS(wait_status);
      const std::string line = FailureLine(r.temp / kLogFile);
      status = "failed: " + ExitMeaning(exit_code) + (line.empty() ? "" : ": " + line);
    }
    nlohmann::json record = {{"kind", source_ ? "sweep_repair" : "sweep_task"},
                             {"id", r.task->id},
                             {"label", r.task->Label()},
                             {"axes", nlohmann::json::object()},
                             {"case", r.task->case_name},
                             {"thrust_n", r.task->thrust_n},
                             {"args", r.task->args},
                             {"exit_code", exit_code},
                             {"status", status},
                             {"wall_s", wall_s},
                             {"host", host_}};
    for (const auto& [name, value] : r.task->axes) record["axes"][name] = value;
    if (source_) {
      record["source"] = {{"task", source_->task},
                          {"thrust_n", source_->thrust_n},
                          {"repaired", source_->repaired},
                          {"file", source_->file}};
    }
    WriteFileAtomically((r.temp / kTaskFile).string(), record.dump(2) + "\n");
    // The status last: a temporary with a status is complete.
    WriteFileAtomically((r.temp / kStatusFile).string(), status + "\n");
    Publish(r);
    if (status == "done") {
      ++summary_.done;
      Print(
          "sweep: %s %d (%s) done in %.1f s", Kind(), r.task->id, r.task->Label().c_str(), wall_s);
    } else {
      ++summary_.failed;
      Print("sweep: %s %d (%s) %s (%.1f s)",
            Kind(),
            r.task->id,
            r.task->Label().c_str(),
            status.c_str(),
            wall_s);
    }
  }

  // Renames the complete temporary to tasks/<id>. Another run of the same task (Slurm may run one
  // twice) may have got there first: its "done" stands and ours is dropped; a "failed" one is
  // replaced (this run was asked to retry it).
  void Publish(const Running& r) {
    const fs::path final_dir = AreaDir(dir_, area_, r.task->id);
    std::error_code ec;
    fs::rename(r.temp, final_dir, ec);
    if (!ec) return;
    if (ReadState(final_dir).status == TaskStatus::kDone) {
      fs::remove_all(r.temp, ec);
      Print("sweep: task %d: already done by another run; this run's results dropped", r.task->id);
      return;
    }
    const fs::path old = fs::path(dir_) / area_ /
                         (HiddenPrefix(r.task->id, "old", host_) + std::to_string(::getpid()));
    fs::rename(final_dir, old, ec);
    fs::rename(r.temp, final_dir, ec);
    if (ec) throw InputError("--out: cannot rename " + r.temp.string() + ": " + ec.message());
    fs::remove_all(old, ec);
  }

  const char* Kind() const { return source_ ? "repair of task" : "task"; }

  const Plan& plan_;
  std::string dir_;
  RunOptions options_;
  std::string host_;
  const char* area_;
  const RepairSource* source_;
  RunSummary summary_;
};

std::string PlanJson(const Plan& plan, const std::vector<Task>& tasks) {
  nlohmann::json j = {{"kind", "sweep_plan"},
                      {"hash", plan.hash},
                      {"canonical", plan.canonical},
                      {"command", plan.command},
                      {"case", plan.case_arg},
                      {"axes", nlohmann::json::array()},
                      {"tasks", nlohmann::json::array()}};
  for (const Axis& axis : plan.axes)
    j["axes"].push_back({{"name", axis.name}, {"values", axis.values}});
  for (const Task& task : tasks) {
    nlohmann::json t = {{"id", task.id},
                        {"label", task.Label()},
                        {"case", task.case_name},
                        {"thrust_n", task.thrust_n},
                        {"args", task.args},
                        {"axes", nlohmann::json::object()}};
    for (const auto& [name, value] : task.axes) t["axes"][name] = value;
    j["tasks"].push_back(std::move(t));
  }
  return j.dump(2) + "\n";
}

}  // namespace

void CheckOutDir(const Plan& plan, const std::string& dir, const std::string& flag) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError(flag + ": " + dir + " is not a directory");
  const fs::path plan_file = fs::path(dir) / kPlanFile;
  if (fs::exists(plan_file, ec)) {
    const std::string source = plan_file.string();
    const json_io::Json j = json_io::Parse(ReadFile(source), source);
    const json_io::Reader reader(j, source);
    const std::string hash = reader.String("hash");
    if (hash != plan.hash) {
      throw InputError(flag + ": " + dir + " holds the tasks of another plan (its plan.json has " +
                       "hash " + hash + ", " + plan.source + " is " + plan.hash + ")");
    }
    return;
  }
  // Tasks without a plan.json belong to no plan we can tell; other files (Slurm's logs, say)
  // may share the directory.
  if (fs::exists(fs::path(dir) / "tasks", ec)) {
    throw InputError(flag + ": " + dir + " holds tasks but no plan.json: not this plan's " +
                     "results directory");
  }
}

void PrepareOutDir(const Plan& plan, const std::vector<Task>& tasks, const std::string& dir) {
  CheckOutDir(plan, dir, "--out");
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "tasks", ec);
  if (ec) throw InputError("--out: cannot create " + dir + "/tasks: " + ec.message());
  const fs::path plan_file = fs::path(dir) / kPlanFile;
  if (!fs::exists(plan_file, ec)) WriteFileAtomically(plan_file.string(), PlanJson(plan, tasks));
}

TaskState ReadTaskState(const std::string& dir, int id) { return ReadState(TaskDir(dir, id)); }
TaskState ReadRepairState(const std::string& dir, int id) {
  return ReadState(AreaDir(dir, kRepairs, id));
}

RunSummary RunTasks(const Plan& plan,
                    const std::vector<Task>& tasks,
                    const std::vector<int>& ids,
                    const std::string& dir,
                    const RunOptions& options) {
  std::vector<const Task*> to_run;
  int skipped = 0;
  for (const int id : ids) {
    const TaskState state = ReadTaskState(dir, id);
    if (state.status == TaskStatus::kDone ||
        (state.status == TaskStatus::kFailed && !options.retry_failed)) {
      ++skipped;
    } else {
      to_run.push_back(&tasks[static_cast<std::size_t>(id)]);
    }
  }
  Print(options.progress,
        Format("sweep: %zu task(s): %d complete before (skipped), %zu to run, %d at a time",
               ids.size(),
               skipped,
               to_run.size(),
               options.jobs));
  return Runner(plan, dir, options).Run(to_run, skipped);
}

std::optional<RepairSource> NearestSolvedLevel(const std::vector<Task>& tasks,
                                               const std::string& dir,
                                               int id) {
  const Task& task = tasks[static_cast<std::size_t>(id)];
  std::optional<RepairSource> best;
  double best_distance = 0.0;
  for (const Task& other : tasks) {
    if (other.thrust_n == task.thrust_n || !SameFamily(task, other)) continue;
    bool repaired = false;
    if (ReadTaskState(dir, other.id).status != TaskStatus::kDone) {
      if (ReadRepairState(dir, other.id).status != TaskStatus::kDone) continue;
      repaired = true;
    }
    const std::optional<std::string> file =
        UnboundedExtremalFile(AreaDir(dir, repaired ? kRepairs : kTasks, other.id));
    if (!file) continue;
    const double distance = std::abs(std::log(other.thrust_n / task.thrust_n));
    // Nearest; at equal distance the level above (more thrust: the family is further from its
    // end going down, shooting/thrust_continuation.h); tasks come by id, so the lower id first.
    const bool better = !best || distance < best_distance ||
                        (distance == best_distance && other.thrust_n > task.thrust_n &&
                         best->thrust_n < task.thrust_n);
    if (!better) continue;
    best = RepairSource{other.id, other.thrust_n, repaired, *file};
    best_distance = distance;
  }
  return best;
}

void CheckRepairable(const Plan& plan) {
  if (plan.command != "verify") {
    throw InputError(
        "--repair: only a verify plan's failed levels are reached by continuation "
        "in thrust; " +
        plan.source + " runs " + plan.command);
  }
}

RunSummary RepairTasks(const Plan& plan,
                       const std::vector<Task>& tasks,
                       const std::string& dir,
                       const RunOptions& options) {
  CheckRepairable(plan);
  const Clock::time_point start = Clock::now();
  RunSummary summary;
  std::set<int> considered;  // repaired now, skipped as complete, or tried
  while (true) {
    const Task* next = nullptr;
    std::optional<RepairSource> next_source;
    double next_distance = 0.0;
    for (const Task& task : tasks) {
      if (considered.count(task.id) || ReadTaskState(dir, task.id).status != TaskStatus::kFailed) {
        continue;
      }
      const TaskStatus repair = ReadRepairState(dir, task.id).status;
      if (repair == TaskStatus::kDone || (repair == TaskStatus::kFailed && !options.retry_failed)) {
        ++summary.skipped;
        considered.insert(task.id);
        continue;
      }
      const std::optional<RepairSource> source = NearestSolvedLevel(tasks, dir, task.id);
      if (!source) continue;
      const double distance = std::abs(std::log(source->thrust_n / task.thrust_n));
      if (!next || distance < next_distance) {
        next = &task;
        next_source = source;
        next_distance = distance;
      }
    }
    if (!next) break;
    considered.insert(next->id);
    Task repair = *next;
    repair.args.push_back("--follow-from");
    repair.args.push_back(next_source->file);
    // The failed task's own approximate solution, for the report (a plan's --from stays).
    const fs::path approx = TaskDir(dir, next->id) / "approx.json";
    std::error_code ec;
    if (std::find(repair.args.begin(), repair.args.end(), "--from") == repair.args.end() &&
        fs::exists(approx, ec)) {
      repair.args.push_back("--from");
      repair.args.push_back(approx.string());
    }
    Print(options.progress,
          Format("sweep: task %d (%s) failed: continuation in thrust from task %d (%g N%s)",
                 next->id,
                 next->Label().c_str(),
                 next_source->task,
                 next_source->thrust_n,
                 next_source->repaired ? ", itself repaired" : ""));
    fs::create_directories(fs::path(dir) / kRepairs, ec);
    if (ec) throw InputError("--out: cannot create " + dir + "/" + kRepairs + ": " + ec.message());
    const RunSummary one = Runner(plan, dir, options, kRepairs, &*next_source).Run({&repair}, 0);
    summary.done += one.done;
    summary.failed += one.failed;
    if (one.interrupted_by) {
      summary.interrupted_by = one.interrupted_by;
      break;
    }
  }
  if (!summary.interrupted_by) {
    for (const Task& task : tasks) {
      if (!considered.count(task.id) && ReadTaskState(dir, task.id).status == TaskStatus::kFailed) {
        Print(options.progress,
              Format("sweep: task %d (%s) failed and no level of its family is solved: not "
                     "repaired",
                     task.id,
                     task.Label().c_str()));
      }
    }
  }
  summary.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace lt3b::sweep
