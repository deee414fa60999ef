// lt3b verify: the paper's claim tested end to end. The approximate solution, the extremal shot
// from it, and the report that sets both beside the published values (validation/README.md).

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "approx/solution_io.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "validation/compare.h"
#include "validation/plot.h"
#include "validation/report_io.h"

namespace lt3b::app {
Action AddVerifyCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    ShootOptions shoot;
    std::string out;
    bool no_plots = false;
    std::optional<double> max_wall_s;
    std::string follow_from;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "verify", "approx, costate estimate, shoot and the comparison with the published values");
  AddCaseOptions(cmd, &flags->case_options);
  AddApproxOptions(cmd, &flags->approx);
  AddShootOptions(cmd, &flags->shoot);
  cmd->add_option("--out", flags->out, "output directory (default out/<case>)");
  cmd->add_flag("--no-plots", flags->no_plots, "skip the gnuplot figures");
  cmd->add_option("--follow-from",
                  flags->follow_from,
                  "reach the extremal by continuation in thrust from this converged extremal "
                  "without touches of the case at another thrust (lt3b sweep --repair), instead "
                  "of shooting from the approximate solution");
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    WallBudget budget(flags->max_wall_s);
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const std::filesystem::path dir = flags->out.empty() ? "out/" + c.name : flags->out;
    // Bad input is reported before anything is created.
    if (!flags->approx.from.empty()) ReadApproxSolution(flags->approx.from, c);
    // The arrival's halo is corrected before anything is created or long runs, so that a target
    // that is not on one fails at once.
    flags->shoot.WithArrival(c);
    std::optional<FollowStart> follow;
    if (!flags->follow_from.empty()) {
      follow = ReadFollowFrom(c, flags->follow_from, flags->shoot, "--follow-from");
    }
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError("--out: cannot create " + dir.string() + ": " + error.message());

    using Clock = std::chrono::steady_clock;
    const auto seconds_since = [](Clock::time_point start) {
      return std::chrono::duration<double>(Clock::now() - start).count();
    };
    const Clock::time_point start = Clock::now();
    std::printf("== approximate solution ==\n");
    ApproxOptions approx = flags->approx;
    // A solution file is taken as it is: --from replaces the whole approximate stage.
    if (!approx.from.empty()) approx.settings.polish = false;
    const ApproxRun run = RunApprox(c, flags->case_options.nrev, approx);
    const double approx_s = seconds_since(start);
    std::printf(follow ? "\n== indirect solution, by continuation in thrust ==\n"
                       : "\n== indirect solution, shot from it ==\n");
    const Clock::time_point shoot_start = Clock::now();
    ShootOptions shoot = flags->shoot;
    shoot.family = flags->case_options.nrev;  // --nrev N: family N, whichever the shot lands on
    const ShotExtremal shot =
        follow ? FollowFrom(c, *follow, shoot) : Shoot(c, run.solution, shoot, "approx.json");
    const double shoot_s = seconds_since(shoot_start);

    const validation::Report report =
        validation::VerifyReport(c, run.solution, shot.solution, shot.summary);
    std::printf("\n%s", validation::ToText(report).c_str());
    budget.Disarm();

    WriteFileAtomically((dir / "approx.json").string(), json_io::Dump(run.File(c)));
    WriteFileAtomically((dir / "approx.csv").string(), approx::TrajectoryCsv(run.solution, c.mu));
    // Without an extremal (the costate estimate failed) there is no indirect file: the report's
    // no_extremal says why.
    if (shot.summary.has_solution) {
      WriteFileAtomically((dir / "indirect.json").string(), json_io::Dump(shot.File(c)));
    }
    if (shot.summary.unconstrained) {
      WriteFileAtomically((dir / "indirect_unconstrained.json").string(),
                          json_io::Dump(shooting::UnconstrainedToJson(
                              *shot.summary.unconstrained, shot.summary.record, c)));
    }
    if (shot.summary.has_solution) {
      WriteFileAtomically((dir / "indirect.csv").string(),
                          shooting::TrajectoryCsv(shot.solution.trajectory));
    }
    WriteFileAtomically((dir / "report.json").string(), json_io::Dump(validation::ToJson(report)));
    WriteFileAtomically((dir / "report.md").string(), validation::ToMarkdown(report));
    std::printf("\nwrote approx.json, approx.csv%s%s, report.json, report.md in %s\n",
                shot.summary.has_solution ? ", indirect.json, indirect.csv" : "",
                shot.summary.unconstrained ? ", indirect_unconstrained.json" : "",
                dir.string().c_str());
    if (!flags->no_plots) {
      std::vector<validation::PlotSeries> series{{"approximate", run.solution.trajectory, {}}};
      if (shot.summary.has_solution) {
        std::vector<double> touch_times;
        for (const shooting::Touch& t : shot.solution.touches) touch_times.push_back(t.t);
        series.push_back({shot.solution.tau ? "indirect, phase free" : "indirect",
                          shot.solution.trajectory,
                          validation::SamplesAt(shot.solution.trajectory, touch_times)});
      }
      if (shot.summary.fixed_point) {
        series.push_back({"indirect, fixed point", shot.summary.fixed_point->trajectory, {}});
      }
      std::optional<validation::HaloDrawing> halo;
      if (shot.summary.arrival) {
        halo = validation::DrawHalo(
            shot.summary.arrival->orbit,
            shot.solution.tau ? std::optional<cr3bp::Vector6>(shot.solution.reintegration.arrival)
                              : std::nullopt);
      }
      const validation::PlotResult plots = validation::PlotSolutions(
          c, series, dir.string(), validation::PlotOptions{}, halo ? &*halo : nullptr);
      std::printf("%s\n", plots.message.c_str());
    }
    std::printf(
        "wall time: approximate %.1f s, costate estimate and shooting %.1f s, total %.1f s\n",
        approx_s,
        shoot_s,
        seconds_since(start));
    return shot.Succeeded() ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
