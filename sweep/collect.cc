#include "sweep/collect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <type_traits>

#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "validation/compare.h"

namespace lt3b::sweep {
namespace {

namespace fs = std::filesystem;

template <typename T>
std::string Or(const std::optional<T>& value, const char* format, const char* absent) {
  return value ? Format(format, *value) : std::string(absent);
}

std::string StatusText(TaskStatus status) {
  switch (status) {
    case TaskStatus::kDone:
      return "done";
    case TaskStatus::kFailed:
      return "failed";
    case TaskStatus::kMissing:
      break;
  }
  return "missing";
}

std::string RowStatus(const Row& row) { return row.repaired ? "repaired" : StatusText(row.status); }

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

// Appends "(what)" to a failed row's reason: what its result file says of the failure, beside
// the log's line that the runner took.
void AddToReason(const std::string& what, Row* row) {
  if (row->status == TaskStatus::kFailed) row->reason += " (" + what + ")";
}

// report.json (validation/README.md): its approx, indirect, no_extremal and
// indirect_unconstrained columns, each null when absent.
void ReadVerify(const json_io::Json& j, const std::string& path, Row* row) {
  const json_io::Reader file(j, path);
  const std::string kind = file.String("kind");
  if (kind != "report") file.Fail("kind", "must be \"report\", got \"" + kind + "\"");
  // Reports written before a run without an extremal, or the altitude bound, existed have no
  // no_extremal or indirect_unconstrained key at all.
  auto column = [&file](const std::string& key,
                        bool always_written) -> std::optional<json_io::Reader> {
    if (!always_written && !file.Has(key)) return std::nullopt;
    if (file.Field(key).is_null()) return std::nullopt;
    return file.Object(key);
  };
  auto altitudes = [](const json_io::Reader& r) {
    const json_io::Reader a = r.Object("min_altitude_km");
    return cr3bp::Altitudes{a.Number("earth"), a.Number("moon")};
  };
  if (const auto approx = column("approx", true)) {
    row->approx_tf = approx->Number("tf");
    row->approx_n_rev = approx->Integer("n_rev");
    row->approx_m_p = approx->Number("m_p");
  }
  if (const auto none = column("no_extremal", false)) {
    row->converged = false;
    AddToReason("no extremal: " + none->String("status"), row);
  }
  if (const auto unconstrained = column("indirect_unconstrained", false)) {
    row->unconstrained_tf = unconstrained->Number("tf");
    row->unconstrained_min_altitude_earth_km = altitudes(*unconstrained).earth_km;
  }
  const auto indirect = column("indirect", true);
  if (!indirect) return;
  row->converged = indirect->Boolean("converged");
  if (!*row->converged) {
    AddToReason("shooting: " + indirect->String("status"), row);
    return;
  }
  row->tf = indirect->Number("tf");
  row->n_rev = indirect->Integer("n_rev");
  row->m_p = indirect->Number("m_p");
  // Reports written before the route was recorded have none.
  if (indirect->Has("method")) row->route = indirect->String("method");
  const cr3bp::Altitudes reached = altitudes(*indirect);
  row->min_altitude_earth_km = reached.earth_km;
  row->touches = static_cast<int>(indirect->Objects("touches").size());
  const std::optional<double> required =
      file.Field("required_min_altitude_km").is_null()
          ? std::nullopt
          : std::optional<double>(file.Number("required_min_altitude_km"));
  row->feasible =
      validation::CheckAltitudes(reached, required) == validation::AltitudeStatus::kHeld;
}

// scan.json: its "rows" (one per count asked, the guide and what was shot from it) and its
// "families" (the converged extremals by their own count, "file" naming the guide row's file
// when a guide reached it).
void ReadScan(const json_io::Json& j, const std::string& path, Row* row) {
  const json_io::Reader file(j, path);
  const std::optional<double> required =
      file.Field("min_altitude_km").is_null()
          ? std::nullopt
          : std::optional<double>(file.Number("min_altitude_km"));
  const std::vector<json_io::Reader> guides = file.Objects("rows");
  row->counts = static_cast<int>(guides.size());
  int families = 0;
  const std::vector<json_io::Reader> all = file.Objects("families");
  const json_io::Reader* fastest = nullptr;
  for (const json_io::Reader& family : all) {
    if (!family.Boolean("converged")) continue;
    ++families;
    const cr3bp::Altitudes altitudes{family.Number("min_altitude_km"),
                                     family.Number("min_altitude_moon_km")};
    if (validation::CheckAltitudes(altitudes, required) != validation::AltitudeStatus::kHeld) {
      continue;
    }
    if (!fastest || family.Number("tf") < fastest->Number("tf")) fastest = &family;
  }
  row->families = families;
  row->converged = families > 0;
  if (!fastest) {
    // A guide may land on a family outside the range asked: families and counts are apart.
    AddToReason(Format("scan: %d families from %d counts, none feasible", families, *row->counts),
                row);
    return;
  }
  row->feasible = true;
  row->tf = fastest->Number("tf");
  row->n_rev = fastest->Integer("n_rev");
  row->m_p = fastest->Number("m_p");
  row->min_altitude_earth_km = fastest->Number("min_altitude_km");
  // The guide whose shooting reached it (none when the family came by rotation).
  const std::string family_file = fastest->String("file");
  for (const json_io::Reader& guide : guides) {
    if (family_file.empty() || guide.String("file") != family_file) continue;
    row->approx_tf = guide.Number("approx_tf");
    row->approx_n_rev = guide.Integer("n_rev");
  }
}

void ReadFuel(const json_io::Json& j, const std::string& path, Row* row) {
  const json_io::Reader file(j, path);
  row->converged = file.Boolean("converged");
  row->tf = file.Number("tf");
  row->tf_ratio = file.Number("tf_ratio");
  row->n_rev = file.Integer("n_rev");
  row->m_p = file.Number("m_p");
  row->min_time_m_p = file.Number("min_time_m_p");
  row->switches = static_cast<int>(file.Objects("switches").size());
  const json_io::Reader altitude = file.Object("min_altitude_km");
  row->min_altitude_earth_km = altitude.Number("earth");
  if (!*row->converged) {
    AddToReason("fuel: " + file.String("status"), row);
    return;
  }
  row->feasible = validation::CheckAltitudes({*row->min_altitude_earth_km, altitude.Number("moon")},
                                             std::nullopt) == validation::AltitudeStatus::kHeld;
}

// The figures of a task from its command's result file, when the task left one.
void ReadResult(const std::string& command, const fs::path& task_dir, Row* row) {
  const fs::path path = task_dir / ResultFile(command);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    if (row->status == TaskStatus::kDone) row->reason = "no " + ResultFile(command);
    return;
  }
  const std::string source = path.string();
  const json_io::Json j = json_io::Parse(ReadFile(source), source);
  if (command == "scan") {
    ReadScan(j, source, row);
  } else if (command == "fuel") {
    ReadFuel(j, source, row);
  } else {
    ReadVerify(j, source, row);
  }
}

// A failed verify task's repair (DIR/repairs/<id>/), when it ran: done, the row becomes the
// repair's; failed, its reason joins the row's.
void ReadRepair(const std::string& dir, Row* row) {
  const TaskState state = ReadRepairState(dir, row->id);
  if (state.status == TaskStatus::kMissing) return;
  const fs::path repair_dir = fs::path(dir) / "repairs" / std::to_string(row->id);
  const std::string source = (repair_dir / "task.json").string();
  const json_io::Json j = json_io::Parse(ReadFile(source), source);
  const json_io::Reader record(j, source);
  const int from = record.Object("source").Integer("task");
  if (state.status == TaskStatus::kFailed) {
    row->reason +=
        Format("; continuation in thrust from task %d failed: %s", from, state.reason.c_str());
    return;
  }
  Row repaired;
  repaired.id = row->id;
  repaired.axes = row->axes;
  repaired.case_name = row->case_name;
  repaired.thrust_n = row->thrust_n;
  repaired.status = TaskStatus::kDone;  // ReadVerify's reasons are a failed row's
  ReadResult("verify", repair_dir, &repaired);
  repaired.status = TaskStatus::kFailed;
  repaired.repaired = true;
  repaired.source_task = from;
  repaired.reason = "direct route: " + row->reason;
  repaired.wall_s = row->wall_s.value_or(0.0) + record.Number("wall_s");
  *row = std::move(repaired);
}

// One column of the table, as CSV and as Markdown (md_header empty: CSV only).
struct Column {
  std::string csv_header;
  std::string md_header;
  bool right_aligned = true;
  std::function<std::string(const Row&)> csv;
  std::function<std::string(const Row&)> md;
};

template <typename T>
Column Figure(const char* csv_header,
              const char* md_header,
              std::optional<T> Row::*field,
              const char* md_format) {
  const char* csv_format = std::is_integral_v<T> ? "%d" : "%.17g";
  return {csv_header,
          md_header,
          true,
          [=](const Row& r) { return Or(r.*field, csv_format, ""); },
          [=](const Row& r) { return Or(r.*field, md_format, "-"); }};
}

Column Text(const std::string& header, std::function<std::string(const Row&)> value) {
  return {header, header, false, value, [value](const Row& r) { return MarkdownCell(value(r)); }};
}

// The columns of the collection's command, in order.
std::vector<Column> Columns(const Collection& c) {
  std::vector<Column> columns;
  columns.push_back({"id",
                     "id",
                     true,
                     [](const Row& r) { return std::to_string(r.id); },
                     [](const Row& r) { return std::to_string(r.id); }});
  // thrust_n is always a column (the case's level when it is not an axis), so not repeated.
  columns.push_back({"thrust_n",
                     "thrust (N)",
                     true,
                     [](const Row& r) { return Format("%.17g", r.thrust_n); },
                     [](const Row& r) { return Format("%g", r.thrust_n); }});
  for (std::size_t k = 0; k < c.axis_names.size(); ++k) {
    if (c.axis_names[k] == "thrust_n") continue;
    columns.push_back({c.axis_names[k],
                       c.axis_names[k],
                       true,
                       [k](const Row& r) { return CsvField(r.axes[k].second); },
                       [k](const Row& r) { return MarkdownCell(r.axes[k].second); }});
  }
  columns.push_back({"case",
                     "case",
                     false,
                     [](const Row& r) { return CsvField(r.case_name); },
                     [](const Row& r) { return MarkdownCell(r.case_name); }});
  columns.push_back(Text("status", RowStatus));
  const Column approx_tf = Figure("approx_tf", "approx tf", &Row::approx_tf, "%.6f");
  const Column approx_n_rev = Figure("approx_n_rev", "approx N_rev", &Row::approx_n_rev, "%d");
  const Column approx_m_p = Figure("approx_m_p", "", &Row::approx_m_p, "%.6f");
  const Column tf = Figure("tf", "tf", &Row::tf, "%.8f");
  const Column n_rev = Figure("n_rev", "N_rev", &Row::n_rev, "%d");
  const Column m_p = Figure("m_p", "m_p", &Row::m_p, "%.6f");
  const Column altitude =
      Figure("min_altitude_earth_km", "min. altitude", &Row::min_altitude_earth_km, "%.1f");
  if (c.command == "scan") {
    for (const Column& column : {Figure("families", "families", &Row::families, "%d"),
                                 Figure("counts", "counts", &Row::counts, "%d"),
                                 approx_tf,
                                 approx_n_rev,
                                 approx_m_p,
                                 tf,
                                 n_rev,
                                 m_p,
                                 altitude}) {
      columns.push_back(column);
    }
  } else if (c.command == "fuel") {
    for (const Column& column : {Figure("tf_ratio", "tf / tf_min", &Row::tf_ratio, "%.4f"),
                                 tf,
                                 n_rev,
                                 m_p,
                                 Figure("min_time_m_p", "min-time m_p", &Row::min_time_m_p, "%.6f"),
                                 Figure("switches", "switches", &Row::switches, "%d"),
                                 altitude}) {
      columns.push_back(column);
    }
  } else {
    for (const Column& column :
         {approx_tf,
          approx_n_rev,
          approx_m_p,
          tf,
          n_rev,
          m_p,
          altitude,
          Figure("touches", "touches", &Row::touches, "%d"),
          Text("route", [](const Row& r) { return r.route.value_or(""); }),
          Figure("source_task", "from task", &Row::source_task, "%d"),
          Figure("unconstrained_tf", "tf, no bound", &Row::unconstrained_tf, "%.8f"),
          Figure("unconstrained_min_altitude_earth_km",
                 "min. altitude, no bound",
                 &Row::unconstrained_min_altitude_earth_km,
                 "%.1f")}) {
      columns.push_back(column);
    }
  }
  columns.push_back(Text(
      "converged", [](const Row& r) { return r.converged ? (*r.converged ? "yes" : "no") : "-"; }));
  columns.back().csv = [](const Row& r) {
    return r.converged ? (*r.converged ? "true" : "false") : "";
  };
  columns.push_back(Text("feasible", [](const Row& r) { return r.feasible ? "yes" : "no"; }));
  columns.back().csv = [](const Row& r) { return r.feasible ? "true" : "false"; };
  columns.push_back({"wall_s",
                     "wall (s)",
                     true,
                     [](const Row& r) { return Or(r.wall_s, "%.3f", ""); },
                     [](const Row& r) { return Or(r.wall_s, "%.1f", "-"); }});
  columns.push_back(
      {"reason",
       "",
       false,
       [](const Row& r) { return CsvField(r.status == TaskStatus::kDone ? "" : r.reason); },
       nullptr});
  return columns;
}

// What the command's own columns mean.
std::string CommandLegend(const std::string& command) {
  if (command == "scan") {
    return " One row per task: the fastest feasible family of its range, with the approximate "
           "guide that reached it (none when it came by rotation); families: the distinct "
           "families reached, counts: the revolution counts asked (each task's scan.md lists "
           "them).";
  }
  if (command == "fuel") {
    return " tf / tf_min: the fixed flight time against the family's minimum time; min-time "
           "m_p: the propellant of the minimum-time extremal; switches: of the throttle. The "
           "fuel problem knows no altitude bound: feasible asks only that the path miss both "
           "primaries.";
  }
  return " touches: the extremal's active touches of the altitude bound; route: how the "
         "extremal was reached; repaired: the direct route failed and the level was reached by "
         "continuation in thrust from the solved level of the same family in `from task` "
         "(`lt3b sweep --repair`); tf, no bound and its altitude: the same family's extremal "
         "without the bound, where the bound changed it.";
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
      ReadResult(c.command, task_dir, &row);
    }
    if (c.command == "verify" && state.status == TaskStatus::kFailed) ReadRepair(dir, &row);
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
  const std::vector<Column> columns = Columns(c);
  std::string out;
  // Appended piece by piece: GCC 12's -Wrestrict warns, falsely, on "," + std::string.
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (k) out += ',';
    out += columns[k].csv_header;
  }
  out += "\n";
  for (const Row& r : c.rows) {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      if (k) out += ',';
      out += columns[k].csv(r);
    }
    out += "\n";
  }
  return out;
}

