#include "validation/ladder.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <utility>

#include "approx/search_bounds.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/finest_tolerance.h"
#include "shooting/revolution_continuation.h"
#include "shooting/solution_io.h"
#include "shooting/thrust_continuation.h"
#include "validation/scan.h"

namespace lt3b::validation {
namespace {

using Clock = std::chrono::steady_clock;
using shooting::IndirectSolution;
using shooting::ShootingProblem;

// Levels between two that are closer than this ratio are not put in: the next counts are then
// sought by rotation at the old level instead.
constexpr double kFinestGap = 1.03;

// The ladder's solves are judged by a re-integration at 1e-16 and tightened down to a solve at
// 1e-16. Over the 40-70 revolutions of its lowest levels the default check at 1e-14 shares the
// solve's own truncation error: 0.732 N N_rev 56, converged at 1e-14 (6.9e-10 VU from the
// target), ends 5.1e-9, 5.6e-9 and 5.9e-9 VU from it at 1e-15, 3e-16 and 1e-16 (and 5.5e-9 by
// scripts/check_indirect.py's DOPRI5 at 1e-15), and the rotation from it to N_rev 57 stopped at
// 1.3e-9 after a solve at 1e-14, the tightest of the default chain. Below 1e-16 the end point
// no longer converges (5e-17, 2e-17, 1e-17: 6.5e-9, 5.5e-9, 5.1e-9): round-off.
constexpr double kCheckTolerance = shooting::kFinestCheckTolerance;

// A level to three significant digits: the levels name the folders ("7.69N"). Through its
// decimal text, so that the double is the one nearest "1.14" and ladder.json prints it so
// (scaling by a power of ten gave 1.1400000000000001).
double RoundedLevel(double thrust_n) { return std::stod(Format("%.3g", thrust_n)); }

// A level as an earlier run wrote it, mapped onto this run's: ladders written before the levels
// were rounded through their text hold a level one or two ulps off (1.1400000000000001), which
// must resume the level it is, not become another beside it.
double ResumedLevel(double thrust_n, const std::vector<double>& levels) {
  const auto near = [thrust_n](double level) {
    return std::abs(level - thrust_n) <= 1e-12 * thrust_n;
  };
  for (const double level : levels) {
    if (near(level)) return level;
  }
  const double rounded = RoundedLevel(thrust_n);  // a level put in between
  return near(rounded) ? rounded : thrust_n;
}

void Say(const LadderOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}

// A level's folder and its families' files, relative to the ladder's directory.
std::string LevelDir(double thrust_n) { return cr3bp::ThrustCaseName(thrust_n); }
std::string FamilyFile(double thrust_n, int n_rev, bool unconstrained) {
  return Format("%s/n%d_indirect%s.json",
                LevelDir(thrust_n).c_str(),
                n_rev,
                unconstrained ? "_unconstrained" : "");
}

// The row of an extremal reached at case at's level: bounded is the one under the bound
// (RespectAltitudeBound's result), unconstrained the family's without it; both files written.
LadderRow Reached(const cr3bp::Case& at,
                  int n_rev,
                  const IndirectSolution& bounded,
                  const IndirectSolution& unconstrained,
                  const shooting::SolveRecord& record,
                  const LadderOptions& o) {
  LadderRow row;
  row.thrust_n = at.spacecraft.thrust_n;
  row.n_rev = n_rev;
  row.converged = record.status == shooting::ShootingStatus::kConverged && bounded.converged;
  row.tf = bounded.tf;
  row.unconstrained_tf = unconstrained.tf;
  row.m_p = bounded.m_p;
  row.min_altitude_km = bounded.reintegration.min_altitude.earth_km;
  row.touches = static_cast<int>(bounded.touches.size());
  row.route = record.method;
  row.unconstrained = unconstrained;
  row.file = FamilyFile(row.thrust_n, n_rev, false);
  row.unconstrained_file = FamilyFile(row.thrust_n, n_rev, true);
  std::filesystem::create_directories(std::filesystem::path(o.dir) / LevelDir(row.thrust_n));
  WriteFileAtomically((std::filesystem::path(o.dir) / row.file).string(),
                      json_io::Dump(shooting::ToJson(bounded, record, at)));
  WriteFileAtomically((std::filesystem::path(o.dir) / row.unconstrained_file).string(),
                      json_io::Dump(shooting::UnconstrainedToJson(unconstrained, record, at)));
  return row;
}

LadderRow Stopped(double thrust_n, int n_rev, std::string route) {
  LadderRow row;
  row.thrust_n = thrust_n;
  row.n_rev = n_rev;
  row.route = std::move(route);
  return row;
}

std::optional<int> Fastest(const std::vector<LadderRow>& rows) {
  const LadderRow* best = nullptr;
  for (const LadderRow& r : rows) {
    if (r.converged && (best == nullptr || r.tf < best->tf)) best = &r;
  }
  return best ? std::optional<int>(best->n_rev) : std::nullopt;
}

LadderRow* RowOf(std::vector<LadderRow>& rows, int n_rev) {
  for (LadderRow& r : rows) {
    if (r.n_rev == n_rev && r.unconstrained) return &r;
  }
  return nullptr;
}

void Sort(LadderLevel* level) {
  std::sort(level->rows.begin(), level->rows.end(), [](const LadderRow& a, const LadderRow& b) {
    // The tracked row first among rows of one count: Window keeps the first of a count.
    return a.n_rev != b.n_rev ? a.n_rev < b.n_rev : a.tracked > b.tracked;
  });
  level->fastest = Fastest(level->rows);
}

// The rows a level passes on: those of the window around its fastest (the counts nearest it,
// ties to the side where the counts grow on this walk) and the tracked family.
std::vector<const LadderRow*> Window(const LadderLevel& level, int families, int direction) {
  std::vector<const LadderRow*> candidates, out;
  for (const LadderRow& r : level.rows) {
    if (r.unconstrained && r.unconstrained->converged) candidates.push_back(&r);
  }
  if (level.fastest) {
    const int f = *level.fastest;
    std::stable_sort(
        candidates.begin(), candidates.end(), [&](const LadderRow* a, const LadderRow* b) {
          const int da = std::abs(a->n_rev - f), db = std::abs(b->n_rev - f);
          if (da != db) return da < db;
          return (a->n_rev - f) * direction > (b->n_rev - f) * direction;
        });
  }
  for (const LadderRow* r : candidates) {
    const bool in_window = static_cast<int>(out.size()) < families;
    const bool taken = std::any_of(
        out.begin(), out.end(), [&](const LadderRow* o) { return o->n_rev == r->n_rev; });
    if ((in_window || r->tracked) && !taken) out.push_back(r);
  }
  return out;
}

struct Walk {
  const cr3bp::Case& c;
  const LadderOptions& o;
  Clock::time_point start;

