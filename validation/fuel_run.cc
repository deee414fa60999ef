// The fuel runner (fuel_run.h): the starts read and judged, the flight times of each family, the
// homotopies and their files.

#include "validation/fuel_run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "validation/fuel_report.h"
#include "validation/ladder.h"

namespace lt3b::validation {
namespace {

namespace fs = std::filesystem;

// A minimum-time extremal without the bound to start the fuel homotopy from.
struct FuelStart {
  indirect::Costate lambda;
  double tf_min = 0.0;
  int n_rev = 0;
  std::string source;
};

FuelStart StartOf(const shooting::IndirectSolution& e, const std::string& source) {
  return {e.lambda0, e.tf, e.reintegration.n_rev, source};
}

// A start given alone (a file's, or the caller's): converged, of the fixed point, no touches.
// name leads the messages: the file's path, or the field.
void CheckStart(const shooting::IndirectSolution& e, bool converged, const std::string& name) {
  if (!converged) {
    throw InputError(name + ": converged: the minimum-time extremal did not converge");
  }
  // The fuel problem has a fixed target; a free-phase extremal ends elsewhere on the halo.
  if (e.tau) {
    throw InputError(name +
                     ": arrival: a free-phase extremal (kind halo); the fuel problem needs the "
                     "fixed-point one (its fixed_point, or one shot with the arrival point)");
  }
  if (!e.touches.empty()) {
    throw InputError(name +
                     ": touches: the minimum-time extremal touches the altitude bound, and the "
                     "fuel problem has no bound; give the family's unconstrained extremal "
                     "(verify's indirect_unconstrained.json or scan's "
                     "scan_nN_indirect_unconstrained.json)");
  }
}

// The families of a ladder's level at c's thrust: each row's extremal without the bound, read
// back (and re-integrated) from its file, one per N_rev (the start file's family beside the
// window's is the same family).
std::vector<FuelStart> LadderStarts(const cr3bp::Case& c, const FuelRunOptions& options) {
  const fs::path dir = options.ladder;
  const std::string path = (dir / "ladder.json").string();
  std::vector<FuelStart> starts;
  for (const LadderRow& row : ReadLadderFile(path).rows) {
    if (std::abs(row.thrust_n - c.spacecraft.thrust_n) > 1e-9 * row.thrust_n || !row.converged ||
        row.unconstrained_file.empty()) {
      continue;
    }
    const std::string family = (dir / row.unconstrained_file).string();
    const shooting::RecordedExtremal e =
        shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(family), family), c, family);
    if (!e.IsConverged() || !e.solution.converged || !e.solution.touches.empty()) continue;
    const bool known = std::any_of(starts.begin(), starts.end(), [&](const FuelStart& s) {
      return s.n_rev == e.solution.reintegration.n_rev;
    });
    if (!known) starts.push_back(StartOf(e.solution, family));
  }
  if (starts.empty()) {
    throw InputError(Format("%s: %s has no converged family at the case's thrust %g N",
                            options.ladder_field.c_str(),
                            path.c_str(),
                            c.spacecraft.thrust_n));
  }
  return starts;
}

void Report(const FuelRunOptions& options, const std::string& line) {
  if (options.report) options.report(line);
}

std::vector<FuelStart> Starts(const cr3bp::Case& c, const FuelRunOptions& options) {
  if (!options.ladder.empty()) return LadderStarts(c, options);
  if (options.extremal) {
    CheckStart(*options.extremal, options.extremal->converged, options.extremal_field);
    return {StartOf(*options.extremal, options.extremal_source)};
  }
  const shooting::RecordedExtremal file = shooting::IndirectSolutionFromJson(
      json_io::Parse(ReadFile(options.from), options.from), c, options.from);
  CheckStart(file.solution, file.IsConverged(), options.from);
  Report(options,
         Format("case %s from %s: N_rev %d, tf_min %.8f TU",
                c.name.c_str(),
                options.from.c_str(),
                file.solution.reintegration.n_rev,
                file.solution.tf));
  return {StartOf(file.solution, options.from)};
}

