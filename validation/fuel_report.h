#ifndef LT3B_VALIDATION_FUEL_REPORT_H_
#define LT3B_VALIDATION_FUEL_REPORT_H_

// The files, report and figures of a minimum-fuel solution (fuel.json, fuel_report.md, fuel.csv,
// fuel_*.png) and of a propellant-versus-tf sweep (fuel_sweep.{md,json,dat,png}); the file's
// fields are shooting/README.md's ("Minimum fuel", the file).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "shooting/fuel_shooting.h"
#include "validation/fuel_run.h"
#include "validation/plot.h"

namespace lt3b::validation {

// fuel.json; source names the minimum-time extremal the homotopy started from.
nlohmann::json FuelToJson(const shooting::FuelSolution& s,
                          const shooting::FuelSummary& summary,
                          const cr3bp::Case& c,
                          const std::string& source);
// fuel_report.md: the minimum-time and minimum-fuel rows, every burn and coast with its duration.
std::string FuelReportMarkdown(const shooting::FuelSolution& s, const cr3bp::Case& c);
// fuel.csv: t, state, m, u, S at the re-integration's accepted steps.
std::string FuelSamplesCsv(const shooting::FuelSolution& s);
// Two lines on a solution, for progress.
std::string FuelSolutionText(const shooting::FuelSolution& s, const cr3bp::Case& c);
// fuel_throttle.png, fuel_trajectory.png and fuel_mass.png from fuel.csv in dir (fuel.gp beside).
PlotResult PlotFuel(const cr3bp::Case& c, const std::string& dir);

// fuel_families.md (`lt3b fuel --ladder`): one fixed tf solved from each family of a ladder's
// level (each run's last point), a row per family, the least propellant among the converged ones
// in bold.
std::string FuelFamiliesMarkdown(const std::vector<FuelFamilyRun>& runs,
                                 const cr3bp::Case& c,
                                 const std::string& ladder_dir);

// fuel_sweep.md: a row per point, under a heading that names the family.
std::string FuelSweepMarkdown(const std::vector<shooting::FuelSweepPoint>& points,
                              const cr3bp::Case& c,
                              int family_n_rev,
                              double tf_min,
                              const std::string& source);
// fuel_sweep.json: {"points": [a fuel.json per point]}.
nlohmann::json FuelSweepToJson(const std::vector<shooting::FuelSweepPoint>& points,
                               const cr3bp::Case& c,
                               const std::string& source);
// fuel_sweep.png (m_p against tf / tf_min over the family's converged points), with
// fuel_sweep.dat and fuel_sweep.gp, in dir.
PlotResult PlotFuelSweep(const std::vector<shooting::FuelSweepPoint>& points,
                         const cr3bp::Case& c,
                         const std::string& dir);

// fuel.json read back (kind "fuel", case c): its costates, tf and smoothing, and the extremal
// integrated again from them by the rule the file states (shooting::ReintegrateFuel at
// reintegration's tolerance). InputError names the file and the field.
struct FuelFile {
  indirect::Costate lambda0 = indirect::Costate::Zero();
  double tf = 0.0;
  double eps = 0.0;
  bool converged = false;
  shooting::FuelReintegration reintegration;
};
FuelFile ReadFuelFile(
    const nlohmann::json& document,
    const std::string& source,
    const cr3bp::Case& c,
    const cr3bp::IntegratorOptions& reintegration = shooting::FuelOptions{}.reintegration);
// A fuel re-integration's accepted steps as a trajectory: thrust u alpha, so that its norm is the
// throttle.
cr3bp::Trajectory FuelTrajectory(const std::vector<indirect::FuelSample>& samples);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_FUEL_REPORT_H_