  double Remaining() const {
    if (o.max_wall_s <= 0.0) return std::numeric_limits<double>::infinity();
    return o.max_wall_s - std::chrono::duration<double>(Clock::now() - start).count();
  }

  shooting::PipelineOptions Pipeline() const {
    shooting::PipelineOptions p = shooting::ShootSettings{}.ToPipelineOptions();
    p.solver.reintegration = cr3bp::IntegratorOptions::WithTolerance(kCheckTolerance);
    p.tightening.tightest_solve_tolerance = kCheckTolerance;
    p.progress = [this](const std::string& line) { Say(o, "    " + line); };
    return p;
  }

  // The start level: the scan over the case's count box, and the tracked family.
  LadderLevel Start() const {
    const double thrust = c.spacecraft.thrust_n;
    const cr3bp::Case at = cr3bp::CaseAtThrust(c, thrust, "thrust");
    ScanOptions scan;
    const std::array<int, 2> box = o.scan_n_rev.value_or(approx::ResolveSearchBounds(at).n_rev);
    scan.first_n_rev = box[0];
    scan.last_n_rev = box[1];
    scan.threads = o.threads;
    scan.file_stem = LevelDir(thrust) + "/scan";
    // Each guide's files as it ends, so that a ladder cut short in its start scan resumes there.
    const std::filesystem::path dir(o.dir);
    std::filesystem::create_directories(dir / LevelDir(thrust));
    scan.write = [dir](const std::string& name, const std::string& text) {
      WriteFileAtomically((dir / name).string(), text);
    };
    scan.read = [dir](const std::string& name) -> std::optional<std::string> {
      if (!std::filesystem::exists(dir / name)) return std::nullopt;
      return ReadFile((dir / name).string());
    };
    scan.report = [this](const std::string& line) { Say(o, "    " + line); };
    scan.interrupt = o.interrupt;
    Say(o, Format("level %g N (start): scan over N_rev %d..%d", thrust, box[0], box[1]));
    const ScanResult result = Scan(at, scan);
    for (const auto& [name, text] : result.files) WriteFileAtomically((dir / name).string(), text);
    LadderLevel level;
    level.thrust_n = thrust;
    for (const ScanFamily& f : result.families) {
      LadderRow row;
      row.thrust_n = thrust;
      row.n_rev = f.family.n_rev;
      row.converged = f.bounded.converged;
      row.tf = f.bounded.tf;
      row.unconstrained_tf = f.family.solution.tf;
      row.m_p = f.bounded.m_p;
      row.min_altitude_km = f.bounded.reintegration.min_altitude.earth_km;
      row.touches = static_cast<int>(f.bounded.touches.size());
      row.route = "scan at the start: " + f.family.route;
      row.file = f.file;
      row.unconstrained_file = f.bound_active ? f.unconstrained_file : f.file;
      row.unconstrained = f.family.solution;
      level.rows.push_back(std::move(row));
    }
    if (o.tracked) {
      // The start file's family under the case's bound too, so that its row compares with the
      // scan's; both files go to the level's folder like every other family's.
      const ShootingProblem problem = ShootingProblem::FromCase(at);
      shooting::SolveRecord record;
      record.method = "start file " + o.tracked_source;
      record.status = shooting::ShootingStatus::kConverged;
      std::optional<IndirectSolution> unconstrained;
      shooting::AltitudeContinuationSummary altitude;
      const IndirectSolution bounded = shooting::RespectAltitudeBound(
          problem, Pipeline(), *o.tracked, &unconstrained, &altitude, &record);
      LadderRow row = Reached(at, o.tracked->reintegration.n_rev, bounded, *o.tracked, record, o);
      row.tracked = true;
      level.rows.push_back(std::move(row));
    }
    Sort(&level);
    // The scan judges at its default, 1e-14: its files are judged again as an earlier run's are.
    JudgeAgain(&level);
    return level;
  }

