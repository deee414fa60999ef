#include "shooting/target_continuation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "cr3bp/format.h"
#include "cr3bp/state.h"
#include "shooting/target_curve.h"

namespace lt3b::shooting {

bool ContinuationOptions::IsValid(std::string* error) const {
  if (!(start_tolerance > 0.0)) {
    *error = Format("ContinuationOptions::start_tolerance must be > 0, got %g", start_tolerance);
    return false;
  }
  if (arclength.IsValid(error)) return true;
  *error = "ContinuationOptions::arclength: " + *error;
  return false;
}

std::string_view ToString(ContinuationTermination termination) {
  switch (termination) {
    case ContinuationTermination::kNotRun:
      return "not run";
    case ContinuationTermination::kReachedTarget:
      return "reached the target";
    case ContinuationTermination::kInvalidOptions:
      return "invalid options";
    case ContinuationTermination::kGuessDoesNotPropagate:
      return "guess does not propagate";
    case ContinuationTermination::kStartNotSolved:
      return "start not solved";
    case ContinuationTermination::kTimedOut:
      return "timed out";
    case ContinuationTermination::kCurveStopped:
      return "curve stopped";
    case ContinuationTermination::kNotConverged:
      return "not converged";
  }
  return "unknown";
}

std::string ContinuationSummary::BriefReport() const {
  return Format("%s at s = %.4f: %d Ceres iterations, %.3f s; ",
                IsSolutionUsable() ? "reached the target" : "stopped",
                s,
                iterations,
                wall_s) +
         message;
}

std::string ContinuationSummary::FullReport() const {
  return Format(
      "Target continuation summary\n"
      "  termination   %s\n"
      "  message       %s\n"
      "  s             %.6f (target N_rev %d)\n"
      "  iterations    %d (Ceres, the solves at both ends)\n"
      "  wall time     %.3f s\n"
      "  curve         %s\n"
      "  last solve    %s",
      std::string(ToString(termination)).c_str(),
      message.c_str(),
      s,
      target_n_rev,
      iterations,
      wall_s,
      curve.BriefReport().c_str(),
      last.BriefReport().c_str());
}

IndirectSolution SolveByTargetContinuation(const ShootingProblem& problem,
                                           const ShootingSolver::Options& options,
                                           const ContinuationOptions& continuation,
                                           const indirect::Costate& lambda,
                                           double tf,
                                           std::optional<int> n_rev,
                                           ContinuationSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  *summary = ContinuationSummary{};
  std::string error;
  if (!continuation.IsValid(&error)) {
    summary->termination = ContinuationTermination::kInvalidOptions;
    summary->message = error;
    return {};
  }
  const double max_wall_s = continuation.arclength.max_wall_s;
  // The guess's own end point, in the polar state with its angle unwrapped.
  cr3bp::IntegratorOptions propagation = options.propagation;
  propagation.max_wall_s = std::min(propagation.max_wall_s, max_wall_s);
  const indirect::MinTimePropagator propagator(
      indirect::MinTimeSystem(problem.engine, problem.mu, 1.0), propagation, problem.lu_km);
  indirect::StateCostate y0;
  y0 << problem.initial, 1.0, lambda;
  cr3bp::Trajectory path;
  const indirect::Propagation run = propagator.Propagate(y0, 0.0, tf, &path);
  if (run.status != indirect::PropagationStatus::kReachedEnd) {
    summary->termination = ContinuationTermination::kGuessDoesNotPropagate;
    summary->message =
        "the guess's extremal does not reach tf: " + std::string(indirect::ToString(run.status));
    return {};
  }
  const double theta_end = UnwrappedFinalAngle(path, problem.mu);
  const cr3bp::Vector6 from =
      cr3bp::SynodicToPolar(run.final_state.head<6>(), problem.mu, theta_end);
  cr3bp::Vector6 to = cr3bp::SynodicToPolar(problem.target, problem.mu);
  to[1] = cr3bp::UnwrapNear(to[1], n_rev ? cr3bp::kTwoPi * *n_rev : theta_end);
  // N_rev as METHOD.md §3.3 counts it, from theta_f = 0 (the paper's targets lie on y = 0).
  summary->target_n_rev = static_cast<int>(std::lround(to[1] / cr3bp::kTwoPi));
  const auto target_at = [&](double s) {
    return cr3bp::PolarToSynodic(from + s * (to - from), problem.mu);
  };
  const auto finish = [&](ContinuationTermination termination,
                          IndirectSolution solution,
                          const std::string& message) {
    summary->termination = termination;
    summary->message = message;
    summary->wall_s = elapsed_s();
    return solution;
  };

  // On the curve at s = 0 first, by Ceres from the estimate: Newton alone (the arclength
  // corrector) rarely converges from an estimated costate, and this solve also sets H(0) = 0 and
  // lm(tf) = 0 exactly.
  ShootingProblem at_start = problem;
  at_start.target = target_at(0.0);
  ShootingSolver::Options start_options = options;
  start_options.max_wall_s = std::min(start_options.max_wall_s, max_wall_s);
  start_options.position_tolerance = continuation.start_tolerance;
  start_options.velocity_tolerance = continuation.start_tolerance;
  const IndirectSolution first =
      ShootingSolver(at_start, start_options).Solve(lambda, tf, &summary->last);
  summary->iterations += summary->last.iterations;
  if (!first.converged) {
    return finish(ContinuationTermination::kStartNotSolved,
                  {},
                  "the solve at the guess's own end point failed: " + summary->last.message);
  }

  constexpr int kN = kTargetCurveParameter;
  const cr3bp::Vector6 line = to - from;
  const ArclengthProblem curve =
      TargetCurve(problem, options.propagation, target_at, [&](double p) {
        return cr3bp::Vector6(cr3bp::PolarToSynodicJacobian(from + p * line) * line);
      });
  Eigen::VectorXd w0(kN + 1);
  w0 << ToUnitForm(first.lambda0), first.tf, 0.0;
  ArclengthOptions arclength = continuation.arclength;
  arclength.p_target = 1.0;
  arclength.direction = 1.0;
  arclength.p_min = std::min(arclength.p_min, -1.0);
  arclength.max_wall_s = max_wall_s - elapsed_s();
  if (!(arclength.max_wall_s > 0.0)) {
    return finish(ContinuationTermination::kTimedOut,
                  {},
                  Format("wall-clock guard: %.1f s spent at the start (max_wall_s %.1f s)",
                         elapsed_s(),
                         max_wall_s));
  }
  summary->curve = Continue(curve, w0, arclength);
  const ArclengthSummary& c = summary->curve;
  if (!c.path.empty()) summary->s = c.path.back().w[kN];
  if (!c.IsSolutionUsable()) {
    return finish(ContinuationTermination::kCurveStopped, {}, "the curve " + c.BriefReport());
  }

  // The curve's end is at s = 1 to the corrector's tolerance; the caller's options judge it.
  const Eigen::VectorXd& end = c.path.back().w;
  ShootingSolver::Options final_options = options;
  final_options.max_wall_s = std::min(final_options.max_wall_s, max_wall_s - elapsed_s());
  const UnitCostate z = end.head<kUnitCostateSize>();
  IndirectSolution solution =
      ShootingSolver(problem, final_options).Solve(z, end[kUnitCostateSize], &summary->last);
  solution = SolveTighter(
      problem, final_options, continuation.tightening, std::move(solution), &summary->last);
  summary->iterations += summary->last.iterations;
  return finish(
      solution.converged ? ContinuationTermination::kReachedTarget
                         : ContinuationTermination::kNotConverged,
      std::move(solution),
      Format(
          "curve: %zu points, %d turning points; final solve: ", c.path.size(), c.turning_points) +
          summary->last.BriefReport());
}

}  // namespace lt3b::shooting
