#ifndef LT3B_SHOOTING_SHOOT_PIPELINE_H_
#define LT3B_SHOOTING_SHOOT_PIPELINE_H_

// From a thrust history to a checked extremal: the costate estimate (indirect/), the direct
// solve, and the target continuation when the direct solve fails. `lt3b shoot`, `scan` and
// `verify` all run this one sequence.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cr3bp/trajectory.h"
#include "indirect/costate_estimate.h"
#include "shooting/altitude_continuation.h"
#include "shooting/multiple_shooting.h"
#include "shooting/revolution_continuation.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"
#include "shooting/target_continuation.h"
#include "shooting/thrust_continuation.h"

namespace lt3b::shooting {

struct PipelineOptions {
  indirect::EstimateOptions estimate;
  ShootingSolver::Options solver;
  // The direct solve by multiple shooting over this many segments when > 1 (shooting/README.md:
  // from the approximate guesses it does not converge yet; single shooting does).
  int segments = 1;
  // For the direct solve; the continuation's last step has its own (ContinuationOptions).
  Tightening tightening;
  bool continuation = true;
  // When the extremal found (direct, or by the continuation to the nearest count) has another
  // revolution count than the guide's, continue on the target to the guide's count as well, and
  // return that extremal if it is reached: a scan's row is then its own family when it can be
  // (on 5 N the N_rev 9 and 10 guides both solve directly to the N_rev 8 extremal).
  bool keep_family = false;
  // The revolution count the caller asked for (`--nrev N`): the extremal returned is of family
  // N. After keep_family's continuation to it, an extremal of another count is rotated to N one
  // revolution at a time (SolveByRevolutionContinuation, before the bound); where a rotation
  // stops, the extremal reached so far is returned and PipelineSummary::family_missed says
  // where and why. None: the guide's count is a hint, and any family found is the result.
  std::optional<int> family;
  ContinuationOptions continuation_options;
  // When the problem has a minimum altitude and the extremal found passes below it, the
  // continuation on the bound (shooting/altitude_continuation.h) returns the extremal with its
  // touches; the unconstrained one is kept in the summary.
  bool altitude_bound = true;
  AltitudeContinuationOptions altitude_continuation;
  // Called with one line of text as each stage ends: the progress of a long run.
  std::function<void(const std::string&)> progress;
  // The caller's cancellation (the Python module's Ctrl-C), asked between the stages and before
  // each step of the continuations (it replaces their own interrupt when set): once true, what is
  // left is skipped and PipelineSummary::interrupted says so. None by default.
  std::function<bool()> interrupt;
};

// The few settings a user of the pipeline chooses (`lt3b shoot`'s flags, the Python module's
// keyword arguments), and the PipelineOptions they give: one mapping, so that every front end
// runs the same solve from the same inputs.
struct ShootSettings {
  int max_iterations = ShootingSolver::Options{}.max_iterations;
  bool dogleg = false;  // Powell's dogleg instead of Levenberg-Marquardt
  bool no_continuation = false;
  int segments = 1;
  // RKF78 abs = rel tolerance of the propagations inside the solve, and of the re-integration
  // that decides converged.
  double solve_tolerance = ShootingSolver::Options{}.propagation.rel_tolerance;
  double check_tolerance = ShootingSolver::Options{}.reintegration.rel_tolerance;
  bool keep_family = false;   // PipelineOptions::keep_family; set by scan, not a flag
  std::optional<int> family;  // PipelineOptions::family: the commands' --nrev
  // The paper's fixed target, or the insertion phase on the target's halo free
  // (FreeTheArrivalPhase); the problem carries the halo (WithArrival).
  cr3bp::Arrival arrival = cr3bp::Arrival::kPoint;
  // The name InputError gives the arrival (the command line's "--arrival").
  std::string arrival_field = "arrival";

  PipelineOptions ToPipelineOptions() const;
  // The problem of case c with this arrival: for kHalo the target corrected onto its halo
  // (cr3bp::CorrectCaseTarget, as `lt3b halo --case` does). Throws InputError naming
  // arrival_field for a target that is not a perpendicular y = 0 crossing, and
  // RunFailure (cr3bp/input_error.h) when the halo's correction does not converge.
  ShootingProblem WithArrival(const cr3bp::Case& c) const;
};

struct PipelineSummary {
  indirect::CostateGuess guess;
  ShootingSolver::Summary direct;  // the direct solve's, by single or multiple shooting
  std::vector<ContinuationSummary> continuations;  // those tried, in order
  // The rotations toward PipelineOptions::family, in order, and, when the family was not
  // reached, where its route stopped (empty when it was, or none was asked for).
  std::vector<RevolutionContinuationSummary> rotations;
  std::string family_missed;
  // The extremal of the problem without the altitude bound, when the bound made a difference
  // (the returned solution is then the constrained one).
  std::optional<IndirectSolution> unconstrained;
  AltitudeContinuationSummary altitude;
  // With a free arrival phase: the fixed-point extremal it was freed from (the pipeline's result
  // on the fixed target, bound and all) and the free-phase solve's summary.
  std::optional<IndirectSolution> fixed_point;
  ShootingSolver::Summary free_phase;
  std::optional<HaloArrival> arrival;  // the problem's, when it had one
  SolveRecord record;  // the method that produced the returned solution, totals over all solves
  // The estimate succeeded and some solve produced an extremal to report (converged or not).
  bool has_solution = false;
  // PipelineOptions::interrupt returned true: the stages after it did not run.
  bool interrupted = false;