  // The rotation from the row of count from to from + direction at case at's level.
  std::optional<LadderRow> Rotate(const cr3bp::Case& at,
                                  const LadderRow& from,
                                  int direction) const {
    const ShootingProblem problem = ShootingProblem::FromCase(at);
    const shooting::PipelineOptions pipeline = Pipeline();
    shooting::RevolutionContinuationOptions rotation;
    rotation.tightening = pipeline.tightening;
    rotation.arclength.max_wall_s = std::min(rotation.arclength.max_wall_s, Remaining());
    rotation.arclength.interrupt = o.interrupt;
    shooting::RevolutionContinuationSummary summary;
    const IndirectSolution& origin = *from.unconstrained;
    Say(o, Format("  rotation from N_rev %d to %d", from.n_rev, from.n_rev + direction));
    IndirectSolution rotated = shooting::SolveByRevolutionContinuation(problem,
                                                                       pipeline.solver,
                                                                       rotation,
                                                                       origin.lambda0,
                                                                       origin.tf,
                                                                       from.n_rev,
                                                                       direction,
                                                                       &summary);
    Say(o, "    " + summary.BriefReport());
    if (!rotated.converged) return std::nullopt;
    shooting::SolveRecord record = shooting::RotationRecord(summary);
    std::optional<IndirectSolution> unconstrained;
    shooting::AltitudeContinuationSummary altitude;
    const IndirectSolution bounded = shooting::RespectAltitudeBound(
        problem, pipeline, rotated, &unconstrained, &altitude, &record);
    return Reached(at, rotated.reintegration.n_rev, bounded, rotated, record, o);
  }

  // The extremals of a level of an earlier run, read back (and re-integrated) from its files.
  void ReadBack(LadderLevel* level) const {
    const cr3bp::Case at = cr3bp::CaseAtThrust(c, level->thrust_n, "thrust");
    for (LadderRow& row : level->rows) {
      if (row.unconstrained || row.unconstrained_file.empty()) continue;
      const std::string path = (std::filesystem::path(o.dir) / row.unconstrained_file).string();
      shooting::RecordedExtremal file =
          shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), at, path);
      if (file.solution.converged) row.unconstrained = std::move(file.solution);
    }
  }

  // The files of an earlier run's level judged looser than kCheckTolerance (the ladder judged at
  // 1e-14 before it judged at 1e-16), judged again there and solved again where they miss
  // (shooting::JudgedAgain), written again and their rows updated; whether any was.
  bool JudgeAgain(LadderLevel* level) const {
    const cr3bp::Case at = cr3bp::CaseAtThrust(c, level->thrust_n, "thrust");
    cr3bp::Case free = at;
    free.approx.min_altitude_km.reset();
    bool changed = false;
    for (LadderRow& row : level->rows) {
      if (row.file.empty()) continue;
      for (const bool unconstrained : {false, true}) {
        if (unconstrained && row.unconstrained_file == row.file) break;
        const cr3bp::Case& problem_case = unconstrained ? free : at;
        const std::string path =
            (std::filesystem::path(o.dir) / (unconstrained ? row.unconstrained_file : row.file))
                .string();
        const std::optional<shooting::RecordedExtremal> again =
            shooting::JudgedAgain(ShootingProblem::FromCase(problem_case),
                                  shooting::IndirectSolutionFromJson(
                                      json_io::Parse(ReadFile(path), path), problem_case, path),
                                  kCheckTolerance,
                                  [this](const std::string& line) { Say(o, "    " + line); });
        if (!again) continue;
        const IndirectSolution& s = again->solution;
        Say(o,
            Format("  %g N N_rev %d%s judged again at %g: %s",
                   level->thrust_n,
                   row.n_rev,
                   unconstrained ? " without the bound" : "",
                   kCheckTolerance,
                   again->IsConverged() ? "converged" : "not converged"));
        WriteFileAtomically(path, json_io::Dump(shooting::ToJson(s, again->record, problem_case)));
        changed = true;
        if (unconstrained || row.unconstrained_file == row.file) {
          row.unconstrained_tf = s.tf;
          // The next level starts from the family as judged now (the start level holds it).
          if (row.unconstrained) {
            row.unconstrained = again->IsConverged() && s.converged
                                    ? std::optional<IndirectSolution>(s)
                                    : std::nullopt;
          }
        }
        if (unconstrained) continue;
        row.converged = again->IsConverged() && s.converged;
        row.tf = s.tf;
        row.m_p = s.m_p;
        row.min_altitude_km = s.reintegration.min_altitude.earth_km;
        row.touches = static_cast<int>(s.touches.size());
      }
    }
    if (changed) Sort(level);
    return changed;
  }

  // Family r of level from_thrust_n followed to case at's level: the row reached, or where its
  // route stopped.
  LadderRow Follow(const LadderRow& r, double from_thrust_n, const cr3bp::Case& at) const {
    const double to_thrust_n = at.spacecraft.thrust_n;
    shooting::ThrustContinuationOptions thrust;
    thrust.tightening.tightest_solve_tolerance = kCheckTolerance;
    thrust.arclength.max_wall_s = std::min(thrust.arclength.max_wall_s, Remaining());
    thrust.arclength.interrupt = o.interrupt;
    shooting::ThrustFollowSummary summary;
    Say(o, Format("  N_rev %d: thrust continuation from %g N", r.n_rev, from_thrust_n));
    const IndirectSolution bounded = shooting::FollowInThrust(ShootingProblem::FromCase(at),
                                                              *r.unconstrained,
                                                              from_thrust_n,
                                                              to_thrust_n,
                                                              Pipeline(),
                                                              thrust,
                                                              &summary);
    const bool reached =
        summary.thrust.termination == shooting::ThrustContinuationTermination::kConverged;
    LadderRow row = reached ? Reached(at,
                                      r.n_rev,
                                      bounded,
                                      summary.unconstrained ? *summary.unconstrained : bounded,
                                      summary.record,
                                      o)
                            : Stopped(to_thrust_n,
                                      r.n_rev,
                                      Format("thrust continuation from %g N: %s",
                                             from_thrust_n,
                                             summary.thrust.message.c_str()));
    row.tracked = r.tracked;
    if (reached && bounded.reintegration.n_rev != r.n_rev) {
      row.route += Format(" (it counts N_rev %d)", bounded.reintegration.n_rev);
    }
    Say(o,
        row.converged
            ? Format("  N_rev %d at %g N: converged, tf %.9f TU", r.n_rev, to_thrust_n, row.tf)
            : Format(
                  "  N_rev %d at %g N: not reached (%s)", r.n_rev, to_thrust_n, row.route.c_str()));
    return row;
  }

