#ifndef LT3B_APP_STAGES_H_
#define LT3B_APP_STAGES_H_

// The stages that several subcommands run (approx, shoot, scan, verify), each with its command-line
// options and its lines of output, so that every command prints a stage the same way.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"
#include "indirect/guess_io.h"
#include "shooting/shoot_pipeline.h"

namespace lt3b::app {

struct ApproxOptions {
  std::string from;  // polish this solution file instead of running the swarm
  bool quiet = false;
  approx::ApproxSettings settings;  // --no-polish, --threads, --optimizer, --arrival
};
// --arrival point|halo, refused before any stage runs when it is neither. `approx` binds it to
// its settings; the stages after the approximate one (shoot, verify, scan) to ShootOptions.
void AddArrivalOption(CLI::App* cmd, cr3bp::Arrival* arrival);
// --optimizer and --threads: what every command that runs the swarm takes (scan offers no more).
void AddSwarmOptions(CLI::App* cmd, ApproxOptions* options);
// AddSwarmOptions, --from, --no-polish and --quiet.
void AddApproxOptions(CLI::App* cmd, ApproxOptions* options);

struct ApproxRun {
  approx::ApproxSolver::Options options;
  approx::ApproxSolver::Summary summary;
  approx::ApproxSolution solution;

  // The solution file: the solution serialised with the tolerances and arrival it was solved with.
  nlohmann::json File(const cr3bp::Case& c) const;
};
// The swarm and polish (or the polish of options.from) with N_rev fixed to nrev if set; prints
// the summary on stdout and the progress on stderr unless quiet.
ApproxRun RunApprox(const cr3bp::Case& c, std::optional<int> nrev, const ApproxOptions& options);

// The flags are the pipeline's settings (shooting::ShootSettings), shared with the Python module.
using ShootOptions = shooting::ShootSettings;
void AddShootOptions(CLI::App* cmd, ShootOptions* options);

struct ShotExtremal {
  shooting::PipelineSummary summary;
  shooting::IndirectSolution solution;

  // The solution file: the solution serialised with its record, and its arrival and fixed point
  // when the phase was free.
  nlohmann::json File(const cr3bp::Case& c) const;
  // Converged, and of the family asked for (ShootOptions::family) when one was.
  bool Succeeded() const { return solution.converged && summary.family_missed.empty(); }
};
// The costate estimate, the solve and the continuation from approx's thrust history; prints each
// stage and the re-integrated result, and flags an extremal below the case's minimum altitude or
// through a primary (validation::CheckAltitudes).
ShotExtremal Shoot(const cr3bp::Case& c,
                   const approx::ApproxSolution& approx,
                   const ShootOptions& options,
                   const std::string& source);
// A converged extremal without touches of from_case, read from path (lt3b follow --from, verify
// --follow-from): the start of a continuation in thrust. InputError names flag and path.
shooting::RecordedExtremal ReadFollowStart(const cr3bp::Case& from_case,
                                           const std::string& path,
                                           const std::string& flag);
// The start of verify --follow-from: path, a converged extremal without touches of case c at
// another thrust (read from the file's engine: c's mass and exhaust velocity). InputError names
// flag for a file of another case, of c's own thrust, or with --arrival halo (the continuation
// is of the fixed target).
struct FollowStart {
  std::string path;
  double from_thrust_n = 0.0;
  shooting::RecordedExtremal extremal;
};
FollowStart ReadFollowFrom(const cr3bp::Case& c,
                           const std::string& path,
                           const ShootOptions& options,
                           const std::string& flag);
// The extremal at c's thrust reached from start's family by continuation in thrust, the next
// counts taking over by rotation where it ends short unless options.family asks for it alone
// (shooting::WalkInThrust, the bound applied at c's thrust); printed as Shoot prints its.
ShotExtremal FollowFrom(const cr3bp::Case& c,
                        const FollowStart& start,
                        const ShootOptions& options);
// The same from a costate guess file's contents (lt3b shoot --guess).
ShotExtremal ShootFromGuess(const cr3bp::Case& c,
                            const indirect::CostateGuessFile& guess,
                            const ShootOptions& options,
                            const std::string& source);

}  // namespace lt3b::app

#endif  // LT3B_APP_STAGES_H_
