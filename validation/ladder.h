#ifndef LT3B_VALIDATION_LADDER_H_
#define LT3B_VALIDATION_LADDER_H_

// The minimum-time families over a range of thrust levels (`lt3b ladder`): at each level the
// fastest family and its neighbours in N_rev, each level reached from its neighbour.
// 1. The start, at the case's own thrust: a scan over the case's N_rev box (validation/scan.h),
//    whose families without the bound are the first window; with a start file, its family too,
//    followed as far as it goes.
// 2. From a level to the next, outward from the start both ways: every family of the window
//    followed in thrust without the bound (shooting::SolveByThrustContinuation, which keeps the
//    count), the bound applied at the new level (shooting::RespectAltitudeBound).
// 3. Going down in thrust each family ends where its cost multiplier vanishes (and its tf
//    climbs steeply: shooting/thrust_continuation.h) and the next count takes over. So at the new
//    level the counts beyond the fastest in the direction they grow (up going down in thrust),
//    families - 1 of them and at least one, come by rotation (shooting::
//    SolveByRevolutionContinuation), each from the last.
// 4. The window at the new level: the fastest feasible family and its neighbours in count.
// Where no family of the window reaches the next level, a level halfway (geometrically) is put
// in between and reached first (ladder.json's inserted_levels).
// Each level's files are written whole, then the ladder's file, before the next level starts;
// a rerun with the same settings reads the ladder's file and the families' files of its last
// levels and goes on from there; a level that no family reached is computed again. Every solve
// is judged at RKF78 1e-16 and tightened down to 1e-16 (ladder.cc says why); a rerun first judges
// the files of earlier runs judged looser again at 1e-16, solves those that miss again
// (shooting::JudgedAgain) and rewrites them and their rows. The walk starts at the case's thrust;
// a range that does not hold it is widened to it.

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "shooting/shoot_pipeline.h"
#include "validation/plot.h"

namespace lt3b::validation {

// The published minimum-fuel ladder of the same problem (Zheng and Topputo's continuation in
// thrust, 1500 kg, Isp 3000 s): thrust (N) and tf (days); its levels join the ladder's.
struct PublishedLadderLevel {
  double thrust_n;
  double tf_days;
};
const std::vector<PublishedLadderLevel>& ZhengTopputoFuelLadder();

struct LadderOptions {
  double first_thrust_n = 20.0;  // the range's ends, either order, in (0.5, 50] N
  double last_thrust_n = 0.6;
  int points = 12;   // log-spaced levels over the range (>= 2), the ends included
  int families = 3;  // the window: the fastest and its neighbours, this many counts (>= 1)
  int max_rotations_per_level = 40;
  // The start scan's counts (none: the case's N_rev box) and its guides' swarm threads.
  std::optional<std::array<int, 2>> scan_n_rev;
  int threads = 0;
  // A family followed from the start as far as it goes (its unconstrained extremal at the
  // case's thrust), beside the window.
  std::optional<shooting::IndirectSolution> tracked;
  std::string tracked_source;
  // The output directory; each level's families go to <dir>/<level>/ (ladder.cc: LevelDir).
  std::string dir;
  double max_wall_s = 0.0;  // 0: none; else no level starts after it
  std::function<void(const std::string&)> progress;
  // The caller's cancellation (the Python module's Ctrl-C), asked before each level and each
  // continuation step: true ends the walk there, the levels finished kept for a rerun.
  std::function<bool()> interrupt;
  // The names InputError gives the fields (the command line's "--thrust-n", ...).
  std::string thrust_n_field = "thrust_n";
  std::string points_field = "points";
  std::string families_field = "families";
  std::string scan_n_rev_field = "scan_nrev";
  std::string max_wall_s_field = "max_wall_s";
  std::string dir_field = "out";
  std::string tracked_field = "from";

  // Throws InputError naming the field.
  void Validate() const;
};

// The family a ladder follows from its start (LadderOptions::tracked): the extremal of case c in
// the file at path, converged and without touches (the family without the bound). InputError
// naming field (and the file) for anything else.
shooting::IndirectSolution ReadTrackedStart(const cr3bp::Case& c,
                                            const std::string& path,
                                            const std::string& field);

// One family at one level.
struct LadderRow {
  double thrust_n = 0.0;
  int n_rev = 0;
  bool converged = false;  // the extremal under the case's bound (or without, if none)
  double tf = 0.0;
  double unconstrained_tf = 0.0;  // the family's without the bound (tf when the bound is idle)
  double m_p = 0.0;
  double min_altitude_km = 0.0;
  int touches = 0;
  bool tracked = false;  // the start file's family
  std::string route;     // how it was reached, or where the route stopped
  std::string file;      // relative to the directory; empty when nothing was written
  std::string unconstrained_file;
  // Kept in memory for the next level: the extremal without the bound.
  std::optional<shooting::IndirectSolution> unconstrained;
};

struct LadderLevel {
  double thrust_n = 0.0;
  std::vector<LadderRow> rows;  // by count
  std::optional<int> fastest;   // n_rev of the fastest converged row
};

struct LadderResult {
  std::vector<LadderLevel> levels;   // by thrust, descending
  std::vector<std::string> stopped;  // where a direction of the walk ended early, and why
  bool timed_out = false;
  bool interrupted = false;  // LadderOptions::interrupt said so
  double wall_s = 0.0;
  PlotResult plots;  // PlotLadder's, once the walk has ended
};

// ladder.json as RunLadder writes it (ToJson): the settings a rerun must repeat to resume, and
// the rows without their extremals (each row's files hold those).
struct LadderFile {
  std::string case_name;
  std::array<double, 2> range_n{};  // the range as given (N), either order
  int points = 0;
  int families = 0;
  std::string tracked_source;
  std::optional<std::array<int, 2>> scan_n_rev;
  std::vector<LadderRow> rows;  // in the file's order
};

// Reads path (a ladder.json). With start, the case the ladder started from, the file's header
// must belong to it; without, only its kind is checked (the case of another level differs from
// the start's in thrust). InputError names the file and the field.
LadderFile ReadLadderFile(const std::string& path, const cr3bp::Case* start = nullptr);

// The levels of the range: log-spaced, the case's own and the published ladder's inside it,
// merged where within 0.1 % of each other; descending.
std::vector<double> LadderLevels(const LadderOptions& options, double case_thrust_n);

// Runs the ladder for c (its thrust is the start; its minimum altitude, if any, the bound),
// creating options.dir (InputError naming dir_field when it cannot).
LadderResult RunLadder(const cr3bp::Case& c, const LadderOptions& options);

nlohmann::json ToJson(const cr3bp::Case& c, const LadderOptions& options, const LadderResult& r);
std::string ToMarkdown(const cr3bp::Case& c, const LadderResult& r);
// ladder_tf.png (tf per family against thrust, log-log) and ladder_thrust_tf.png (T tf per
// family and the fastest envelope), beside their data (ladder.dat, ladder_fastest.dat) and
// script (ladder.gp) in dir; RunGnuplot's result.
PlotResult PlotLadder(const cr3bp::Case& c, const LadderResult& r, const std::string& dir);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_LADDER_H_