  // The level at to_thrust_n from its neighbour from. Each family ends, going down in thrust,
  // where its cost multiplier vanishes (shooting/thrust_continuation.h) and the next count takes
  // over, so the walk needs counts beyond the fastest in the direction they grow. With
  // rotate_at_from, when no family of the window reaches the new level, the next counts are
  // found at from's level by rotation (from gains their rows) and followed in turn.
  LadderLevel Step(LadderLevel& from, double to_thrust_n, bool rotate_at_from) const {
    const int direction = to_thrust_n < from.thrust_n ? 1 : -1;
    const cr3bp::Case at = cr3bp::CaseAtThrust(c, to_thrust_n, "thrust");
    LadderLevel level;
    level.thrust_n = to_thrust_n;
    Say(o, Format("level %g N from %g N", to_thrust_n, from.thrust_n));
    for (const LadderRow* r : Window(from, o.families, direction)) {
      level.rows.push_back(Follow(*r, from.thrust_n, at));
    }
    Sort(&level);
    const cr3bp::Case from_case = cr3bp::CaseAtThrust(c, from.thrust_n, "thrust");
    for (int k = 0;
         rotate_at_from && k < o.max_rotations_per_level && !level.fastest && Remaining() > 0.0;
         ++k) {
      const LadderRow* edge = Edge(from, direction);
      if (edge == nullptr || edge->n_rev + direction < 1) break;
      std::optional<LadderRow> rotated = Rotate(from_case, *edge, direction);
      if (!rotated || RowOf(from.rows, rotated->n_rev) != nullptr) break;
      // An earlier run's failed rotation to this count gives way to the one reached.
      const int n_rev = rotated->n_rev;
      std::erase_if(from.rows,
                    [n_rev](const LadderRow& r) { return r.n_rev == n_rev && r.file.empty(); });
      from.rows.push_back(std::move(*rotated));
      Sort(&from);
      level.rows.push_back(Follow(*Edge(from, direction), from.thrust_n, at));
      Sort(&level);
    }
    FillWindow(&level, at, direction);
    return level;
  }

  // The converged row of level furthest in direction's count.
  static const LadderRow* Edge(const LadderLevel& level, int direction) {
    const LadderRow* edge = nullptr;
    for (const LadderRow& r : level.rows) {
      if (r.unconstrained && r.unconstrained->converged &&
          (edge == nullptr || (r.n_rev - edge->n_rev) * direction > 0)) {
        edge = &r;
      }
    }
    return edge;
  }

  // Toward the counts that grow on this walk: the counts beyond the fastest, families - 1 of them
  // (at least one, which tells whether the fastest is the fastest), by rotation at the level,
  // each from the last; the fastest moves when a new count is faster.
  void FillWindow(LadderLevel* level, const cr3bp::Case& at, int direction) const {
    for (int k = 0; k < o.max_rotations_per_level && level->fastest && Remaining() > 0.0; ++k) {
      const int fastest = *level->fastest;
      const int reach = fastest + direction * std::max(1, o.families - 1);
      int top = fastest;
      while (RowOf(level->rows, top + direction) != nullptr) top += direction;
      if ((top - reach) * direction >= 0 || top + direction < 1) break;
      std::optional<LadderRow> rotated = Rotate(at, *RowOf(level->rows, top), direction);
      if (!rotated) {
        level->rows.push_back(Stopped(at.spacecraft.thrust_n,
                                      top + direction,
                                      Format("rotation from N_rev %d did not converge", top)));
        Sort(level);
        break;
      }
      if (RowOf(level->rows, rotated->n_rev) != nullptr) break;  // landed on a known count
      level->rows.push_back(std::move(*rotated));
      Sort(level);
    }
  }
};

