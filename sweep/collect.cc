#include "sweep/collect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "validation/compare.h"
#include "validation/report_io.h"

namespace lt3b::sweep {
namespace {

namespace fs = std::filesystem;

std::string Printf(const char* format, auto... args) {
  std::string out(std::snprintf(nullptr, 0, format, args...), '\0');
  std::snprintf(out.data(), out.size() + 1, format, args...);
  return out;
}

template <typename T>
std::string Or(const std::optional<T>& value, const char* format, const char* absent) {
  return value ? Printf(format, *value) : std::string(absent);
}

std::string StatusText(TaskStatus status) {
  switch (status) {
    case TaskStatus::kDone: return "done";
    case TaskStatus::kFailed: return "failed";
    case TaskStatus::kMissing: break;
  }
  return "missing";
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string MarkdownCell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

// The fastest feasible extremal of each thrust level, by thrust.
std::vector<const Row*> FastestFeasible(const Collection& c) {
  std::map<double, const Row*> best;
  for (const Row& row : c.rows) {
    if (!row.feasible || !row.tf) continue;
    auto [it, inserted] = best.emplace(row.thrust_n, &row);
    if (!inserted && *row.tf < *it->second->tf) it->second = &row;
  }
  std::vector<const Row*> out;
  for (const auto& [thrust, row] : best) out.push_back(row);
  return out;
}

// The figures of a task's report.json. A report the strict reader refuses is read for the
// approximate figures alone, and the refusal becomes part of the row's reason, so that one odd
// file cannot hide the rest of the table: verify writes indirect.tf = 0 when the costate
// estimate fails, which ReportFromJson rejects (tf must be > 0).
void ReadReport(const std::string& path, const TaskState& state, Row* row) {
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  validation::Report report;
  try {
    report = validation::ReportFromJson(j, path);
  } catch (const InputError& e) {
    const auto field = [](const json_io::Json& object, const char* key) -> const json_io::Json* {
      if (!object.is_object()) return nullptr;
      const auto it = object.find(key);
      return it == object.end() ? nullptr : &*it;
    };
    const json_io::Json* approx = field(j, "approx");
    const json_io::Json* tf = approx ? field(*approx, "tf") : nullptr;
    const json_io::Json* n_rev = approx ? field(*approx, "n_rev") : nullptr;
    const json_io::Json* m_p = approx ? field(*approx, "m_p") : nullptr;
    if (tf && tf->is_number() && n_rev && n_rev->is_number_integer() && m_p && m_p->is_number()) {
      row->approx_tf = tf->get<double>();
      row->approx_n_rev = n_rev->get<int>();
      row->approx_m_p = m_p->get<double>();
    }
    const json_io::Json* indirect = field(j, "indirect");
    const json_io::Json* converged = indirect ? field(*indirect, "converged") : nullptr;
    if (converged && converged->is_boolean()) row->converged = converged->get<bool>();
    row->reason += std::string(row->reason.empty() ? "" : "; ") + "report.json not readable as a " +
                   "whole (" + e.what() + ")";
    return;
  }
  if (report.approx) {
    row->approx_tf = report.approx->tf;
    row->approx_n_rev = report.approx->n_rev;
    row->approx_m_p = report.approx->m_p;
  }
  if (!report.indirect) return;
  row->converged = report.indirect->converged;
  if (report.indirect->converged) {
    row->tf = report.indirect->tf;
    row->n_rev = report.indirect->n_rev;
    row->m_p = report.indirect->m_p;
    row->min_altitude_earth_km = report.indirect->min_altitude.earth_km;
    row->feasible = validation::CheckAltitudes(report.indirect->min_altitude,
                                              report.required_min_altitude_km) ==
                    validation::AltitudeStatus::kHeld;
  } else if (state.status == TaskStatus::kFailed) {
    row->reason += " (shooting: " + report.indirect->status + ")";
  }
}

}  // namespace

Collection Collect(const std::string& dir) {
  Collection c;
  c.dir = dir;
  const std::string plan_source = (fs::path(dir) / "plan.json").string();
  const json_io::Json plan = json_io::Parse(ReadFile(plan_source), plan_source);
  const json_io::Reader reader(plan, plan_source);
  if (reader.String("kind") != "sweep_plan") reader.Fail("kind", "must be \"sweep_plan\"");
  c.command = reader.String("command");
  c.hash = reader.String("hash");
  for (const json_io::Json& axis : reader.Field("axes")) {
    c.axis_names.push_back(axis.at("name").get<std::string>());
  }
  for (const json_io::Json& t : reader.Field("tasks")) {
    const json_io::Reader task(t, plan_source, "tasks[" + std::to_string(c.rows.size()) + "]");
    Row row;
    row.id = task.Integer("id");
    row.case_name = task.String("case");
    row.thrust_n = task.Number("thrust_n");
    for (const std::string& name : c.axis_names) {
      row.axes.emplace_back(name, task.Object("axes").String(name));
    }
    const TaskState state = ReadTaskState(dir, row.id);
    row.status = state.status;
    row.reason = state.reason;
    const fs::path task_dir = fs::path(dir) / "tasks" / std::to_string(row.id);
    if (state.status == TaskStatus::kMissing) {
      row.reason = "not run, or interrupted";
    } else {
      const std::string task_source = (task_dir / "task.json").string();
      const json_io::Json record = json_io::Parse(ReadFile(task_source), task_source);
      row.wall_s = json_io::Reader(record, task_source).Number("wall_s");
      const fs::path report_path = task_dir / "report.json";
      std::error_code ec;
      if (fs::exists(report_path, ec)) ReadReport(report_path.string(), state, &row);
    }
    c.rows.push_back(std::move(row));
  }
  std::sort(c.rows.begin(), c.rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(dir) / "tasks", ec)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) ++c.temporaries;
  }
  return c;
}

