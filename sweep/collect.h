#ifndef LT3B_SWEEP_COLLECT_H_
#define LT3B_SWEEP_COLLECT_H_

// `lt3b sweep collect DIR`: one table of every task of a sweep and its trade plots.
//
//   sweep.csv   one row per task: id, thrust_n, the other axes, case, status, approx_tf, approx_n_rev,
//               approx_m_p, tf, n_rev, m_p, min_altitude_earth_km, converged, feasible, wall_s,
//               reason; an absent figure is an empty field
//   sweep.md    the same as a Markdown table, the failed and missing tasks with their reasons,
//               the fastest feasible extremal per thrust level and T * tf across the levels
//   trade_tf.{png,svg}          extremal and approximate tf against thrust (log-log), with
//                               T * tf beside it
//   trade_propellant.{png,svg}  m_p (extremal and approximate) against thrust
//   trade_fastest.{png,svg}     the fastest feasible extremal per level, labelled with its N_rev
//   trade.dat, trade.gp         the data and the gnuplot script of the three
//
// The figures come from each task's report.json (validation/report_io.h; verify writes it), the
// axes from DIR/plan.json, the wall time from the task's task.json. "feasible": converged and
// above the required minimum altitude over the Earth, and outside both primaries
// (validation::CheckAltitudes).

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
};

struct Collection {
  std::string dir;
  std::string command;
  std::string hash;
  std::vector<std::string> axis_names;
  std::vector<Row> rows;  // by id
  int temporaries = 0;    // tasks/.<id>.tmp.* directories: tasks running now or left by a kill
};

// Throws InputError when dir has no readable plan.json, or a done task's report.json is broken.
Collection Collect(const std::string& dir);

std::string ToCsv(const Collection& collection);
std::string ToMarkdown(const Collection& collection);
// The three trade plots in collection.dir (nothing without gnuplot, or with no figures).
validation::PlotResult PlotTrades(const Collection& collection,
                                  const validation::PlotOptions& options = {});

}  // namespace lt3b::sweep

#endif  // LT3B_SWEEP_COLLECT_H_