// The levels an earlier run with the same settings wrote to o.dir/ladder.json, their rows
// without the extremals (Walk::ReadBack reads those from the files when a level is needed);
// none without the file. A file of other settings is an InputError: a rerun resumes, it does
// not mix two ladders.
std::map<double, LadderLevel, std::greater<>> Resumed(const cr3bp::Case& c,
                                                      const LadderOptions& o,
                                                      const std::vector<double>& levels) {
  std::map<double, LadderLevel, std::greater<>> done;
  const std::string path = (std::filesystem::path(o.dir) / "ladder.json").string();
  if (!std::filesystem::exists(path)) return done;
  LadderFile file = ReadLadderFile(path, &c);
  const bool same = file.case_name == c.name && file.range_n[0] == o.first_thrust_n &&
                    file.range_n[1] == o.last_thrust_n && file.points == o.points &&
                    file.families == o.families && file.tracked_source == o.tracked_source &&
                    file.scan_n_rev == o.scan_n_rev;
  if (!same) {
    throw InputError(o.dir_field + ": " + path + " is a ladder of other settings (case, " +
                     o.thrust_n_field + ", " + o.points_field + ", " + o.families_field + " or " +
                     o.tracked_field + "); rerun with those, or give another " + o.dir_field);
  }
  for (std::size_t k = 0; k < file.rows.size(); ++k) {
    LadderRow& row = file.rows[k];
    row.thrust_n = ResumedLevel(row.thrust_n, levels);
    if (!(row.thrust_n <= levels.front() && row.thrust_n >= levels.back())) {
      throw InputError(
          Format("%s: rows[%zu].thrust_n %.17g N is outside the range of these "
                 "settings",
                 path.c_str(),
                 k,
                 row.thrust_n));
    }
    LadderLevel& level = done[row.thrust_n];
    level.thrust_n = row.thrust_n;
    level.rows.push_back(std::move(row));
  }
  for (auto& [thrust, level] : done) Sort(&level);
  return done;
}

}  // namespace

const std::vector<PublishedLadderLevel>& ZhengTopputoFuelLadder() {
  static const std::vector<PublishedLadderLevel> table = {{10, 8.6404},
                                                          {9, 9.5548},
                                                          {8, 10.6174},
                                                          {7, 11.8946},
                                                          {6, 15.1533},
                                                          {5, 16.8524},
                                                          {4, 20.8663},
                                                          {3, 27.4773},
                                                          {2, 37.8965},
                                                          {1, 84.3688},
                                                          {0.6, 140.2678}};
  return table;
}

LadderFile ReadLadderFile(const std::string& path, const cr3bp::Case* start) {
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  const json_io::Reader file(j, path);
  if (start != nullptr) {
    json_io::CheckSolutionHeader(file, "ladder", *start);
  } else if (file.String("kind") != "ladder") {
    file.Fail("kind", "must be \"ladder\", got \"" + file.String("kind") + "\"");
  }
  LadderFile ladder;
  ladder.case_name = file.String("case");
  const std::vector<double> range = file.Numbers("range_n", 2);
  ladder.range_n = {range[0], range[1]};
  ladder.points = file.Integer("points");
  ladder.families = file.Integer("families");
  ladder.tracked_source = file.String("tracked_source");
  if (!file.Field("scan_n_rev").is_null()) {
    const std::vector<double> n = file.Numbers("scan_n_rev", 2);
    ladder.scan_n_rev = std::array<int, 2>{static_cast<int>(n[0]), static_cast<int>(n[1])};
  }
  for (const json_io::Reader& r : file.Objects("rows")) {
    LadderRow& row = ladder.rows.emplace_back();
    row.thrust_n = r.Number("thrust_n");
    row.n_rev = r.Integer("n_rev", 0, json_io::kMaxNrev);
    row.converged = r.Boolean("converged");
    if (row.converged) {
      row.tf = r.Number("tf");
      row.unconstrained_tf = r.Number("unconstrained_tf");
      row.m_p = r.Number("m_p");
      row.min_altitude_km = r.Number("min_altitude_km");
    }
    row.touches = r.Integer("touches");
    row.tracked = r.Boolean("tracked");
    row.route = r.String("route");
    row.file = r.String("file");
    row.unconstrained_file = r.String("unconstrained_file");
  }
  return ladder;
}

void LadderOptions::Validate() const {
  for (const double t : {first_thrust_n, last_thrust_n}) {
    if (!std::isfinite(t) || t <= cr3bp::kMinThrustN || t > cr3bp::kMaxThrustN) {
      throw InputError(thrust_n_field + Format(": each end must be a thrust in (%g, %g] N, got %g",
                                               cr3bp::kMinThrustN,
                                               cr3bp::kMaxThrustN,
                                               t));
    }
  }
  if (first_thrust_n == last_thrust_n) {
    throw InputError(thrust_n_field +
                     Format(": the range %g..%g is one point", first_thrust_n, last_thrust_n));
  }
  if (points < 2) throw InputError(points_field + Format(" must be >= 2, got %d", points));
  if (families < 1) {
    throw InputError(families_field + Format(" must be >= 1, got %d", families));
  }
  if (scan_n_rev && ((*scan_n_rev)[0] < 1 || (*scan_n_rev)[0] > (*scan_n_rev)[1])) {
    throw InputError(scan_n_rev_field + Format(" must be A..B with 1 <= A <= B, got %d..%d",
                                               (*scan_n_rev)[0],
                                               (*scan_n_rev)[1]));
  }
  if (max_wall_s < 0.0 || !std::isfinite(max_wall_s)) {
    throw InputError(max_wall_s_field + Format(" must be > 0, got %g", max_wall_s));
  }
}

shooting::IndirectSolution ReadTrackedStart(const cr3bp::Case& c,
                                            const std::string& path,
                                            const std::string& field) {
  shooting::RecordedExtremal start =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  if (!start.IsConverged() || !start.solution.touches.empty()) {
    throw InputError(field + ": " + path +
                     " must be a converged extremal without touches (the family without the "
                     "bound: the _unconstrained file beside a bounded one)");
  }
  return std::move(start.solution);
}

