// lt3b fuel: the minimum-fuel transfer at a fixed tf by homotopy from a minimum-time extremal
// (shooting/README.md, "Minimum fuel").

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/fuel_shooting.h"
#include "shooting/solution_io.h"
#include "validation/fuel_report.h"
#include "validation/ladder.h"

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

// A minimum-time extremal without the bound to start the fuel homotopy from.
struct FuelStart {
  indirect::Costate lambda;
  double tf_min = 0.0;
  int n_rev = 0;
  std::string source;
};

// The families of a ladder's level at c's thrust (`lt3b ladder --out DIR`): each row's extremal
// without the bound, read back (and re-integrated) from its file.
std::vector<FuelStart> LadderStarts(const std::string& dir, const cr3bp::Case& c) {
  const std::string path = (std::filesystem::path(dir) / "ladder.json").string();
  std::vector<FuelStart> starts;
  for (const validation::LadderRow& row : validation::ReadLadderFile(path).rows) {
    if (std::abs(row.thrust_n - c.spacecraft.thrust_n) > 1e-9 * row.thrust_n || !row.converged) {
      continue;
    }
    const std::string& name = row.unconstrained_file;
    if (name.empty()) continue;
    const std::string family = (std::filesystem::path(dir) / name).string();
    const shooting::RecordedExtremal e =
        shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(family), family), c, family);
    if (!e.IsConverged() || !e.solution.converged || !e.solution.touches.empty()) continue;
    const bool known = std::any_of(starts.begin(), starts.end(), [&](const FuelStart& s) {
      return s.n_rev == e.solution.reintegration.n_rev;
    });
    if (known) continue;  // the start file's family beside the window's
    starts.push_back({e.solution.lambda0, e.solution.tf, e.solution.reintegration.n_rev, family});
  }
  if (starts.empty()) {
    throw InputError(Format("--ladder: %s has no converged family at %g N (--thrust-n)",
                            path.c_str(),
                            c.spacecraft.thrust_n));
  }
  return starts;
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

  return [flags]() {
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const int given = !flags->tf_ratio.empty() + !flags->tf.empty() + !flags->tf_days.empty() +
                      !flags->sweep.empty();
    if (given != 1) {
      throw InputError("fuel needs exactly one of --tf-ratio, --tf, --tf-days and --sweep");
    }
    if (!flags->from.empty() && !flags->ladder.empty()) {
      throw InputError("--from and --ladder both name the start: give one");
    }
    std::vector<double> ratios;
    double tf_abs = 0.0;
    if (!flags->tf_ratio.empty()) {
      const double r = ParseRatio(flags->tf_ratio, "--tf-ratio");
      if (r < 1.0) {
        throw InputError(
            Format("--tf-ratio must be >= 1 (no transfer is faster than the minimum "
                   "time), got %g",
                   r));
      }
      ratios.push_back(r);
    } else if (!flags->tf.empty()) {
      tf_abs = ParseRatio(flags->tf, "--tf");
      if (!(tf_abs > 0.0)) throw InputError(Format("--tf must be > 0 TU, got %g", tf_abs));
    } else if (!flags->tf_days.empty()) {
      const double days = ParseRatio(flags->tf_days, "--tf-days");
      if (!(days > 0.0)) throw InputError(Format("--tf-days must be > 0, got %g", days));
      tf_abs = days / c.units.TimeUnitDays();
    } else {
      const std::size_t dots = flags->sweep.find("..");
      if (dots == std::string::npos) {
        throw InputError("--sweep must be A..B with 1 <= A < B, got '" + flags->sweep + "'");
      }
      const double a = ParseRatio(flags->sweep.substr(0, dots), "--sweep");
      const double b = ParseRatio(flags->sweep.substr(dots + 2), "--sweep");
      if (!(a >= 1.0 && b > a)) {
        throw InputError(Format("--sweep must be A..B with 1 <= A < B, got %g..%g", a, b));
      }
      if (flags->sweep_points < 2) {
        throw InputError(Format("--sweep-points must be >= 2, got %d", flags->sweep_points));
      }
      for (int k = 0; k < flags->sweep_points; ++k) {
        ratios.push_back(a + (b - a) * k / (flags->sweep_points - 1));
      }
    }
    // The minimum-time extremals to start from: --from's, the shot's, or every family of a
    // ladder's level at the case's thrust.
    std::vector<FuelStart> starts;
    if (!flags->ladder.empty()) {
      if (!flags->sweep.empty()) {
        throw InputError("--sweep follows one family: give it as --from, not --ladder");
      }
      starts = LadderStarts(flags->ladder, c);
    } else if (!flags->from.empty()) {
      const shooting::RecordedExtremal file = shooting::IndirectSolutionFromJson(
          json_io::Parse(ReadFile(flags->from), flags->from), c, flags->from);
      if (!file.IsConverged()) {
        throw InputError(flags->from + ": converged: the minimum-time extremal did not converge");
      }
      const shooting::IndirectSolution& extremal = file.solution;
      // The fuel problem has a fixed target; a free-phase extremal ends elsewhere on the halo.
      if (extremal.tau) {
        throw InputError(flags->from +
                         ": arrival: a free-phase extremal (kind halo); lt3b fuel needs the "
                         "fixed-point one (its fixed_point, or a file of --arrival point)");
      }
      if (!extremal.touches.empty()) {
        throw InputError(flags->from +
                         ": touches: the minimum-time extremal touches the altitude "
                         "bound, and the fuel problem has no bound; give the family's "
                         "unconstrained extremal (verify's indirect_unconstrained.json or scan's "
                         "scan_nN_indirect_unconstrained.json)");
      }
      starts.push_back({extremal.lambda0, extremal.tf, extremal.reintegration.n_rev, flags->from});
      std::printf("case %s from %s: N_rev %d, tf_min %.8f TU\n",
                  c.name.c_str(),
                  flags->from.c_str(),
                  extremal.reintegration.n_rev,
                  extremal.tf);
    } else {
      std::printf("== minimum-time extremal (approx, then shoot) ==\n");
      const ApproxRun run = RunApprox(c, flags->case_options.nrev, flags->approx);
      ShootOptions shoot = flags->shoot;
      shoot.family = flags->case_options.nrev;  // --nrev N: family N's fuel extremal
      const ShotExtremal shot = Shoot(c, run.solution, shoot, "approx");
      if (!shot.Succeeded()) {
        std::printf("%s: no minimum-time extremal %sto start from\n",
                    shot.solution.converged ? "not the family asked for" : "not converged",
                    shot.solution.converged ? "of that family " : "");
        return kExitRunFailed;
      }
      // The fuel problem knows no altitude bound: it starts from the unconstrained extremal.
      const shooting::IndirectSolution& start =
          shot.summary.unconstrained ? *shot.summary.unconstrained : shot.solution;
      starts.push_back({start.lambda0, start.tf, start.reintegration.n_rev, "lt3b shoot"});
    }
    // A fixed tf below a family's minimum time has no transfer of that family.
    if (tf_abs > 0.0) {
      std::vector<FuelStart> feasible;
      for (const FuelStart& s : starts) {
        if (tf_abs >= s.tf_min) feasible.push_back(s);
      }
      if (feasible.empty() && flags->ladder.empty()) {
        throw InputError(
            Format("%s must be >= the family's minimum time %.8f TU (%.4f days), got %g",
                   flags->tf.empty() ? "--tf-days" : "--tf",
                   starts.front().tf_min,
                   starts.front().tf_min * c.units.TimeUnitDays(),
                   flags->tf.empty() ? tf_abs * c.units.TimeUnitDays() : tf_abs));
      }
      if (feasible.empty()) {
        double fastest = starts.front().tf_min;
        for (const FuelStart& s : starts) fastest = std::min(fastest, s.tf_min);
        std::printf(
            "tf %.8f TU (%.4f days) lies below every family's minimum time at %g N in %s (the "
            "fastest: %.8f TU, %.4f days): a fuel transfer this fast would belong to a family "
            "the ladder has not found\n",
            tf_abs,
            tf_abs * c.units.TimeUnitDays(),
            c.spacecraft.thrust_n,
            flags->ladder.c_str(),
            fastest,
            fastest * c.units.TimeUnitDays());
        return kExitRunFailed;
      }
      starts = std::move(feasible);
    }
    const std::filesystem::path dir = flags->out.empty() ? "out/" + c.name + "-fuel" : flags->out;
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError("--out: cannot create " + dir.string() + ": " + error.message());

    const shooting::ShootingProblem problem = shooting::ShootingProblem::FromCase(c);
    const auto print_plots = [](const validation::PlotResult& plots) {
      for (const std::string& file : plots.files) std::printf("wrote %s\n", file.c_str());
      if (!plots.message.empty()) std::printf("%s\n", plots.message.c_str());
    };
    bool all = true;
    std::vector<validation::FuelFamilyResult> results;  // one per start with a fixed tf
    for (const FuelStart& start : starts) {
      // With a ladder, each family's files go to its own folder.
      const std::filesystem::path out =
          flags->ladder.empty() ? dir : dir / Format("n%d", start.n_rev);
      std::filesystem::create_directories(out);
      if (!flags->ladder.empty()) {
        std::printf("== N_rev %d from %s: tf_min %.8f TU ==\n",
                    start.n_rev,
                    start.source.c_str(),
                    start.tf_min);
      }
      std::vector<double> tfs;
      if (tf_abs > 0.0) tfs.push_back(tf_abs);
      for (const double ratio : ratios) tfs.push_back(ratio * start.tf_min);
      const auto progress = [&c, &start](const shooting::FuelSweepPoint& p) {
        std::printf("%s\n%s\n",
                    p.summary.FullReport().c_str(),
                    validation::FuelSolutionText(p.solution, c).c_str());
        if (!p.solution.converged) {
          std::printf("not converged: last eps %g, last tf %.8f TU\n",
                      p.summary.last_eps,
                      p.summary.last_tf);
        }
        if (p.other_family) {
          std::printf("left the family: the solution has N_rev %d, the family %d\n",
                      p.solution.reintegration.n_rev,
                      start.n_rev);
        }
      };
      const std::vector<shooting::FuelSweepPoint> points = shooting::SweepFuel(
          problem, start.lambda, start.tf_min, start.n_rev, tfs, shooting::FuelOptions{}, progress);
      if (flags->sweep.empty()) {
        const shooting::FuelSweepPoint& p = points.back();
        WriteFileAtomically(
            (out / "fuel.json").string(),
            json_io::Dump(validation::FuelToJson(p.solution, p.summary, c, start.source)));
        WriteFileAtomically((out / "fuel_report.md").string(),
                            validation::FuelReportMarkdown(p.solution, c));
        WriteFileAtomically((out / "fuel.csv").string(), validation::FuelSamplesCsv(p.solution));
        std::printf("wrote fuel.json, fuel_report.md, fuel.csv in %s\n", out.string().c_str());
        if (!flags->no_plots) print_plots(validation::PlotFuel(c, out.string()));
        results.push_back({start.n_rev, p});
      } else {
        const std::string table =
            validation::FuelSweepMarkdown(points, c, start.n_rev, start.tf_min, start.source);
        WriteFileAtomically((out / "fuel_sweep.md").string(), table);
        WriteFileAtomically((out / "fuel_sweep.json").string(),
                            json_io::Dump(validation::FuelSweepToJson(points, c, start.source)));
        std::printf("%s", table.c_str());
        if (!flags->no_plots) print_plots(validation::PlotFuelSweep(points, c, out.string()));
      }
      all = all && std::all_of(points.begin(), points.end(), [](const auto& p) {
              return p.solution.converged && !p.other_family;
            });
    }
    if (!flags->ladder.empty()) {
      const std::string table = validation::FuelFamiliesMarkdown(results, c, flags->ladder);
      WriteFileAtomically((dir / "fuel_families.md").string(), table);
      std::printf("%s", table.c_str());
    }
    return all ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