std::string ToCsv(const Collection& c) {
  // thrust_n is always a column (the case's level when it is not an axis), so not repeated.
  std::string out = "id,thrust_n";
  for (const std::string& name : c.axis_names) {
    if (name != "thrust_n") out += "," + name;
  }
  out +=
      ",case,status,approx_tf,approx_n_rev,approx_m_p,tf,n_rev,m_p,"
      "min_altitude_earth_km,converged,feasible,wall_s,reason\n";
  for (const Row& r : c.rows) {
    out += std::to_string(r.id) + Printf(",%.17g", r.thrust_n);
    for (const auto& [name, value] : r.axes) {
      if (name == "thrust_n") continue;
      out += ',';
      out += CsvField(value);
    }
    out += "," + CsvField(r.case_name) + "," + StatusText(r.status) +
           "," + Or(r.approx_tf, "%.17g", "") + "," + Or(r.approx_n_rev, "%d", "") + "," +
           Or(r.approx_m_p, "%.17g", "") + "," + Or(r.tf, "%.17g", "") + "," +
           Or(r.n_rev, "%d", "") + "," + Or(r.m_p, "%.17g", "") + "," +
           Or(r.min_altitude_earth_km, "%.17g", "") + "," +
           (r.converged ? (*r.converged ? "true" : "false") : "") + "," +
           (r.feasible ? "true" : "false") + "," + Or(r.wall_s, "%.3f", "") + "," +
           CsvField(r.status == TaskStatus::kDone ? "" : r.reason) + "\n";
  }
  return out;
}