// The fixed tf asked, in TU (0 for ratios).
double FixedTf(const cr3bp::Case& c, const FuelRunOptions& options) {
  if (options.tf) return *options.tf;
  if (options.tf_days) return *options.tf_days / c.units.TimeUnitDays();
  return 0.0;
}

// The starts whose family reaches the fixed tf tf_abs (all of them for ratios). With one start
// and none left that is bad input; with a ladder's, the caller's kBelowEveryFamily.
std::vector<FuelStart> Feasible(const cr3bp::Case& c,
                                const FuelRunOptions& options,
                                std::vector<FuelStart> starts,
                                double tf_abs) {
  if (tf_abs == 0.0) return starts;
  std::vector<FuelStart> feasible;
  for (const FuelStart& s : starts) {
    if (tf_abs >= s.tf_min) feasible.push_back(s);
  }
  if (feasible.empty() && options.ladder.empty()) {
    const double days = c.units.TimeUnitDays();
    throw InputError(Format("%s must be >= the family's minimum time %.8f TU (%.4f days), got %g",
                            options.tf ? options.tf_field.c_str() : options.tf_days_field.c_str(),
                            starts.front().tf_min,
                            starts.front().tf_min * days,
                            options.tf ? *options.tf : *options.tf_days));
  }
  return feasible;
}

std::string BelowEveryFamily(const cr3bp::Case& c,
                             const FuelRunOptions& options,
                             const std::vector<FuelStart>& starts,
                             double tf_abs) {
  double fastest = starts.front().tf_min;
  for (const FuelStart& s : starts) fastest = std::min(fastest, s.tf_min);
  const double days = c.units.TimeUnitDays();
  return Format(
      "tf %.8f TU (%.4f days) lies below every family's minimum time at %g N in %s (the "
      "fastest: %.8f TU, %.4f days): a fuel transfer this fast would belong to a family the "
      "ladder has not found",
      tf_abs,
      tf_abs * days,
      c.spacecraft.thrust_n,
      options.ladder.c_str(),
      fastest,
      fastest * days);
}

void CreateDirectory(const fs::path& dir, const FuelRunOptions& options) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) {
    throw InputError(options.out_field + ": cannot create " + dir.string() + ": " +
                     error.message());
  }
}

FuelRunStatus StatusOf(const shooting::FuelSweepPoint& p) {
  if (!p.solution.converged) return FuelRunStatus::kNotConverged;
  return p.other_family ? FuelRunStatus::kOtherFamily : FuelRunStatus::kConverged;
}

// Each point's lines as it ends.
void ReportPoint(const cr3bp::Case& c,
                 const FuelRunOptions& options,
                 int family_n_rev,
                 const shooting::FuelSweepPoint& p) {
  Report(options, p.summary.FullReport());
  Report(options, FuelSolutionText(p.solution, c));
  if (!p.solution.converged) {
    Report(
        options,
        Format(
            "not converged: last eps %g, last tf %.8f TU", p.summary.last_eps, p.summary.last_tf));
  }
  if (p.other_family) {
    Report(options,
           Format("left the family: the solution has N_rev %d, the family %d",
                  p.solution.reintegration.n_rev,
                  family_n_rev));
  }
}

// Writes name in dir and notes its path.
void Write(const fs::path& dir,
           const std::string& name,
           const std::string& text,
           std::vector<std::string>* files) {
  const std::string path = (dir / name).string();
  WriteFileAtomically(path, text);
  files->push_back(path);
}

void NotePlots(const FuelRunOptions& options, const PlotResult& plots, FuelFamilyRun* run) {
  for (const std::string& file : plots.files) {
    Report(options, "wrote " + file);
    run->files.push_back(file);
  }
  if (!plots.message.empty()) Report(options, plots.message);
}