std::vector<double> LadderLevels(const LadderOptions& o, double case_thrust_n) {
  // The walk starts at the case's thrust: a range that does not hold it is widened to it.
  const double hi = std::max({o.first_thrust_n, o.last_thrust_n, case_thrust_n});
  const double lo = std::min({o.first_thrust_n, o.last_thrust_n, case_thrust_n});
  std::vector<double> levels;
  for (int k = 1; k + 1 < o.points; ++k) {
    levels.push_back(RoundedLevel(hi * std::pow(lo / hi, static_cast<double>(k) / (o.points - 1))));
  }
  levels.push_back(hi);
  levels.push_back(lo);
  levels.push_back(case_thrust_n);
  for (const PublishedLadderLevel& p : ZhengTopputoFuelLadder()) {
    if (p.thrust_n >= lo && p.thrust_n <= hi) levels.push_back(p.thrust_n);
  }
  std::sort(levels.begin(), levels.end(), std::greater<>());
  // Levels within 1 % are one, the case's or the table's where one of them is in the pair
  // (the range's ends are kept as given).
  const auto named = [&](double t) {
    if (t == case_thrust_n) return true;
    for (const PublishedLadderLevel& p : ZhengTopputoFuelLadder()) {
      if (p.thrust_n == t) return true;
    }
    return t == hi || t == lo;
  };
  std::vector<double> merged;
  for (double t : levels) {
    if (!merged.empty() && std::abs(merged.back() - t) <= 1e-2 * t) {
      if (named(t) && !named(merged.back())) merged.back() = t;
      continue;
    }
    merged.push_back(t);
  }
  return merged;
}

LadderResult RunLadder(const cr3bp::Case& c, const LadderOptions& o) {
  o.Validate();
  std::error_code error;
  std::filesystem::create_directories(o.dir, error);
  if (error) throw InputError(o.dir_field + ": cannot create " + o.dir + ": " + error.message());
  const Walk walk{c, o, Clock::now()};
  LadderResult result;
  std::vector<double> levels = LadderLevels(o, c.spacecraft.thrust_n);
  std::map<double, LadderLevel, std::greater<>> done = Resumed(c, o, levels);
  // The levels an earlier run put in between.
  for (const auto& [thrust, level] : done) {
    if (std::find(levels.begin(), levels.end(), thrust) == levels.end()) levels.push_back(thrust);
  }
  std::sort(levels.begin(), levels.end(), std::greater<>());
  const std::size_t start =
      std::find(levels.begin(), levels.end(), c.spacecraft.thrust_n) - levels.begin();
  if (!done.empty()) {
    Say(o, Format("resuming %s/ladder.json: %zu levels done", o.dir.c_str(), done.size()));
  }
  // The ladder's files from the levels done, rewritten whole after each level.
  const auto write = [&] {
    result.levels.clear();
    for (const auto& [thrust, l] : done) result.levels.push_back(l);
    result.wall_s = std::chrono::duration<double>(Clock::now() - walk.start).count();
    WriteFileAtomically((std::filesystem::path(o.dir) / "ladder.json").string(),
                        json_io::Dump(ToJson(c, o, result)));
    WriteFileAtomically((std::filesystem::path(o.dir) / "ladder.md").string(),
                        ToMarkdown(c, result));
  };
  auto finish_level = [&](LadderLevel level) {
    const double t = level.thrust_n;
    done[t] = std::move(level);
    write();
    const LadderLevel& l = done[t];
    Say(o,
        l.fastest ? Format("level %g N done: fastest N_rev %d, tf %.9f TU",
                           t,
                           *l.fastest,
                           RowOf(done[t].rows, *l.fastest)->tf)
                  : Format("level %g N done: no converged family", t));
  };
  for (auto& [thrust, level] : done) {
    if (walk.JudgeAgain(&level)) write();
  }
  if (done.count(levels[start]) == 0) finish_level(walk.Start());
  // Down in thrust, then up, each from its neighbour.
  const auto reached = [](const LadderLevel& level) {
    return std::any_of(level.rows.begin(), level.rows.end(), [](const LadderRow& r) {
      return r.unconstrained.has_value() || !r.unconstrained_file.empty();
    });
  };
  // Down in thrust, then up, each level from its neighbour. Where no family of the window
  // reaches the next level, a level halfway (geometrically) is put in between and reached
  // first: the families live over a span of thrust that narrows as the counts grow (10 N's
  // N_rev 7 from above 10 N down to 5.46 N, 1.56 N's N_rev 31 over 17 %). Only between levels
  // within kFinestGap of each other are the next counts sought by rotation at the old level.
  for (const int direction : {1, -1}) {
    std::size_t i = start;
    while (true) {
      const std::size_t from_index = i;
      i += direction;
      if (i >= levels.size()) break;
      if (done.count(levels[i]) != 0) {
        if (reached(done.at(levels[i]))) continue;
        // A level that no family reached is where an earlier run stopped: tried again, so
        // that a rerun resumes the walk there (with the same build it stops there again).
        done.erase(levels[i]);
      }
      if (o.interrupt && o.interrupt()) {
        result.interrupted = true;
        result.stopped.push_back(Format("interrupted before %g N", levels[i]));
        break;
      }
      if (walk.Remaining() <= 0.0) {
        result.timed_out = true;
        result.stopped.push_back(Format("the wall budget ran out before %g N", levels[i]));
        break;
      }
      LadderLevel& from = done.at(levels[from_index]);
      walk.ReadBack(&from);
      const double gap = std::max(from.thrust_n, levels[i]) / std::min(from.thrust_n, levels[i]);
      LadderLevel level = walk.Step(from, levels[i], gap < kFinestGap);
      if (!reached(level) && gap >= kFinestGap) {
        const double half = std::sqrt(from.thrust_n * levels[i]);
        Say(o, Format("no family reached %g N: a level at %.4g N first", levels[i], half));
        levels.insert(levels.begin() + static_cast<std::ptrdiff_t>(direction > 0 ? i : i + 1),
                      RoundedLevel(half));
        i = from_index;
        if (direction < 0) ++i;  // from moved one place down the list
        continue;
      }
      const bool any = reached(level);
      finish_level(std::move(level));
      if (!any) {
        result.stopped.push_back(
            Format("no family of %g N reached %g N", levels[from_index], levels[i]));
        break;
      }
    }
  }
  write();
  result.plots = PlotLadder(c, result, o.dir);
  return result;
}