std::string ToMarkdown(const Collection& c) {
  int done = 0, failed = 0, missing = 0;
  for (const Row& r : c.rows) {
    (r.status == TaskStatus::kDone ? done : r.status == TaskStatus::kFailed ? failed : missing)++;
  }
  std::string out = "# lt3b sweep: " + c.command + ", plan " + c.hash + "\n\n" +
                    Printf("%zu tasks: %d done, %d failed, %d missing", c.rows.size(), done, failed,
                           missing) +
                    (c.temporaries ? Printf(" (%d temporary directories: running, or killed)",
                                            c.temporaries)
                                   : std::string()) +
                    ". tf in TU, m_p the consumed mass fraction, altitude over the Earth in km "
                    "(the extremal's lowest); feasible: converged, above the required altitude "
                    "and outside both primaries.\n\n";
  out += "| id | thrust (N) |";
  int other_axes = 0;
  for (const std::string& name : c.axis_names) {
    if (name == "thrust_n") continue;
    out += " " + name + " |";
    ++other_axes;
  }
  out +=
      " case | status | approx tf | approx N_rev | tf | N_rev | m_p | min. altitude | converged "
      "| feasible | wall (s) |\n|---:|";
  for (int i = 0; i <= other_axes; ++i) out += "---:|";
  out += "---|---|---:|---:|---:|---:|---:|---:|---|---|---:|\n";
  for (const Row& r : c.rows) {
    out += "| " + std::to_string(r.id) + Printf(" | %g |", r.thrust_n);
    for (const auto& [name, value] : r.axes) {
      if (name == "thrust_n") continue;
      out += ' ';
      out += MarkdownCell(value);
      out += " |";
    }
    out += " " + MarkdownCell(r.case_name) + " | " + StatusText(r.status) + " | " +
           Or(r.approx_tf, "%.6f", "-") + " | " + Or(r.approx_n_rev, "%d", "-") + " | " +
           Or(r.tf, "%.8f", "-") + " | " + Or(r.n_rev, "%d", "-") + " | " +
           Or(r.m_p, "%.6f", "-") + " | " + Or(r.min_altitude_earth_km, "%.1f", "-") + " | " +
           (r.converged ? (*r.converged ? "yes" : "no") : "-") + " | " +
           (r.feasible ? "yes" : "no") + " | " + Or(r.wall_s, "%.1f", "-") + " |\n";
  }
  if (failed + missing > 0) {
    out += "\n## Failed and missing tasks\n\n";
    for (const Row& r : c.rows) {
      if (r.status == TaskStatus::kDone) continue;
      out += "- task " + std::to_string(r.id) + " (" + r.case_name + "): " + StatusText(r.status) +
             ": " + r.reason + "\n";
    }
  }
  const std::vector<const Row*> fastest = FastestFeasible(c);
  out += "\n## Fastest feasible extremal per thrust level\n\n";
  if (fastest.empty()) {
    out += "None: no task has a converged extremal above the required altitude.\n";
  } else {
    out += "| thrust (N) | tf (TU) | N_rev | m_p | T * tf (N TU) | task |\n"
           "|---:|---:|---:|---:|---:|---:|\n";
    double lo = INFINITY, hi = -INFINITY;
    for (const Row* r : fastest) {
      const double product = r->thrust_n * *r->tf;
      lo = std::min(lo, product);
      hi = std::max(hi, product);
      out += Printf("| %g | %.8f | %d | %.6f | %.4f | %d |\n",
                    r->thrust_n,
                    *r->tf,
                    *r->n_rev,
                    *r->m_p,
                    product,
                    r->id);
    }
    out += Printf("\nT * tf over these levels: %.4f to %.4f N TU (the largest %.1f %% above the "
                  "smallest); a constant product would mean tf proportional to 1 / T.\n",
                  lo,
                  hi,
                  100.0 * (hi - lo) / lo);
  }
  return out;
}