// The family's files in dir: the fixed tf's solution, or the sweep's table and points.
void WriteFamily(const cr3bp::Case& c,
                 const FuelRunOptions& options,
                 const fs::path& dir,
                 FuelFamilyRun* run) {
  if (!options.sweep) {
    const shooting::FuelSweepPoint& p = run->points.back();
    Write(dir,
          "fuel.json",
          json_io::Dump(FuelToJson(p.solution, p.summary, c, run->source)),
          &run->files);
    Write(dir, "fuel_report.md", FuelReportMarkdown(p.solution, c), &run->files);
    Write(dir, "fuel.csv", FuelSamplesCsv(p.solution), &run->files);
    Report(options, "wrote fuel.json, fuel_report.md, fuel.csv in " + dir.string());
    if (options.plots) NotePlots(options, PlotFuel(c, dir.string()), run);
    return;
  }
  const std::string table = FuelSweepMarkdown(run->points, c, run->n_rev, run->tf_min, run->source);
  Write(dir, "fuel_sweep.md", table, &run->files);
  Write(dir,
        "fuel_sweep.json",
        json_io::Dump(FuelSweepToJson(run->points, c, run->source)),
        &run->files);
  // The table ends in a newline; a report line has none.
  Report(options, table.substr(0, table.size() - 1));
  if (options.plots) NotePlots(options, PlotFuelSweep(run->points, c, dir.string()), run);
}

// One family's homotopies at its tfs (tf_abs, or the ratios of its tf_min) and its files.
FuelFamilyRun RunFamily(const cr3bp::Case& c,
                        const FuelRunOptions& options,
                        const FuelStart& start,
                        double tf_abs) {
  FuelFamilyRun run;
  run.n_rev = start.n_rev;
  run.source = start.source;
  run.tf_min = start.tf_min;
  // With a ladder, each family's files go to its own folder.
  const fs::path dir = options.ladder.empty() ? fs::path(options.out)
                                              : fs::path(options.out) / Format("n%d", start.n_rev);
  CreateDirectory(dir, options);
  if (!options.ladder.empty()) {
    Report(options,
           Format("== N_rev %d from %s: tf_min %.8f TU ==",
                  start.n_rev,
                  start.source.c_str(),
                  start.tf_min));
  }
  std::vector<double> tfs;
  if (tf_abs > 0.0) tfs.push_back(tf_abs);
  if (options.tf_ratio) tfs.push_back(*options.tf_ratio * start.tf_min);
  if (options.sweep) {
    const auto [a, b] = *options.sweep;
    for (int k = 0; k < options.sweep_points; ++k) {
      tfs.push_back((a + (b - a) * k / (options.sweep_points - 1)) * start.tf_min);
    }
  }
  shooting::FuelOptions fuel = options.fuel;
  fuel.progress = {};
  if (options.progress) {
    fuel.progress = [&options, n_rev = start.n_rev](const shooting::FuelStep& step) {
      options.progress(Format("N_rev %d: %s", n_rev, step.ToText().c_str()));
    };
  }
  run.points = shooting::SweepFuel(
      shooting::ShootingProblem::FromCase(c),
      start.lambda,
      start.tf_min,
      start.n_rev,
      tfs,
      fuel,
      [&](const shooting::FuelSweepPoint& p) { ReportPoint(c, options, start.n_rev, p); });
  run.status = StatusOf(run.points.back());
  WriteFamily(c, options, dir, &run);
  return run;
}

}  // namespace

std::string_view ToString(FuelRunStatus status) {
  switch (status) {
    case FuelRunStatus::kConverged:
      return "converged";
    case FuelRunStatus::kNotConverged:
      return "not converged";
    case FuelRunStatus::kOtherFamily:
      return "other family";
    case FuelRunStatus::kBelowEveryFamily:
      return "below every family";
  }
  return "unknown";
}