nlohmann::json ToJson(const cr3bp::Case& c, const LadderOptions& o, const LadderResult& r) {
  using Json = nlohmann::json;
  const double days = c.units.TimeUnitDays();
  Json rows = Json::array(), fastest = Json::array();
  for (const LadderLevel& level : r.levels) {
    for (const LadderRow& row : level.rows) {
      rows.push_back({{"thrust_n", row.thrust_n},
                      {"n_rev", row.n_rev},
                      {"converged", row.converged},
                      {"tf", row.converged ? Json(row.tf) : Json()},
                      {"tf_days", row.converged ? Json(row.tf * days) : Json()},
                      {"unconstrained_tf", row.converged ? Json(row.unconstrained_tf) : Json()},
                      {"m_p", row.converged ? Json(row.m_p) : Json()},
                      {"min_altitude_km", row.converged ? Json(row.min_altitude_km) : Json()},
                      {"touches", row.touches},
                      {"tracked", row.tracked},
                      {"route", row.route},
                      {"file", row.file},
                      {"unconstrained_file", row.unconstrained_file}});
    }
    if (level.fastest) {
      const LadderRow* best = nullptr;
      for (const LadderRow& row : level.rows) {
        if (row.n_rev == *level.fastest && row.converged) best = &row;
      }
      fastest.push_back({{"thrust_n", level.thrust_n},
                         {"n_rev", best->n_rev},
                         {"tf", best->tf},
                         {"tf_days", best->tf * days},
                         {"thrust_times_tf_n_days", level.thrust_n * best->tf * days}});
    }
  }
  Json j = json_io::SolutionHeader("ladder", c);
  j["description"] =
      "Minimum-time families over thrust levels (validation/ladder.h). rows: one per level and "
      "family (n_rev), under the case's altitude bound (min_altitude_bound_km; null: none), tf in "
      "TU of the case's units and days, unconstrained_tf (TU) the family's without the bound, m_p "
      "the consumed mass fraction, converged as the "
      "family's indirect file (file, relative to this one) says, route how it was reached "
      "(or where its route stopped); unconstrained_file the family's extremal without the "
      "bound, from which the next level was followed. fastest: per level, the converged family "
      "of least tf, and thrust times tf (N days). inserted_levels: the levels put halfway "
      "between two planned ones that no family of the window reached from one to the other. "
      "wall_s: the last run's wall time (a resumed run counts only its own).";
  j["min_altitude_bound_km"] = c.approx.min_altitude_km ? Json(*c.approx.min_altitude_km) : Json();
  j["range_n"] = {o.first_thrust_n, o.last_thrust_n};
  j["tracked_source"] = o.tracked_source;
  j["scan_n_rev"] = o.scan_n_rev ? Json(*o.scan_n_rev) : Json();
  j["points"] = o.points;
  j["families"] = o.families;
  Json inserted = Json::array();
  const std::vector<double> planned = LadderLevels(o, c.spacecraft.thrust_n);
  for (const LadderLevel& level : r.levels) {
    if (std::find(planned.begin(), planned.end(), level.thrust_n) == planned.end()) {
      inserted.push_back(level.thrust_n);
    }
  }
  j["inserted_levels"] = inserted;
  j["rows"] = rows;
  j["fastest"] = fastest;
  j["stopped"] = r.stopped;
  j["timed_out"] = r.timed_out;
  j["wall_s"] = r.wall_s;
  return j;
}