validation::PlotResult PlotTrades(const Collection& c, const validation::PlotOptions& options) {
  using validation::GnuplotQuoted;
  // One line per task with figures, then (index 1) the fastest feasible per level; NaN is
  // gnuplot's missing point.
  auto value = [](const auto& v) { return v ? Printf("%.10g", static_cast<double>(*v)) : "NaN"; };
  auto product = [](double thrust, const std::optional<double>& tf) {
    return tf ? Printf("%.10g", thrust * *tf) : std::string("NaN");
  };
  std::string data =
      "# lt3b sweep trade data: thrust [N], approx tf [TU], extremal tf [TU], T*approx tf, "
      "T*tf [N TU], approx m_p, m_p, N_rev, task id\n";
  int points = 0;
  for (const Row& r : c.rows) {
    if (!r.approx_tf && !r.tf) continue;
    ++points;
    data += Printf("%.10g ", r.thrust_n) + value(r.approx_tf) + " " + value(r.tf) + " " +
            product(r.thrust_n, r.approx_tf) + " " + product(r.thrust_n, r.tf) + " " +
            value(r.approx_m_p) + " " +
            value(r.m_p) + " " + value(r.n_rev) + " " + std::to_string(r.id) + "\n";
  }
  validation::PlotResult result;
  if (points == 0) {
    result.message = "no task with figures: trade plots skipped";
    return result;
  }
  data += "\n\n# index 1: the fastest feasible extremal per level: thrust, tf, N_rev, T*tf\n";
  const std::vector<const Row*> fastest = FastestFeasible(c);
  for (const Row* r : fastest) {
    data += Printf("%.10g %.10g %d %.10g\n", r->thrust_n, *r->tf, *r->n_rev, r->thrust_n * *r->tf);
  }
  if (fastest.empty()) data += "NaN NaN NaN NaN\n";

  const std::string file = GnuplotQuoted("trade.dat");
  // Labelled tics over the thrust range (0.5, 50] N and the flight times it gives: a log axis
  // spanning less than a decade would otherwise label one value.
  const std::string kThrustTics = "set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)\n";
  const std::string kLogTics =
      kThrustTics + "set ytics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50)\n";
  const std::string extremal = "lt 1 pt 7 ps 1.3 title 'extremal (converged)'";
  const std::string approx = "lt 2 pt 6 ps 1.3 title 'approximate'";
  struct Figure {
    const char* name;
    int width, height;
    std::string commands;
  };
  const std::vector<Figure> figures = {
      {"trade_tf",
       1300,
       600,
       "set multiplot layout 1,2 title 'lt3b sweep: flight time against thrust'\n"
       "set grid\nset logscale xy\nset key top right box opaque\n"
       // Tight to the data with a margin: a log axis otherwise widens to whole decades.
       "set autoscale fix\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n" + kLogTics +
       "set xlabel 'thrust T [N]'\nset ylabel 't_f [TU]'\n"
       "plot " + file + " index 0 using 1:3 with points " + extremal + ", " + file +
           " index 0 using 1:2 with points " + approx + ", " + file +
           " index 1 using 1:2 with linespoints lt 3 pt 5 title 'fastest feasible'\n"
           "unset logscale y\nset ytics autofreq\nset ylabel 'T t_f [N TU]'\n"
           "plot " + file + " index 0 using 1:5 with points " + extremal + ", " + file +
           " index 0 using 1:4 with points " + approx + ", " + file +
           " index 1 using 1:4 with linespoints lt 3 pt 5 title 'fastest feasible'\n"
           "unset multiplot\n"},
      {"trade_propellant",
       1000,
       600,
       "set title 'lt3b sweep: propellant against thrust'\nset grid\nset logscale x\n" +
           kThrustTics + "set autoscale xfix\nset offsets graph 0.05, graph 0.05, 0, 0\n" +
       "set key top left box opaque\nset xlabel 'thrust T [N]'\n"
       "set ylabel 'propellant m_p (fraction of the initial mass)'\n"
       "plot " + file + " index 0 using 1:7 with points " + extremal + ", " + file +
           " index 0 using 1:6 with points " + approx + "\n"},
      {"trade_fastest",
       1000,
       600,
       "set title 'lt3b sweep: the fastest feasible extremal per thrust level'\nset grid\n"
       "set logscale xy\nset key top right box opaque\nset xlabel 'thrust T [N]'\n"
       "set ylabel 't_f [TU]'\nset autoscale fix\n" + kLogTics +
       "set offsets graph 0.05, graph 0.1, graph 0.2, graph 0.05\n"
       "plot " + file + " index 1 using 1:2 with linespoints lt 3 pt 5 ps 1.3 title "
       "'fastest feasible extremal', " + file +
           " index 1 using 1:2:(sprintf('N_{rev} %d', $3)) with labels offset 0,1.2 notitle\n"}};
  validation::GnuplotJob job;
  std::string script =
      "# lt3b sweep trade plots, run in this directory as gnuplot trade.gp. Each image is "
      "written as NAME.tmp, which lt3b renames\n# once gnuplot has succeeded.\n"
      "set encoding utf8\n";
  for (const Figure& figure : figures) {
    for (const auto& [extension, terminal] : validation::ImageTerminals(options)) {
      const std::string image = std::string(figure.name) + "." + extension;
      job.images.push_back(image);
      script += "\nreset\nset terminal " + terminal +
                Printf(" size %d,%d", figure.width, figure.height) + "\nset output " +
                GnuplotQuoted(image + ".tmp") + "\n" + figure.commands + "unset output\n";
    }
  }
  job.files = {{"trade.dat", data}, {"trade.gp", script}};
  job.script_file = "trade.gp";
  return validation::RunGnuplot(job, c.dir, options);
}

}  // namespace lt3b::sweep
