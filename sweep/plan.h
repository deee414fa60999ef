#ifndef LT3B_SWEEP_PLAN_H_
#define LT3B_SWEEP_PLAN_H_

// A sweep plan: one lt3b command run over the product of a few axes, each point a task with a
// stable id. The plan file (TOML) reads
//
//   command = "verify"          verify | scan | fuel: the lt3b subcommand every task runs
//   case = "10N"                a built-in name or the path of a case file (relative to the
//                               plan's directory), the template of every task
//   [axes]                      optional; the product of these, each a non-empty array without
//   thrust_n = [5.0, 10.0]      repeats: numbers in (0.5, 50] N (cr3bp::CaseAtThrust)
//   seed = [1, 2]               integers >= 0
//   nrev = [5, 6]               integers in [0, 200]; for scan also "A..B" ranges
//   min_altitude_km = [200.0, "off"]   numbers >= 0 or "off"
//   [options]                   optional; the command's own options by their long names
//   no_plots = true             (underscores or dashes): true is a flag, false leaves it out,
//                               a number or a string is its value; out, case and the axes are
//                               the sweep's own and may not appear here
//
// Task ids run over the product in the order of kAxisNames, the last axis fastest, so that the
// same plan always numbers its tasks the same way whatever the order of its keys. Every failure
// is an InputError of one line naming the plan file and the dotted key.

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lt3b::sweep {

inline constexpr std::array<std::string_view, 4> kAxisNames = {
    "thrust_n", "seed", "nrev", "min_altitude_km"};
inline constexpr std::array<std::string_view, 3> kCommands = {"verify", "scan", "fuel"};

struct Axis {
  std::string name;                 // one of kAxisNames
  std::vector<std::string> values;  // as the command line takes them: "5", "2.5", "off", "7..9"
};

struct Plan {
  std::string source;      // the plan file, for messages
  std::string command;     // one of kCommands
  std::string case_arg;    // what --case gets: the built-in name, or the case file's absolute path
  std::vector<Axis> axes;  // in kAxisNames order, only those the plan gives
  // {"--no-plots", ""} for a flag, {"--threads", "2"} for a value; sorted by name.
  std::vector<std::pair<std::string, std::string>> options;
  // What identifies the plan's results: the command, the case (a case file by its content, so
  // that moving a plan does not change it and editing its case does), the axes and the options.
  std::string canonical;
  std::string hash;  // 16 hex digits, FNV-1a 64 of canonical
};

struct Task {
  int id = 0;
  std::vector<std::pair<std::string, std::string>> axes;  // {name, value}, kAxisNames order
  std::string case_name;                                  // the resolved case's name ("7N")
  double thrust_n = 0.0;                                  // the resolved case's thrust
  // The command and its options without --out (Plan::OutArgs adds it).
  std::vector<std::string> args;
  // "thrust_n=5 seed=1"; "(no axes)" for a plan without any.
  std::string Label() const;
};

Plan ParsePlan(std::string_view text, const std::string& source, const std::string& base_dir);
Plan LoadPlan(const std::string& path);

// Every task of the plan, ids 0 to N - 1. Resolves the case of each (so a thrust outside the
// range is reported here, naming axes.thrust_n).
std::vector<Task> Tasks(const Plan& plan);

// The file in a task's directory that holds its command's figures: report.json (verify),
// scan.json (scan), fuel.json (fuel).
std::string ResultFile(const std::string& command);

// The arguments that send the command's results into dir: --out dir for verify and fuel, --out
// dir/scan.json for scan.
std::vector<std::string> OutArgs(const std::string& command, const std::string& dir);

// FNV-1a 64 of text as 16 lower-case hex digits: a name for content, not a cryptographic hash.
std::string Fnv1a64(std::string_view text);

}  // namespace lt3b::sweep

#endif  // LT3B_SWEEP_PLAN_H_
