#ifndef LT3B_SHOOTING_SOLUTION_IO_H_
#define LT3B_SHOOTING_SOLUTION_IO_H_

// The indirect solution file (docs/formats.md, "indirect.json") and the extremal's CSV.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/trajectory.h"
#include "shooting/altitude_continuation.h"
#include "shooting/shooting_solver.h"
#include "shooting/thrust_continuation.h"

namespace lt3b::shooting {

// How a solution was reached, for the file: "direct" or "target continuation", the Ceres
// iterations and wall time over every solve tried, and the file the guess came from.
struct SolveRecord {
  std::string method = "direct";
  ShootingStatus status = ShootingStatus::kNotConverged;
  std::string message;
  int iterations = 0;
  double wall_s = 0.0;
  std::string source;
  // Those of the solve that decided status; none when no solve ran (a failed estimate).
  std::optional<SolveTolerances> tolerances;
  // The continuation on the altitude bound that produced the solution, when one ran: its end,
  // the bounds it ran between (km), the active-set changes and the accepted points.
  struct Altitude {
    std::string termination;
    double start_bound_km = 0.0;
    double reached_bound_km = 0.0;
    std::vector<std::string> changes;
    std::vector<AltitudePathPoint> path;
  };
  std::optional<Altitude> altitude;
  // The continuation in thrust that carried the family here, when one ran: the thrust it
  // started from (N), how it ended, and its accepted points (thrust N, tf TU, dtf/dT TU/N).
  struct Thrust {
    double from_thrust_n = 0.0;
    std::string termination;
    std::vector<ThrustPathPoint> path;
  };
  std::optional<Thrust> thrust;
};

// A solution with the record of how it was reached: the two halves of an indirect file (ToJson)
// and the report's indirect column (validation::Report).
struct RecordedExtremal {
  IndirectSolution solution;
  SolveRecord record;

  // The record's status decides: a continuation on the bound that stopped short returns a
  // solution converged for a lower bound than the case's.
  bool IsConverged() const { return record.status == ShootingStatus::kConverged; }
};

// arrival: the halo of a free-phase solve (none: the fixed point), and fixed_point the extremal
// of the same family to the fixed target that the phase was freed from, written beside it.
nlohmann::json ToJson(const IndirectSolution& solution,
                      const SolveRecord& record,
                      const cr3bp::Case& c,
                      const HaloArrival* arrival = nullptr,
                      const IndirectSolution* fixed_point = nullptr);
// The file of the family's extremal without the bound, kept beside a constrained one (record is
// the constrained one's): the start of the continuation on the bound, and of problems that know
// no bound (lt3b fuel). Its case has no minimum altitude, so that it says which problem it solves.
nlohmann::json UnconstrainedToJson(const IndirectSolution& unconstrained,
                                   SolveRecord record,
                                   cr3bp::Case c);

// The extremal a file written for case c states, re-derived from its numbers: lambda0, tf, the
// touches' times and multipliers and a free phase's tau (on the halo of its arrival) re-integrated
// and judged by CheckConvergence with the file's tolerances (the defaults for a file that records
// none), so that the altitudes, jumps and trajectory are recomputed, not trusted. The record holds
// the file's status (how the solve that wrote it ended; "converged" must agree), tolerances and
// the rest of what ToJson wrote of it (method, message, source, iterations, wall time, the
// continuations' paths), and the solution the residual of the solve, so that ToJson writes the file
// again as it was. InputError names the file and the field of anything missing, malformed,
// belonging to another case, or an n_rev the re-integration does not count.
RecordedExtremal IndirectSolutionFromJson(const nlohmann::json& j,
                                          const cr3bp::Case& c,
                                          const std::string& source);

// extremal, read from a file for problem (IndirectSolutionFromJson) and converged there, judged
// again by a re-integration at check_tolerance (both RKF78 tolerances; the LU and VU rule as the
// file states it) when the file was judged looser, and where it misses there solved again from its
// numbers with the solve's integration ten times tighter per solve down to check_tolerance
// (SolveTighter). Over 33-56 revolutions 1e-14 shares the solve's truncation error: files of
// docs/ladder judged converged there ended up to 7.6e-9 VU from the target at 1e-16. The record
// keeps its method, source and continuations; its status, message and tolerances become the
// judgement's, its iterations and wall time add the solves'. A file judged at check_tolerance or
// tighter, or not converged, is none: nothing to judge again. report, if set, gets the judgement
// and one line per solve.
std::optional<RecordedExtremal> JudgedAgain(
    const ShootingProblem& problem,
    RecordedExtremal extremal,
    double check_tolerance,
    const std::function<void(const std::string&)>& report = {});

// t, synodic state, m and the unit thrust vector (synodic), one row per sample.
std::string TrajectoryCsv(const cr3bp::Trajectory& trajectory);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_SOLUTION_IO_H_
