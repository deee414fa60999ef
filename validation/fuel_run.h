#ifndef LT3B_VALIDATION_FUEL_RUN_H_
#define LT3B_VALIDATION_FUEL_RUN_H_

// `lt3b fuel` and the Python module's fuel(): the minimum-fuel homotopy (shooting/fuel_shooting.h)
// from minimum-time extremals, at one fixed tf or over a sweep of tf ratios, with its files
// (validation/fuel_report.h).
// 1. The starts: an indirect file's extremal, an extremal already shot, or every family of a
//    ladder's level at the case's thrust (`lt3b ladder --out DIR`, one per N_rev), each converged,
//    without touches (the fuel problem has no altitude bound) and of a fixed arrival point.
// 2. A fixed tf below a family's minimum time has no transfer of that family: the family is
//    dropped; with one start that is bad input, with a ladder's kBelowEveryFamily when none is
//    left.
// 3. Per family shooting::SweepFuel over its tfs, then its files in out (with a ladder in
//    out/n<N_rev>/): fuel.json, fuel_report.md, fuel.csv and fuel_*.png at a fixed tf,
//    fuel_sweep.{md,json} and fuel_sweep.png for a sweep; with a ladder fuel_families.md in out.
// Bad input is an InputError naming the field, raised before any homotopy runs or file is written.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/case.h"
#include "shooting/fuel_shooting.h"

namespace lt3b::validation {

struct FuelRunOptions {
  // The start, exactly one of: a minimum-time indirect file (`lt3b shoot --out`), a ladder's
  // directory (its ladder.json and families' files), or an extremal already shot, whose source
  // names it in the files.
  std::string from;
  std::string ladder;
  std::optional<shooting::IndirectSolution> extremal;
  std::string extremal_source;
  // The flight time, exactly one of: a multiple of each family's minimum time (>= 1), tf in TU or
  // in days (> 0), or the ratios sweep[0]..sweep[1] (1 <= A < B) at sweep_points (>= 2) evenly
  // spaced points, one family's (from or extremal, not a ladder).
  std::optional<double> tf_ratio;
  std::optional<double> tf;
  std::optional<double> tf_days;
  std::optional<std::array<double, 2>> sweep;
  int sweep_points = 6;
  std::string out;    // the directory of the files, created if absent
  bool plots = true;  // the gnuplot figures beside the files
  // The homotopy's settings; its progress is set by RunFuel from progress below.
  shooting::FuelOptions fuel;
  // One line at a time: report the starts, each family's points and the files written (`lt3b
  // fuel`'s stdout); progress each accepted step of the homotopy (shooting::FuelStep::ToText
  // after the family's N_rev, its stderr). Either may be unset.
  std::function<void(const std::string&)> report;
  std::function<void(const std::string&)> progress;
  // The names InputError gives the fields (the command line's "--tf-ratio", ...).
  std::string from_field = "from";
  std::string ladder_field = "ladder";
  std::string extremal_field = "extremal";
  std::string tf_ratio_field = "tf_ratio";
  std::string tf_field = "tf";
  std::string tf_days_field = "tf_days";
  std::string sweep_field = "sweep";
  std::string sweep_points_field = "sweep_points";
  std::string out_field = "out";
  std::string homotopy_max_s_field = "homotopy_max_s";  // fuel.max_wall_s, per homotopy

  // InputError naming the field: the flight time alone (for a caller that checks it before it
  // shoots the start), and the whole (the start given once, the flight time, out, and fuel's
  // own IsValid).
  void ValidateFlightTime() const;
  void Validate() const;
};

enum class FuelRunStatus {
  kConverged,         // every point asked converged on its family (the bang-bang re-integration)
  kNotConverged,      // a homotopy stalled or missed the target: its point says where
  kOtherFamily,       // a point converged on another revolution count than its family's
  kBelowEveryFamily,  // the fixed tf is below every family's minimum time: nothing run or written
};
std::string_view ToString(FuelRunStatus status);

// One family's homotopies.
struct FuelFamilyRun {
  int n_rev = 0;
  std::string source;  // the minimum-time extremal's file (or the caller's source)
  double tf_min = 0.0;
  // shooting::SweepFuel's: one per tf asked, up to the first that did not converge on the family.
  std::vector<shooting::FuelSweepPoint> points;
  FuelRunStatus status = FuelRunStatus::kNotConverged;  // of the last point
  std::vector<std::string> files;                       // the paths written, plots included
};

struct FuelRunSummary {
  // kConverged when every family is; else the first family's other status, or kBelowEveryFamily.
  FuelRunStatus status = FuelRunStatus::kNotConverged;
  std::vector<FuelFamilyRun> families;  // in the start's order (a ladder's by its rows)
  std::vector<std::string> files;       // fuel_families.md with a ladder
  std::string message;                  // why, when not kConverged

  bool IsSolutionUsable() const { return status == FuelRunStatus::kConverged; }
};

// Runs the homotopies of options on case c (its thrust picks a ladder's level).
FuelRunSummary RunFuel(const cr3bp::Case& c, const FuelRunOptions& options);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_FUEL_RUN_H_