void FuelRunOptions::ValidateFlightTime() const {
  const int given = tf_ratio.has_value() + tf.has_value() + tf_days.has_value() + sweep.has_value();
  if (given != 1) {
    throw InputError(Format("fuel needs exactly one of %s, %s, %s and %s",
                            tf_ratio_field.c_str(),
                            tf_field.c_str(),
                            tf_days_field.c_str(),
                            sweep_field.c_str()));
  }
  if (tf_ratio && !(std::isfinite(*tf_ratio) && *tf_ratio >= 1.0)) {
    throw InputError(Format("%s must be >= 1 (no transfer is faster than the minimum time), got %g",
                            tf_ratio_field.c_str(),
                            *tf_ratio));
  }
  if (tf && !(std::isfinite(*tf) && *tf > 0.0)) {
    throw InputError(Format("%s must be > 0 TU, got %g", tf_field.c_str(), *tf));
  }
  if (tf_days && !(std::isfinite(*tf_days) && *tf_days > 0.0)) {
    throw InputError(Format("%s must be > 0, got %g", tf_days_field.c_str(), *tf_days));
  }
  if (sweep) {
    const auto [a, b] = *sweep;
    if (!(a >= 1.0 && b > a && std::isfinite(b))) {
      throw InputError(
          Format("%s must be A..B with 1 <= A < B, got %g..%g", sweep_field.c_str(), a, b));
    }
    if (sweep_points < 2) {
      throw InputError(Format("%s must be >= 2, got %d", sweep_points_field.c_str(), sweep_points));
    }
  }
}

void FuelRunOptions::Validate() const {
  std::vector<const std::string*> given;
  if (!from.empty()) given.push_back(&from_field);
  if (!ladder.empty()) given.push_back(&ladder_field);
  if (extremal) given.push_back(&extremal_field);
  if (given.empty()) {
    // A caller may give the file and the extremal one name (Python's start).
    std::vector<std::string> names = {from_field, ladder_field};
    if (extremal_field != from_field) names.push_back(extremal_field);
    std::string list = names.front();
    for (std::size_t k = 1; k < names.size(); ++k) {
      list += (k + 1 == names.size() ? " or " : ", ") + names[k];
    }
    throw InputError("fuel needs a start: " + list);
  }
  if (given.size() > 1) {
    throw InputError(
        Format("%s and %s both name the start: give one", given[0]->c_str(), given[1]->c_str()));
  }
  ValidateFlightTime();
  if (sweep && !ladder.empty()) {
    throw InputError(Format("%s follows one family: give it as %s, not %s",
                            sweep_field.c_str(),
                            from_field.c_str(),
                            ladder_field.c_str()));
  }
  if (out.empty()) throw InputError(out_field + " must name the output directory");
  if (!(fuel.max_wall_s > 0.0)) {
    throw InputError(homotopy_max_s_field + Format(" must be > 0 s, got %g", fuel.max_wall_s));
  }
  std::string error;
  if (!fuel.IsValid(&error)) throw InputError(error);
}

FuelRunSummary RunFuel(const cr3bp::Case& c, const FuelRunOptions& options) {
  options.Validate();
  const double tf_abs = FixedTf(c, options);
  const std::vector<FuelStart> all = Starts(c, options);
  const std::vector<FuelStart> starts = Feasible(c, options, all, tf_abs);
  FuelRunSummary summary;
  if (starts.empty()) {
    summary.status = FuelRunStatus::kBelowEveryFamily;
    summary.message = BelowEveryFamily(c, options, all, tf_abs);
    Report(options, summary.message);
    return summary;
  }
  CreateDirectory(options.out, options);
  summary.status = FuelRunStatus::kConverged;
  for (const FuelStart& start : starts) {
    summary.families.push_back(RunFamily(c, options, start, tf_abs));
    const FuelFamilyRun& run = summary.families.back();
    if (summary.status == FuelRunStatus::kConverged && run.status != FuelRunStatus::kConverged) {
      summary.status = run.status;
      summary.message = Format("N_rev %d: %s (%s)",
                               run.n_rev,
                               std::string(ToString(run.status)).c_str(),
                               run.points.back().summary.message.c_str());
    }
  }
  if (!options.ladder.empty()) {
    const std::string table = FuelFamiliesMarkdown(summary.families, c, options.ladder);
    Write(options.out, "fuel_families.md", table, &summary.files);
    Report(options, table.substr(0, table.size() - 1));
  }
  return summary;
}

}  // namespace lt3b::validation