std::string ToMarkdown(const cr3bp::Case& c, const LadderResult& r) {
  const double days = c.units.TimeUnitDays();
  std::string out = "# Minimum-time ladder, case " + c.name + "\n\n## The families per level\n\n";
  out +=
      "| thrust (N) | N_rev | converged | tf (TU) | tf (days) | m_p | min altitude (km) | "
      "touches | route |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const LadderLevel& level : r.levels) {
    for (const LadderRow& row : level.rows) {
      const bool best = level.fastest && *level.fastest == row.n_rev && row.converged;
      out += Format("| %g | %s%d%s | %s | %s | %s | %s | %s | %d | %s |\n",
                    row.thrust_n,
                    best ? "**" : "",
                    row.n_rev,
                    best ? "**" : "",
                    row.converged ? "yes" : "no",
                    row.converged ? Format("%.8f", row.tf).c_str() : "",
                    row.converged ? Format("%.4f", row.tf * days).c_str() : "",
                    row.converged ? Format("%.6f", row.m_p).c_str() : "",
                    row.converged ? Format("%.1f", row.min_altitude_km).c_str() : "",
                    row.touches,
                    row.route.c_str());
    }
  }
  out +=
      "\n## The fastest family per level\n\nThe fastest family per level (bold above), and the "
      "published minimum-fuel tf at the "
      "same thrust (Zheng and Topputo), which can only be longer:\n\n"
      "| thrust (N) | N_rev | tf (days) | T tf (N days) | published fuel tf (days) |\n"
      "|---|---|---|---|---|\n";
  for (const LadderLevel& level : r.levels) {
    if (!level.fastest) continue;
    double tf = 0.0;
    for (const LadderRow& row : level.rows) {
      if (row.n_rev == *level.fastest && row.converged) tf = row.tf * days;
    }
    std::string published;
    for (const PublishedLadderLevel& p : ZhengTopputoFuelLadder()) {
      if (std::abs(p.thrust_n - level.thrust_n) < 1e-9) published = Format("%.4f", p.tf_days);
    }
    out += Format("| %g | %d | %.4f | %.3f | %s |\n",
                  level.thrust_n,
                  *level.fastest,
                  tf,
                  level.thrust_n * tf,
                  published.c_str());
  }
  std::string tracked;
  for (const LadderLevel& level : r.levels) {
    for (const LadderRow& row : level.rows) {
      if (!row.tracked) continue;
      std::string published;
      for (const PublishedLadderLevel& p : ZhengTopputoFuelLadder()) {
        if (std::abs(p.thrust_n - row.thrust_n) < 1e-9 && row.converged) {
          published = Format("%.4f | %+.2f %%",
                             p.tf_days / 1.1,
                             100.0 * (row.unconstrained_tf * days / (p.tf_days / 1.1) - 1.0));
        }
      }
      if (published.empty()) published = " | ";
      tracked += row.converged
                     ? Format("| %g | %d | %.4f | %.4f | %s |\n",
                              row.thrust_n,
                              row.n_rev,
                              row.unconstrained_tf * days,
                              row.tf * days,
                              published.c_str())
                     : Format("| %g | %d | not reached | | | |\n", row.thrust_n, row.n_rev);
    }
  }
  if (!tracked.empty()) {
    out +=
        "\n## The start file's family\n\nFollowed from the start as far as it goes; tf "
        "without the bound and under it, and the published minimum-fuel tf / 1.1 (the "
        "published 10 N entry is 1.1 times the N_rev 7 minimum time):\n\n"
        "| thrust (N) | N_rev | tf (days) | tf under the bound (days) | published fuel tf / 1.1 "
        "(days) | tf against it |\n|---|---|---|---|---|---|\n" +
        tracked;
  }
  if (!r.stopped.empty()) out += "\n## Where the walk stopped\n\n";
  for (const std::string& s : r.stopped) out += "- " + s + "\n";
  return out;
}

PlotResult PlotLadder(const cr3bp::Case& c, const LadderResult& r, const std::string& dir) {
  const double days = c.units.TimeUnitDays();
  // One block per family (gnuplot's index), by thrust; then the fastest envelope.
  std::map<int, std::vector<const LadderRow*>> families;
  for (const LadderLevel& level : r.levels) {
    for (const LadderRow& row : level.rows) {
      if (row.converged) families[row.n_rev].push_back(&row);
    }
  }
  std::string dat = "# thrust_n tf_days thrust_times_tf_n_days, one block per N_rev\n";
  std::string tf_plot, ttf_plot;
  int index = 0;
  for (const auto& [n_rev, rows] : families) {
    dat += Format("# N_rev %d\n", n_rev);
    for (const LadderRow* row : rows) {
      dat += Format(
          "%.10g %.10g %.10g\n", row->thrust_n, row->tf * days, row->thrust_n * row->tf * days);
    }
    dat += "\n\n";
    const std::string clause =
        Format("'ladder.dat' index %d using 1:%%d with linespoints pt 7 ps 0.6 title 'N_rev %d', ",
               index++,
               n_rev);
    tf_plot += Format(clause.c_str(), 2);
    ttf_plot += Format(clause.c_str(), 3);
  }
  std::string envelope = "# thrust_n tf_days thrust_times_tf_n_days of the fastest family\n";
  for (const LadderLevel& level : r.levels) {
    for (const LadderRow& row : level.rows) {
      if (level.fastest && row.n_rev == *level.fastest && row.converged) {
        envelope += Format(
            "%.10g %.10g %.10g\n", row.thrust_n, row.tf * days, row.thrust_n * row.tf * days);
        break;
      }
    }
  }
  const std::string fastest =
      "'ladder_fastest.dat' using 1:%d with lines lw 3 lc rgb 'black' title 'fastest'\n";
  const std::string head =
      "set terminal pngcairo size 900,560\nset logscale x\nset xlabel 'T_{max} (N)'\n"
      "set key outside right\nset grid\n";
  GnuplotJob job;
  job.images = {"ladder_tf.png", "ladder_thrust_tf.png"};
  job.script_file = "ladder.gp";
  job.files = {
      {"ladder.dat", dat},
      {"ladder_fastest.dat", envelope},
      {"ladder.gp",
       head + "set output 'ladder_tf.png.tmp'\nset logscale y\nset ylabel 't_f (days)'\n" +
           "set title " + GnuplotQuoted("Minimum time per family, case " + c.name) + "\nplot " +
           tf_plot + Format(fastest.c_str(), 2) + "unset output\nunset logscale y\n" +
           "set output 'ladder_thrust_tf.png.tmp'\nset ylabel 'T_{max} t_f (N days)'\n" +
           "set title " + GnuplotQuoted("T_{max} t_f per family and the fastest envelope") +
           "\nplot " + ttf_plot + Format(fastest.c_str(), 3) + "unset output\n"}};
  return RunGnuplot(job, dir);
}

}  // namespace lt3b::validation
