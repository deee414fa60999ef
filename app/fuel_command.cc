// lt3b fuel: the minimum-fuel transfer at a fixed tf by homotopy from a minimum-time extremal
// (shooting/README.md, "Minimum fuel"); the work is validation/fuel_run.h's.

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "cr3bp/input_error.h"
#include "validation/fuel_run.h"

namespace lt3b::app {
namespace {

double ParseRatio(const std::string& text, const std::string& flag) {
  double value = 0.0;
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(value)) {
    throw InputError(flag + " must be a finite number, got '" + text + "'");
  }
  return value;
}

// The start shot from a fresh approximate solution (--nrev N: family N's), without the bound (the
// fuel problem knows none); nullopt, with the reason printed, when the shot did not succeed.
std::optional<shooting::IndirectSolution> ShootStart(const cr3bp::Case& c,
                                                     const CaseOptions& case_options,
                                                     const ApproxOptions& approx,
                                                     ShootOptions shoot) {
  std::printf("== minimum-time extremal (approx, then shoot) ==\n");
  const ApproxRun run = RunApprox(c, case_options.nrev, approx);
  shoot.family = case_options.nrev;
  const ShotExtremal shot = Shoot(c, run.solution, shoot, "approx");
  if (!shot.Succeeded()) {
    std::printf("%s: no minimum-time extremal %sto start from\n",
                shot.solution.converged ? "not the family asked for" : "not converged",
                shot.solution.converged ? "of that family " : "");
    return std::nullopt;
  }
  return shot.summary.unconstrained ? *shot.summary.unconstrained : shot.solution;
}

}  // namespace

Action AddFuelCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    ShootOptions shoot;
    std::string from, ladder, out, tf_ratio, tf, tf_days, sweep;
    int sweep_points = 6;
    bool no_plots = false;
    double homotopy_max_s = shooting::FuelOptions{}.max_wall_s;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "fuel", "minimum-fuel transfer at a fixed tf by homotopy from a minimum-time extremal");
  AddCaseOptions(cmd, &flags->case_options);
  cmd->add_option("--from", flags->from, "minimum-time indirect file (lt3b shoot --out)");
  cmd->add_option("--tf-ratio", flags->tf_ratio, "tf as a multiple of the family's minimum time");
  cmd->add_option("--ladder",
                  flags->ladder,
                  "a ladder's directory (lt3b ladder --out): every family at --thrust-n");
  cmd->add_option("--tf", flags->tf, "tf in TU");
  cmd->add_option("--tf-days", flags->tf_days, "tf in days");
  cmd->add_option("--sweep", flags->sweep, "tf ratios A..B: the propellant-versus-tf curve");
  cmd->add_option("--sweep-points", flags->sweep_points, "points of --sweep (>= 2)");
  cmd->add_option("--out", flags->out, "output directory (default out/<case>-fuel)");
  cmd->add_flag("--no-plots", flags->no_plots, "skip the gnuplot figures");
  cmd->add_option("--homotopy-max-s",
                  flags->homotopy_max_s,
                  "wall clock of each family's homotopy in s, past which it stops where it is "
                  "(default 300; low thrust needs more)");

  return [flags]() {
    const cr3bp::Case c = ResolveCase(flags->case_options);
    validation::FuelRunOptions options;
    options.from_field = "--from";
    options.ladder_field = "--ladder";
    options.extremal_field = "approx and shoot";
    options.tf_ratio_field = "--tf-ratio";
    options.tf_field = "--tf";
    options.tf_days_field = "--tf-days";
    options.sweep_field = "--sweep";
    options.sweep_points_field = "--sweep-points";
    options.out_field = "--out";
    options.homotopy_max_s_field = "--homotopy-max-s";
    options.fuel.max_wall_s = flags->homotopy_max_s;
    options.from = flags->from;
    options.ladder = flags->ladder;
    if (!flags->tf_ratio.empty()) options.tf_ratio = ParseRatio(flags->tf_ratio, "--tf-ratio");
    if (!flags->tf.empty()) options.tf = ParseRatio(flags->tf, "--tf");
    if (!flags->tf_days.empty()) options.tf_days = ParseRatio(flags->tf_days, "--tf-days");
    if (!flags->sweep.empty()) {
      const std::size_t dots = flags->sweep.find("..");
      if (dots == std::string::npos) {
        throw InputError("--sweep must be A..B with 1 <= A < B, got '" + flags->sweep + "'");
      }
      options.sweep = {ParseRatio(flags->sweep.substr(0, dots), "--sweep"),
                       ParseRatio(flags->sweep.substr(dots + 2), "--sweep")};
    }
    options.sweep_points = flags->sweep_points;
    options.out = flags->out.empty() ? "out/" + c.name + "-fuel" : flags->out;
    options.plots = !flags->no_plots;
    options.report = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    if (options.from.empty() && options.ladder.empty()) {
      options.ValidateFlightTime();  // before the minutes of approx and shoot
      options.extremal = ShootStart(c, flags->case_options, flags->approx, flags->shoot);
      if (!options.extremal) return kExitRunFailed;
      options.extremal_source = "lt3b shoot";
    }
    return validation::RunFuel(c, options).IsSolutionUsable() ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
