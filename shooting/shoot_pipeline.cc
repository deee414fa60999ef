#include "shooting/shoot_pipeline.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "cr3bp/format.h"

namespace lt3b::shooting {
namespace {

void Report(const PipelineOptions& options, const std::string& line) {
  if (options.progress) options.progress(line);
}

}  // namespace

std::string PipelineSummary::BriefReport() const {
  return Format("%s: %s, %d iterations, %.3f s%s; %s",
                record.method.c_str(),
                std::string(ToString(record.status)).c_str(),
                record.iterations,
                record.wall_s,
                interrupted ? ", interrupted" : "",
                record.message.c_str());
}

std::string PipelineSummary::FullReport() const {
  std::string out = "Shooting pipeline summary\n  result        " + BriefReport();
  out += Format("\n  estimate      %s, tf %.9f TU",
                std::string(indirect::ToString(guess.status)).c_str(),
                guess.tf);
  if (direct.status != ShootingStatus::kNotRun) out += "\n  direct        " + direct.BriefReport();
  for (const ContinuationSummary& c : continuations) out += "\n  continuation  " + c.BriefReport();
  for (const RevolutionContinuationSummary& r : rotations)
    out += "\n  rotation      " + r.BriefReport();
  if (!family_missed.empty()) out += "\n  family        not reached: " + family_missed;
  if (altitude.termination != AltitudeContinuationTermination::kNotRun) {
    out += "\n  altitude      " + altitude.BriefReport();
  }
  if (free_phase.status != ShootingStatus::kNotRun) {
    out += "\n  free phase    " + free_phase.BriefReport();
  }
  return out;
}

PipelineOptions ShootSettings::ToPipelineOptions() const {
  PipelineOptions options;
  options.solver.max_iterations = max_iterations;
  if (dogleg) options.solver.trust_region_strategy = ceres::DOGLEG;
  options.continuation = !no_continuation;
  options.keep_family = keep_family;
  options.family = family;
  options.segments = segments;
  options.solver.propagation = cr3bp::IntegratorOptions::WithTolerance(solve_tolerance);
  options.solver.reintegration = cr3bp::IntegratorOptions::WithTolerance(check_tolerance);
  return options;
}

ShootingProblem ShootSettings::WithArrival(const cr3bp::Case& c) const {
  ShootingProblem problem = ShootingProblem::FromCase(c);
  problem.arrival = cr3bp::ResolveArrival(c, arrival, arrival_field);
  return problem;
}

namespace {

// From solution, a converged extremal without touches, to the extremal of count family, one
// revolution at a time; the bound comes after (the pipeline's last stage). Where a rotation
// stops, the extremal reached so far is returned and summary->family_missed says where.
IndirectSolution RotateToFamily(const ShootingProblem& problem,
                                const PipelineOptions& options,
                                int family,
                                IndirectSolution solution,
                                PipelineSummary* summary,
                                const std::function<bool()>& interrupted) {
  SolveRecord& record = summary->record;
  const int landed = solution.reintegration.n_rev;
  const int direction = family > landed ? 1 : -1;
  RevolutionContinuationOptions rotation;
  if (options.interrupt) rotation.arclength.interrupt = interrupted;
  while (solution.reintegration.n_rev != family) {
    const int from = solution.reintegration.n_rev;
    if (interrupted()) {
      summary->family_missed = Format(
          "N_rev %d asked; interrupted at N_rev %d, rotating from N_rev %d", family, from, landed);
      return solution;
    }
    RevolutionContinuationSummary& s = summary->rotations.emplace_back();
    IndirectSolution rotated = SolveByRevolutionContinuation(
        problem, options.solver, rotation, solution.lambda0, solution.tf, from, direction, &s);
    Report(options,
           Format("rotation from N_rev %d to %d: ", from, from + direction) + s.BriefReport());
    const SolveRecord step = RotationRecord(s);
    record.iterations += step.iterations;
    record.wall_s += step.wall_s;
    if (!s.IsSolutionUsable() || !rotated.converged ||
        rotated.reintegration.n_rev != from + direction) {
      summary->family_missed = Format(
          "N_rev %d asked; the shot landed on N_rev %d, and the rotation from N_rev %d "
          "to %d stopped (%s)",
          family,
          landed,
          from,
          from + direction,
          s.BriefReport().c_str());
      Report(options, "family not reached: " + summary->family_missed);
      return solution;
    }
    solution = std::move(rotated);
    record.status = step.status;
    record.message = step.message;
    record.tolerances = step.tolerances;
  }
  record.method += Format(" + rotation from N_rev %d to %d", landed, family);
  return solution;
}

}  // namespace

IndirectSolution ShootFromThrustHistory(const ShootingProblem& problem,
                                        const cr3bp::Trajectory& guide,
                                        int n_rev,
                                        const PipelineOptions& options,
                                        PipelineSummary* summary) {
  *summary = PipelineSummary{};
  const indirect::CostateGuess guess = indirect::EstimateCostates(
      guide, problem.engine, problem.mu, problem.lu_km, options.estimate);
  if (guess.status != indirect::EstimateStatus::kSuccess) {
    summary->guess = guess;
    summary->record.status = ShootingStatus::kInvalidGuess;
    summary->record.message = "costate estimate failed (" +
                              std::string(indirect::ToString(guess.status)) + "): " + guess.message;
    Report(options, summary->record.message);
    return {};
  }
  Report(options,
         Format("costate estimate: tf %.6f TU, extremal thrust vs the guide %.3f deg RMS, %.3f "
                "deg max, within %.3f deg over %.0f %% of the arc",
                guess.tf,
                guess.extremal_fit.rms_deg,
                guess.extremal_fit.max_deg,
                guess.extremal_fit.most_deg,
                100.0 * indirect::kMostOfArc));
  return ShootFromGuess(problem, guess, n_rev, options, summary, &guide);
}

IndirectSolution ShootFromGuess(const ShootingProblem& problem,
                                const indirect::CostateGuess& guess,
                                int n_rev,
                                const PipelineOptions& options,
                                PipelineSummary* summary,
                                const cr3bp::Trajectory* guide) {
  if (problem.arrival) {
    // Every stage up to the bound solves the fixed point; then the phase is freed.
    IndirectSolution fixed =
        ShootFromGuess(problem.FixedPoint(), guess, n_rev, options, summary, guide);
    summary->arrival = problem.arrival;
    if (!fixed.converged || summary->interrupted) return fixed;
    return FreeTheArrivalPhase(problem, options, std::move(fixed), summary);
  }
  *summary = PipelineSummary{};
  summary->guess = guess;
  if (options.segments > 1 && guide == nullptr) {
    summary->record.status = ShootingStatus::kInvalidOptions;
    summary->record.message =
        "multiple shooting (segments " + std::to_string(options.segments) +
        ") splits an approximate solution's path, and a costate guess alone has none";
    Report(options, summary->record.message);
    return {};
  }

  IndirectSolution solution;
  if (options.segments > 1) {
    MultipleShootingSolver::Options multiple;
    multiple.segments = options.segments;
    multiple.shooting = options.solver;
    solution = MultipleShootingSolver(problem, multiple)
                   .Solve(guess.lambda0, guess.tf, *guide, &summary->direct);
    Report(options, "multiple shooting: " + summary->direct.BriefReport());
  } else {
    solution =
        ShootingSolver(problem, options.solver).Solve(guess.lambda0, guess.tf, &summary->direct);
    Report(options, "direct solve: " + summary->direct.BriefReport());
  }
  if (options.segments <= 1) {
    solution = SolveTighter(problem,
                            options.solver,
                            options.tightening,
                            std::move(solution),
                            &summary->direct,
                            [&](const std::string& line) { Report(options, line); });
  }
  SolveRecord& record = summary->record;
  record.method = options.segments > 1
                      ? "multiple shooting (" + std::to_string(options.segments) + " segments)"
                      : "direct";
  record.status = summary->direct.status;
  record.message = summary->direct.message;
  record.tolerances = summary->direct.tolerances;
  record.iterations = summary->direct.iterations;
  record.wall_s = summary->direct.wall_s;

  // Latched: once the caller has said stop, every later stage sees it without asking again.
  const std::function<bool()> interrupted = [&] {
    if (!summary->interrupted && options.interrupt) summary->interrupted = options.interrupt();
    return summary->interrupted;
  };
  const bool can_continue = summary->direct.status != ShootingStatus::kInvalidGuess &&
                            summary->direct.status != ShootingStatus::kInvalidOptions;
  // First to the revolution count the guess's own extremal ends nearest to, then to the guide's:
  // on 2 N the guide has 22 and the estimate's extremal 21; the line to 21 converges (shooting/
  // README.md), the one to 22 stalls, and the first costs little when it is the guide's count.
  const auto continue_to = [&](std::optional<int> target_n_rev) {
    Report(options,
           target_n_rev ? Format("continuation on the target state from the guess's end point "
                                 "(N_rev %d, the guide's)",
                                 *target_n_rev)
                        : std::string("continuation on the target state from the guess's end "
                                      "point (to the nearest revolution count)"));
    ContinuationSummary& c = summary->continuations.emplace_back();
    ContinuationOptions continuation = options.continuation_options;
    if (options.interrupt) continuation.arclength.interrupt = interrupted;
    IndirectSolution continued = SolveByTargetContinuation(
        problem, options.solver, continuation, guess.lambda0, guess.tf, target_n_rev, &c);
    Report(options, Format("continuation to N_rev %d: ", c.target_n_rev) + c.BriefReport());
    record.iterations += c.iterations;
    record.wall_s += c.wall_s;
    if (c.IsSolutionUsable()) {
      solution = std::move(continued);
      record.method = "target continuation";
      record.status = c.last.status;
      record.message = c.last.message;
      record.tolerances = c.last.tolerances;
    }
  };
  if (can_continue && options.continuation && !interrupted()) {
    if (!solution.converged) continue_to(std::nullopt);
    const int wanted = options.family.value_or(n_rev);
    const bool other_family = solution.converged && solution.reintegration.n_rev != wanted;
    const bool tried_guide_count =
        !summary->continuations.empty() && summary->continuations.back().target_n_rev == wanted;
    const bool keep = options.keep_family || options.family.has_value();
    if (!tried_guide_count && (!solution.converged || (keep && other_family)) && !interrupted()) {
      if (other_family) {
        Report(options,
               Format("the extremal found has N_rev %d, the %s %d",
                      solution.reintegration.n_rev,
                      options.family ? "count asked for" : "guide",
                      wanted));
      }
      continue_to(wanted);
    }
  }
  if (options.family && solution.converged && solution.reintegration.n_rev != *options.family) {
    solution = RotateToFamily(
        problem, options, *options.family, std::move(solution), summary, interrupted);
  } else if (options.family && !solution.converged) {
    summary->family_missed =
        Format("N_rev %d asked; no extremal converged to rotate from", *options.family);
  }
  summary->has_solution = can_continue && record.status != ShootingStatus::kBadMultiplier;
  if (options.altitude_bound && !interrupted()) {
    PipelineOptions bound_options = options;
    if (options.interrupt) bound_options.interrupt = interrupted;
    solution = RespectAltitudeBound(problem,
                                    bound_options,
                                    std::move(solution),
                                    &summary->unconstrained,
                                    &summary->altitude,
                                    &record);
  }
  return solution;
}

namespace {

// The first step of the walk along the halo (TU of tau; the 10 N and 5 N optima lie 0.27-0.34 TU
// from the target), halved after a fixed-point solve that fails, down to the last; the walk
// ends after kWalkSteps accepted steps (more than a period at the first step's length).
constexpr double kWalkStep = 0.05;
constexpr double kWalkSmallestStep = 0.05 / 64;
constexpr int kWalkSteps = 60;

// Downhill along the halo by fixed-point solves alone (METHOD.md §5: dtf/dtau = -T): from the
// fixed point at tau, one step after another in the direction that shortens tf, until T changes
// sign (the minimum is passed) or the walk ends. Returns the last converged fixed-point extremal
// and its phase.
// Where a walk along the halo ended, and what its fixed-point solves cost (every one, failed or
// not): the file's iterations and wall time count them.
struct Walk {
  IndirectSolution at;
  double tau = 0.0;
  int iterations = 0;
  double wall_s = 0.0;
};

Walk WalkDownhill(const ShootingProblem& problem,
                  const PipelineOptions& options,
                  IndirectSolution at,
                  double tau,
                  double transversality) {
  Walk walk;
  const HaloArrival& arrival = problem.arrival.value();
  ShootingProblem fixed = problem.FixedPoint();
  const double direction = transversality > 0.0 ? 1.0 : -1.0;
  double step = kWalkStep;
  for (int accepted = 0; accepted < kWalkSteps && step >= kWalkSmallestStep;) {
    const double next = tau + direction * step;
    const std::optional<cr3bp::Vector6> target = arrival.orbit.StateAt(next);
    if (!target) break;
    fixed.target = *target;
    ShootingSolver::Summary s;
    IndirectSolution solved =
        ShootingSolver(fixed, options.solver).Solve(at.unit, at.tf, &s, at.touches);
    solved = SolveTighter(fixed, options.solver, options.tightening, std::move(solved), &s);
    walk.iterations += s.iterations;
    walk.wall_s += s.wall_s;
    if (!solved.converged) {
      step /= 2.0;
      continue;
    }
    const double t_next = ShootingSolver(problem, options.solver)
                              .Reintegrate(solved.lambda0, solved.tf, nullptr, solved.touches, next)
                              .transversality;
    Report(options,
           Format("walk along the halo: tau %.6f TU, fixed-point tf %.9f TU, lambda(tf) . "
                  "dX_h/dtau %.3e",
                  next,
                  solved.tf,
                  t_next));
    at = std::move(solved);
    tau = next;
    ++accepted;
    if (t_next * direction <= 0.0) break;
  }
  walk.at = std::move(at);
  walk.tau = tau;
  return walk;
}

}  // namespace

IndirectSolution FreeTheArrivalPhase(const ShootingProblem& problem,
                                     const PipelineOptions& options,
                                     IndirectSolution fixed_point,
                                     PipelineSummary* summary) {
  const HaloArrival& arrival = problem.arrival.value();
  summary->arrival = arrival;
  const double transversality =
      ShootingSolver(problem, options.solver)
          .Reintegrate(
              fixed_point.lambda0, fixed_point.tf, nullptr, fixed_point.touches, arrival.target_tau)
          .transversality;
  Report(options,
         Format("free arrival phase on the halo (period %.9f TU) from the fixed-point extremal, "
                "tf %.9f TU, at tau %.9f TU: lambda(tf) . dX_h/dtau there %.3e",
                arrival.orbit.period(),
                fixed_point.tf,
                arrival.target_tau,
                transversality));
  ShootingSolver::Summary& s = summary->free_phase;
  const auto solve_free = [&](const IndirectSolution& from, double tau) {
    IndirectSolution out =
        ShootingSolver(problem, options.solver).Solve(from.unit, from.tf, &s, from.touches, tau);
    Report(options, "free-phase solve: " + s.BriefReport());
    return SolveTighter(problem,
                        options.solver,
                        options.tightening,
                        std::move(out),
                        &s,
                        [&](const std::string& line) { Report(options, line); });
  };
  IndirectSolution free = solve_free(fixed_point, arrival.target_tau);
  // Newton on the free phase goes to the stationary point of its model, which is uphill where tf
  // is concave in tau (2 N N_rev 21: from tau 0 to -0.25 TU, tf 0.0105 TU longer): then walk
  // downhill by fixed-point solves first and free the phase from there.
  if (!free.converged || free.tf > fixed_point.tf) {
    Report(options,
           free.converged ? Format("the free phase went uphill (tf %.9f TU): walking downhill "
                                   "along the halo first",
                                   free.tf)
                          : std::string("the free phase did not converge: walking downhill "
                                        "along the halo first"));
    const int first_iterations = s.iterations;
    const double first_wall_s = s.wall_s;
    const Walk walk =
        WalkDownhill(problem, options, fixed_point, arrival.target_tau, transversality);
    if (walk.tau != arrival.target_tau) {
      free = solve_free(walk.at, walk.tau);
      s.iterations += first_iterations;
      s.wall_s += first_wall_s;
    }
    s.iterations += walk.iterations;
    s.wall_s += walk.wall_s;
  }
  SolveRecord& record = summary->record;
  record.method += " + free arrival phase";
  record.status = s.status;
  record.message = s.message;
  record.tolerances = s.tolerances;
  record.iterations += s.iterations;
  record.wall_s += s.wall_s;
  if (free.converged && free.tf > fixed_point.tf) {
    free.converged = false;
    record.status = ShootingStatus::kNotConverged;
    record.message = Format(
                         "the free phase ended with tf %.12f TU, longer than the fixed point's "
                         "%.12f: not the phase optimum of this family; ",
                         free.tf,
                         fixed_point.tf) +
                     record.message;
  }
  if (free.tau) {
    Report(options,
           Format("free phase: tf %.9f TU against the fixed point's %.9f (%+.3e TU), tau %.9f "
                  "TU (%.3f deg of the halo's phase from its reference crossing)",
                  free.tf,
                  fixed_point.tf,
                  free.tf - fixed_point.tf,
                  *free.tau,
                  360.0 * *free.tau / arrival.orbit.period()));
  }
  summary->fixed_point = std::move(fixed_point);
  return free;
}

IndirectSolution RespectAltitudeBound(const ShootingProblem& problem,
                                      const PipelineOptions& options,
                                      IndirectSolution solution,
                                      std::optional<IndirectSolution>* unconstrained,
                                      AltitudeContinuationSummary* summary,
                                      SolveRecord* record) {
  if (!problem.min_altitude_km || !solution.converged) return solution;
  AltitudeContinuationSummary& a = *summary;
  AltitudeContinuationOptions altitude = options.altitude_continuation;
  if (options.interrupt) altitude.arclength.interrupt = options.interrupt;
  IndirectSolution constrained =
      SolveWithAltitudeBound(problem,
                             options.solver,
                             options.tightening,
                             altitude,
                             solution,
                             &a,
                             [&](const std::string& line) { Report(options, line); });
  if (a.termination == AltitudeContinuationTermination::kNotNeeded) return solution;
  Report(options, a.BriefReport());
  *unconstrained = std::move(solution);
  record->method += " + altitude-bound continuation";
  const bool reached = a.termination == AltitudeContinuationTermination::kReachedBound;
  record->status = reached ? a.final_solve.status : ShootingStatus::kNotConverged;
  record->message = reached ? a.final_solve.message : a.message;
  // Short of the bound, the last point is re-integrated with the caller's options.
  record->tolerances = reached ? a.final_solve.tolerances : TolerancesOf(options.solver);
  record->iterations += a.final_solve.iterations;
  record->wall_s += a.wall_s;
  record->altitude = SolveRecord::Altitude{std::string(ToString(a.termination)),
                                           a.start_bound_km,
                                           a.reached_bound_km,
                                           a.changes,
                                           a.path};
  return constrained;
}

IndirectSolution FollowInThrust(const ShootingProblem& at_target,
                                const IndirectSolution& start,
                                double from_thrust_n,
                                double to_thrust_n,
                                const PipelineOptions& options,
                                const ThrustContinuationOptions& continuation,
                                ThrustFollowSummary* summary) {
  *summary = ThrustFollowSummary{};
  ThrustContinuationOptions thrust = continuation;
  if (options.interrupt) thrust.arclength.interrupt = options.interrupt;
  IndirectSolution solution =
      SolveByThrustContinuation(WithThrustRatio(at_target, from_thrust_n / to_thrust_n),
                                options.solver,
                                thrust,
                                start.lambda0,
                                start.tf,
                                from_thrust_n,
                                to_thrust_n,
                                &summary->thrust,
                                [&](const ThrustPathPoint& p) {
                                  Report(options,
                                         Format("thrust %.6g N: tf %.9f TU, dtf/dT %.6e TU/N, %d "
                                                "corrector iterations%s",
                                                p.thrust_n,
                                                p.tf,
                                                p.dtf_dthrust,
                                                p.corrector_iterations,
                                                p.turning ? ", past a fold" : ""));
                                });
  const ThrustContinuationSummary& t = summary->thrust;
  Report(options, t.BriefReport());
  SolveRecord& record = summary->record;
  record.method = Format("thrust continuation from %g N", from_thrust_n);
  record.thrust = SolveRecord::Thrust{from_thrust_n, std::string(ToString(t.termination)), t.path};
  record.wall_s = t.wall_s;
  record.iterations = t.final_solve.iterations;
  if (t.termination == ThrustContinuationTermination::kConverged ||
      t.termination == ThrustContinuationTermination::kNotConverged) {
    record.status = t.final_solve.status;
    record.message = t.final_solve.message;
    record.tolerances = t.final_solve.tolerances;
  } else {
    record.status = ShootingStatus::kNotConverged;
    record.message = t.message;
    return solution;
  }
  return RespectAltitudeBound(at_target,
                              options,
                              std::move(solution),
                              &summary->unconstrained,
                              &summary->altitude,
                              &record);
}

IndirectSolution WalkInThrust(const ShootingProblem& at_target,
                              const IndirectSolution& start,
                              double from_thrust_n,
                              double to_thrust_n,
                              const PipelineOptions& options,
                              const ThrustContinuationOptions& continuation,
                              int max_rotations,
                              ThrustFollowSummary* summary) {
  const int direction = to_thrust_n < from_thrust_n ? 1 : -1;
  IndirectSolution current = start;
  double at = from_thrust_n;
  std::string route = Format("N_rev %d", start.reintegration.n_rev);
  // The last leg's method is FollowInThrust's, "thrust continuation from <at> N" and what the
  // bound added: the route replaces that start. A walk that never left its family keeps it.
  const auto finish = [&](IndirectSolution solution, const std::string& tail) {
    if (at == from_thrust_n && tail.empty()) return solution;
    summary->record.method.replace(
        0,
        Format("thrust continuation from %g N", at).size(),
        Format("thrust continuation from %g N, ", from_thrust_n) + route + tail);
    return solution;
  };
  for (int rotations = 0;; ++rotations) {
    IndirectSolution solution =
        FollowInThrust(at_target, current, at, to_thrust_n, options, continuation, summary);
    const ThrustContinuationSummary& t = summary->thrust;
    const bool ended_short = t.termination == ThrustContinuationTermination::kFold ||
                             t.termination == ThrustContinuationTermination::kCurveStopped;
    if (!ended_short || t.path.empty() || rotations == max_rotations) {
      return finish(std::move(solution), "");
    }
    const double end = t.fold ? t.fold->thrust_n : t.path.back().thrust_n;
    const double mid = std::sqrt(at * end);
    // A family that ends at once leaves nowhere to rotate before its end.
    if (!(std::abs(std::log(mid / at)) > 1e-3)) {
      return finish(std::move(solution), Format(" (ends at %.6g N)", end));
    }
    ThrustContinuationSummary leg;
    ThrustContinuationOptions to_mid = continuation;
    if (options.interrupt) to_mid.arclength.interrupt = options.interrupt;
    const IndirectSolution at_mid =
        SolveByThrustContinuation(WithThrustRatio(at_target, at / to_thrust_n),
                                  options.solver,
                                  to_mid,
                                  current.lambda0,
                                  current.tf,
                                  at,
                                  mid,
                                  &leg);
    const int from_n_rev = current.reintegration.n_rev;
    if (!leg.IsSolutionUsable()) {
      return finish(std::move(solution),
                    Format(" (ends at %.6g N); not reached again at %.6g N (%s)",
                           end,
                           mid,
                           std::string(ToString(leg.termination)).c_str()));
    }
    RevolutionContinuationOptions rotation;
    if (options.interrupt) rotation.arclength.interrupt = options.interrupt;
    RevolutionContinuationSummary turn;
    IndirectSolution rotated =
        SolveByRevolutionContinuation(WithThrustRatio(at_target, mid / to_thrust_n),
                                      options.solver,
                                      rotation,
                                      at_mid.lambda0,
                                      at_mid.tf,
                                      from_n_rev,
                                      direction,
                                      &turn);
    Report(options,
           Format("N_rev %d ends at %.6g N: rotation to %d at %.6g N: ",
                  from_n_rev,
                  end,
                  from_n_rev + direction,
                  mid) +
               turn.BriefReport());
    if (!turn.IsSolutionUsable() || !rotated.converged ||
        rotated.reintegration.n_rev != from_n_rev + direction) {
      return finish(std::move(solution),
                    Format(" (ends at %.6g N); rotation to %d at %.6g N stopped (%s)",
                           end,
                           from_n_rev + direction,
                           mid,
                           std::string(ToString(turn.termination)).c_str()));
    }
    route +=
        Format(" (ends at %.6g N); rotation to %d at %.6g N", end, from_n_rev + direction, mid);
    current = std::move(rotated);
    at = mid;
  }
}

}  // namespace lt3b::shooting
