// lt3b ladder: the minimum-time families over a range of thrust levels, each level reached from
// its neighbour by continuation in thrust and rotation in N_rev (validation/ladder.h).

#include <array>
#include <charconv>
#include <cstdio>
#include <string>

#include "app/commands.h"
#include "app/options.h"
#include "app/wall_budget.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "validation/ladder.h"

namespace lt3b::app {
namespace {

double ParseThrust(const std::string& text, const std::string& whole) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end) {
    throw InputError("--thrust-n must be A..B with two thrusts in N, got '" + whole + "'");
  }
  return value;
}

}  // namespace

Action AddLadderCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    std::string range, from, out, scan_nrev;
    validation::LadderOptions ladder;
    std::optional<double> max_wall_s;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "ladder", "the minimum-time families over a range of thrust levels, level by level");
  AddCaseOption(cmd, &flags->case_options.case_name)->required();
  cmd->add_option("--min-altitude-km",
                  flags->case_options.min_altitude,
                  "minimum altitude over the Earth, km, or 'off' (default: the case's)");
  cmd->add_option("--thrust-n", flags->range, "the thrust range A..B in N, either order")
      ->required();
  cmd->add_option("--points", flags->ladder.points, "log-spaced levels over the range (>= 2)");
  cmd->add_option(
      "--families", flags->ladder.families, "counts kept per level: the fastest and neighbours");
  cmd->add_option("--from",
                  flags->from,
                  "an indirect file of the case without touches: its family followed too");
  cmd->add_option("--out", flags->out, "output directory (default out/<case>-ladder)");
  cmd->add_option(
      "--scan-nrev", flags->scan_nrev, "the start scan's counts A..B (default: the case's box)");
  cmd->add_option("--threads", flags->ladder.threads, "the start scan's swarm threads (0: all)");
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const std::string& range = flags->range;
    const std::size_t dots = range.find("..");
    if (dots == std::string::npos) {
      throw InputError("--thrust-n must be A..B with two thrusts in N, got '" + range + "'");
    }
    validation::LadderOptions ladder = flags->ladder;
    ladder.thrust_n_field = "--thrust-n";
    ladder.points_field = "--points";
    ladder.families_field = "--families";
    ladder.scan_n_rev_field = "--scan-nrev";
    ladder.max_wall_s_field = "--max-wall-s";
    ladder.dir_field = "--out";
    ladder.tracked_field = "--from";
    ladder.first_thrust_n = ParseThrust(range.substr(0, dots), range);
    ladder.last_thrust_n = ParseThrust(range.substr(dots + 2), range);
    ladder.max_wall_s = flags->max_wall_s.value_or(0.0);
    if (!flags->scan_nrev.empty()) {
      const auto counts = json_io::NrevRangeFromText(flags->scan_nrev);
      if (!counts) {
        throw InputError("--scan-nrev must be A..B or A with integers, got '" + flags->scan_nrev +
                         "'");
      }
      ladder.scan_n_rev = std::array<int, 2>{counts->first, counts->second};
    }
    ladder.Validate();
    if (!flags->from.empty()) {
      ladder.tracked = validation::ReadTrackedStart(c, flags->from, ladder.tracked_field);
      ladder.tracked_source = flags->from;
    }
    ladder.dir = flags->out.empty() ? "out/" + c.name + "-ladder" : flags->out;
    ladder.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const validation::LadderResult result = validation::RunLadder(c, ladder);
    std::printf("%s", validation::ToMarkdown(c, result).c_str());
    std::printf("\n%s/ladder.json, ladder.md: %zu levels in %.1f s\n",
                ladder.dir.c_str(),
                result.levels.size(),
                result.wall_s);
    for (const std::string& file : result.plots.files) std::printf("wrote %s\n", file.c_str());
    if (!result.plots.message.empty()) std::printf("%s\n", result.plots.message.c_str());
    // Exit 1 when a direction of the walk ended before the range's end (or the budget ran out).
    return result.stopped.empty() ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