  // record.status is the pipeline's termination: the status of the solve that decided it.
  bool IsSolutionUsable() const { return record.status == ShootingStatus::kConverged; }
  // The record: method, status, iterations, time and message, one line.
  std::string BriefReport() const;
  // The record, then one line per stage that ran.
  std::string FullReport() const;
};

// The extremal from guide.front() to problem.target that follows guide's thrust history; guide
// must be dense and accurate (the accepted steps of an RKF78 propagation) with n_rev
// revolutions. Failure is a status in summary.
IndirectSolution ShootFromThrustHistory(const ShootingProblem& problem,
                                        const cr3bp::Trajectory& guide,
                                        int n_rev,
                                        const PipelineOptions& options,
                                        PipelineSummary* summary);

// The same sequence from a costate guess already estimated (a guess file's lambda0 and tf, and
// the revolution count of the solution it came from): options.estimate is unused. Multiple
// shooting splits a guide's path, so segments > 1 needs guide (nullptr: kInvalidOptions).
IndirectSolution ShootFromGuess(const ShootingProblem& problem,
                                const indirect::CostateGuess& guess,
                                int n_rev,
                                const PipelineOptions& options,
                                PipelineSummary* summary,
                                const cr3bp::Trajectory* guide = nullptr);

// The free insertion phase (problem.arrival must be set): from the converged fixed-point extremal
// of the same family (its touches kept), the solve with tau free from the target's phase,
// tightened as a direct solve; when that fails or goes uphill (a longer tf), a walk downhill
// along the halo by fixed-point solves (steps of 0.05 TU of tau until lambda(tf) . dX_h/dtau
// changes sign) and the free solve again from its end. The fixed-point extremal goes to
// summary->fixed_point; *record
// names the stage and takes its status. A free-phase extremal longer than the fixed point (tf can
// only decrease: the fixed target is a point of the same orbit) is reported, and not converged.
IndirectSolution FreeTheArrivalPhase(const ShootingProblem& problem,
                                     const PipelineOptions& options,
                                     IndirectSolution fixed_point,
                                     PipelineSummary* summary);

// The pipeline's last stage, also applied by a scan to the families it reaches by rotation: when
// problem has a minimum altitude and the converged solution passes below it, the continuation on
// the bound (options.altitude_continuation); then the constrained extremal is returned, the one
// given goes to *unconstrained, and *record names the continuation and takes its status,
// iterations and path. Otherwise solution is returned as it is and *record is left alone.
IndirectSolution RespectAltitudeBound(const ShootingProblem& problem,
                                      const PipelineOptions& options,
                                      IndirectSolution solution,
                                      std::optional<IndirectSolution>* unconstrained,
                                      AltitudeContinuationSummary* summary,
                                      SolveRecord* record);

struct ThrustFollowSummary {
  ThrustContinuationSummary thrust;
  // The extremal at the target thrust without the bound, when the bound made a difference.
  std::optional<IndirectSolution> unconstrained;
  AltitudeContinuationSummary altitude;
  // "thrust continuation from T0 N" [+ " + altitude-bound continuation"], its status and totals,
  // and the thrust path.
  SolveRecord record;

  bool IsSolutionUsable() const { return record.status == ShootingStatus::kConverged; }
};

// A family followed in thrust: from start, a converged unconstrained extremal of at_target's
// fixed target at from_thrust_n, to at_target's own thrust (to_thrust_n) by continuation without
// the bound (SolveByThrustContinuation), then at_target's bound applied (RespectAltitudeBound).
// Returns the extremal at to_thrust_n (converged only if summary->IsSolutionUsable()), empty when
// the continuation did not get there (summary->thrust says where it stopped).
IndirectSolution FollowInThrust(const ShootingProblem& at_target,
                                const IndirectSolution& start,
                                double from_thrust_n,
                                double to_thrust_n,
                                const PipelineOptions& options,
                                const ThrustContinuationOptions& continuation,
                                ThrustFollowSummary* summary);

// FollowInThrust, and where the family ends short of to_thrust_n (its fold, or a curve that
// stops as its cost multiplier vanishes), the next count takes over, as in the ladder
// (validation/ladder.h, 3.): the family is followed halfway in ln T to where it ended, rotated
// there by one revolution (SolveByRevolutionContinuation; +1 going down in thrust, where the
// counts grow, -1 going up), and that family followed on; at most max_rotations rotations.
// summary is the last leg's, its record's method the whole route ("thrust continuation from 3
// N, N_rev 15; rotation to 16 at 2.81 N; ..."); where a rotation fails the walk ends there, with
// the last leg's result and the failure in the route.
IndirectSolution WalkInThrust(const ShootingProblem& at_target,
                              const IndirectSolution& start,
                              double from_thrust_n,
                              double to_thrust_n,
                              const PipelineOptions& options,
                              const ThrustContinuationOptions& continuation,
                              int max_rotations,
                              ThrustFollowSummary* summary);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_SHOOT_PIPELINE_H_
