#ifndef LT3B_SWEEP_COLLECT_H_
#define LT3B_SWEEP_COLLECT_H_

// `lt3b sweep collect DIR`: one table of every task of a sweep and its trade plots.
//
//   sweep.csv   one row per task: id, thrust_n, the other axes, case, status, the command's
//               figures (below), converged, feasible, wall_s, reason; an absent figure is an
//               empty field; a repaired task's status is "repaired"
//   sweep.md    the same as a Markdown table, the failed and missing tasks with their reasons,
//               the fastest feasible extremal per thrust level and T * tf across the levels
//   trade_tf.{png,svg}          extremal and approximate tf against thrust (log-log), with
//                               T * tf beside it
//   trade_propellant.{png,svg}  m_p (extremal and approximate) against thrust
//   trade_fastest.{png,svg}     the fastest feasible extremal per level, labelled with its N_rev
//                               (and "by continuation" where a repair reached it); in trade_tf
//                               the repaired extremals are a series of their own
//   trade.dat, trade.gp         the data and the gnuplot script of the three
//
// Each command's figures come from the file its task writes (sweep::ResultFile), read through
// the fields named here only, so that fields added to those files later do not disturb it:
//   verify  report.json (validation/report_io.h): approx tf, N_rev, m_p; the extremal's tf, N_rev,
//           m_p, minimum altitude and touches of the altitude bound (the constrained extremal
//           when the bound changed it), its route (the record's method), and the same family's
//           tf and minimum altitude without the bound; a run that produced no extremal says so
//           (no_extremal) and its reason joins the row's. A failed task with a done repair
//           (sweep/runner.h, RepairTasks) takes the repair's report.json: status "repaired",
//           the source level's task beside its route.
//   scan    scan.json (app/scan_command.cc): one row per task, not per family, so that the table
//           stays a table of tasks (ids, status, wall, reason) and its trade plots compare
//           levels: the fastest feasible family of the task's range (its tf, N_rev, m_p, minimum
//           altitude, and the approximate guide that reached it, when one did), the count of
//           families reached and of counts asked. Each task's scan.md holds the families.
//   fuel    fuel.json (app/fuel_command.cc): tf, tf / tf_min, N_rev, m_p, the minimum-time m_p at
//           the family's tf_min, the count of switches, the minimum altitude, converged.
// The axes come from DIR/plan.json, the wall time from the task's task.json. "feasible":
// converged, above the required minimum altitude over the Earth and outside both primaries
// (validation::CheckAltitudes); for scan the required altitude is the one scan.json records, for
// fuel only the surfaces (the fuel problem knows no altitude bound).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sweep/runner.h"
#include "validation/plot.h"

namespace lt3b::sweep {

struct Row {
  int id = 0;
  std::vector<std::pair<std::string, std::string>> axes;
  std::string case_name;
  double thrust_n = 0.0;
  TaskStatus status = TaskStatus::kMissing;
  std::string reason;  // failed: the status's reason; missing: "not run" or "running or killed"
  std::optional<double> approx_tf;  // TU
  std::optional<int> approx_n_rev;
  std::optional<double> approx_m_p;
  std::optional<double> tf;  // the extremal's, TU
  std::optional<int> n_rev;
  std::optional<double> m_p;
  std::optional<double> min_altitude_earth_km;
  std::optional<bool> converged;
  bool feasible = false;
  std::optional<double> wall_s;
  // verify: the extremal's touches of the altitude bound; the family's extremal without the
  // bound, when the bound changed it.
  std::optional<int> touches;
  std::optional<double> unconstrained_tf;
  std::optional<double> unconstrained_min_altitude_earth_km;
  // scan: the distinct families reached, and the revolution counts the range asked for.
  std::optional<int> families;
  std::optional<int> counts;
  // verify: how the extremal was reached, its record's method ("direct + altitude-bound
  // continuation", "thrust continuation from 10 N", ...; empty in reports written before it was
  // recorded). A failed task whose repair is done (DIR/repairs/<id>/, sweep/runner.h) is repaired:
  // its figures, route and feasibility are the repair's, source_task the level it came from,
  // reason still the direct route's failure; wall_s the task's and the repair's together.
  std::optional<std::string> route;
  bool repaired = false;
  std::optional<int> source_task;
  // fuel: tf / tf_min, the switches of the throttle, the minimum-time m_p at tf_min.
  std::optional<double> tf_ratio;
  std::optional<int> switches;
  std::optional<double> min_time_m_p;
};

struct Collection {
  std::string dir;
  std::string command;
  std::string hash;
  std::vector<std::string> axis_names;
  std::vector<Row> rows;  // by id
  int temporaries = 0;    // tasks/.<id>.tmp.* directories: tasks running now or left by a kill
};

// Throws InputError, naming the file and the field, when dir has no readable plan.json or a
// task's result file (sweep::ResultFile) lacks or mistypes a field the row needs.
Collection Collect(const std::string& dir);

std::string ToCsv(const Collection& collection);
std::string ToMarkdown(const Collection& collection);
// The three trade plots in collection.dir (nothing without gnuplot, or with no figures).
validation::PlotResult PlotTrades(const Collection& collection,
                                  const validation::PlotOptions& options = {});

}  // namespace lt3b::sweep

#endif  // LT3B_SWEEP_COLLECT_H_