std::string ToMarkdown(const Collection& c) {
  int done = 0, failed = 0, missing = 0, repaired = 0;
  for (const Row& r : c.rows) {
    (r.status == TaskStatus::kDone ? done : r.status == TaskStatus::kFailed ? failed : missing)++;
    repaired += r.repaired;
  }
  std::string out =
      "# lt3b sweep: " + c.command + ", plan " + c.hash + "\n\n" +
      Format("%zu tasks: %d done, %d failed", c.rows.size(), done, failed) +
      (repaired ? Format(" (%d of them reached by continuation in thrust)", repaired)
                : std::string()) +
      Format(", %d missing", missing) +
      (c.temporaries ? Format(" (%d temporary directories: running, or killed)", c.temporaries)
                     : std::string()) +
      ". tf in TU, m_p the consumed mass fraction, altitude over the Earth in km "
      "(the extremal's lowest); feasible: converged, above the required altitude "
      "and outside both primaries." +
      CommandLegend(c.command) + "\n\n";
  const std::vector<Column> columns = Columns(c);
  std::string header = "|", rule = "|";
  for (const Column& column : columns) {
    if (column.md_header.empty()) continue;
    header += " " + column.md_header + " |";
    rule += column.right_aligned ? "---:|" : "---|";
  }
  out += header + "\n" + rule + "\n";
  for (const Row& r : c.rows) {
    out += "|";
    for (const Column& column : columns) {
      if (column.md_header.empty()) continue;
      out += ' ';
      out += column.md(r);
      out += " |";
    }
    out += "\n";
  }
  if (failed + missing > 0) {
    out += "\n## Failed and missing tasks\n\n";
    for (const Row& r : c.rows) {
      if (r.status == TaskStatus::kDone) continue;
      out += "- task " + std::to_string(r.id) + " (" + r.case_name + "): " + RowStatus(r) + ": " +
             r.reason +
             (r.repaired ? Format("; reached by %s from task %d", r.route->c_str(), *r.source_task)
                         : std::string()) +
             "\n";
    }
  }
  const std::vector<const Row*> fastest = FastestFeasible(c);
  out += "\n## Fastest feasible extremal per thrust level\n\n";
  if (fastest.empty()) {
    out += "None: no task has a converged extremal above the required altitude.\n";
  } else {
    out +=
        "| thrust (N) | tf (TU) | N_rev | m_p | T * tf (N TU) | task | route |\n"
        "|---:|---:|---:|---:|---:|---:|---|\n";
    double lo = INFINITY, hi = -INFINITY;
    for (const Row* r : fastest) {
      const double product = r->thrust_n * *r->tf;
      lo = std::min(lo, product);
      hi = std::max(hi, product);
      const std::string route =
          r->repaired ? Format("%s (from task %d)", r->route->c_str(), *r->source_task)
                      : r->route.value_or("-");
      out += Format("| %g | %.8f | %d | %.6f | %.4f | %d | %s |\n",
                    r->thrust_n,
                    *r->tf,
                    *r->n_rev,
                    *r->m_p,
                    product,
                    r->id,
                    MarkdownCell(route).c_str());
    }
    out += Format(
        "\nT * tf over these levels: %.4f to %.4f N TU (the largest %.1f %% above the "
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
  auto value = [](const auto& v) { return v ? Format("%.10g", static_cast<double>(*v)) : "NaN"; };
  auto product = [](double thrust, const std::optional<double>& tf) {
    return tf ? Format("%.10g", thrust * *tf) : std::string("NaN");
  };
  std::string data =
      "# lt3b sweep trade data: thrust [N], approx tf [TU], extremal tf [TU], T*approx tf, "
      "T*tf [N TU], approx m_p, m_p, N_rev, task id, repaired (1: by continuation in thrust)\n";
  int points = 0;
  for (const Row& r : c.rows) {
    if (!r.approx_tf && !r.tf) continue;
    ++points;
    data += Format("%.10g ", r.thrust_n) + value(r.approx_tf) + " " + value(r.tf) + " " +
            product(r.thrust_n, r.approx_tf) + " " + product(r.thrust_n, r.tf) + " " +
            value(r.approx_m_p) + " " + value(r.m_p) + " " + value(r.n_rev) + " " +
            std::to_string(r.id) + (r.repaired ? " 1" : " 0") + "\n";
  }
  validation::PlotResult result;
  if (points == 0) {
    result.message = "no task with figures: trade plots skipped";
    return result;
  }
  data +=
      "\n\n# index 1: the fastest feasible extremal per level: thrust, tf, N_rev, T*tf, "
      "label\n";
  const std::vector<const Row*> fastest = FastestFeasible(c);
  for (const Row* r : fastest) {
    data += Format("%.10g %.10g %d %.10g \"N_{rev} %d%s\"\n",
                   r->thrust_n,
                   *r->tf,
                   *r->n_rev,
                   r->thrust_n * *r->tf,
                   *r->n_rev,
                   r->repaired ? ", by continuation" : "");
  }
  if (fastest.empty()) data += "NaN NaN NaN NaN \"\"\n";

  const std::string file = GnuplotQuoted("trade.dat");
  // Labelled tics over the thrust range (0.5, 50] N and the flight times it gives: a log axis
  // spanning less than a decade would otherwise label one value.
  const std::string kThrustTics = "set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)\n";
  const std::string kLogTics =
      kThrustTics + "set ytics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50)\n";
  const std::string extremal = "lt 1 pt 7 ps 1.3 title 'extremal (converged)'";
  // The extremals a repair reached, apart: column 10 is 1 for them (NaN hides a point).
  auto only = [](bool by_repair, int column) {
    return Format("($10 == %d ? $%d : NaN)", by_repair ? 1 : 0, column);
  };
  const std::string repaired = "lt 4 pt 9 ps 1.5 title 'extremal, by continuation in thrust'";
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
       "set autoscale fix\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n" +
           kLogTics +
           "set xlabel 'thrust T [N]'\nset ylabel 't_f [TU]'\n"
           "plot " +
           file + " index 0 using 1:" + only(false, 3) + " with points " + extremal + ", " + file +
           " index 0 using 1:" + only(true, 3) + " with points " + repaired + ", " + file +
           " index 0 using 1:2 with points " + approx + ", " + file +
           " index 1 using 1:2 with linespoints lt 3 pt 5 title 'fastest feasible'\n"
           "unset logscale y\nset ytics autofreq\nset ylabel 'T t_f [N TU]'\n"
           "plot " +
           file + " index 0 using 1:" + only(false, 5) + " with points " + extremal + ", " + file +
           " index 0 using 1:" + only(true, 5) + " with points " + repaired + ", " + file +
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
           "plot " +
           file + " index 0 using 1:7 with points " + extremal + ", " + file +
           " index 0 using 1:6 with points " + approx + "\n"},
      {"trade_fastest",
       1000,
       600,
       "set title 'lt3b sweep: the fastest feasible extremal per thrust level'\nset grid\n"
       "set logscale xy\nset key top right box opaque\nset xlabel 'thrust T [N]'\n"
       "set ylabel 't_f [TU]'\nset autoscale fix\n" +
           kLogTics +
           "set offsets graph 0.05, graph 0.1, graph 0.2, graph 0.05\n"
           "plot " +
           file +
           " index 1 using 1:2 with linespoints lt 3 pt 5 ps 1.3 title "
           "'fastest feasible extremal', " +
           file + " index 1 using 1:2:5 with labels offset 0,1.2 notitle\n"}};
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
                Format(" size %d,%d", figure.width, figure.height) + "\nset output " +
                GnuplotQuoted(image + ".tmp") + "\n" + figure.commands + "unset output\n";
    }
  }
  job.files = {{"trade.dat", data}, {"trade.gp", script}};
  job.script_file = "trade.gp";
  return validation::RunGnuplot(job, c.dir, options);
}

}  // namespace lt3b::sweep
