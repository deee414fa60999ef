#include "shooting/target_continuation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cr3bp/format.h"
#include "cr3bp/state.h"

namespace lt3b::shooting {

bool ContinuationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "ContinuationOptions::" + message;
    return false;
  };
  if (!(min_step > 0.0)) return fail("min_step must be > 0");
  if (!(initial_step >= min_step && initial_step <= 1.0)) {
    return fail("initial_step must be in [min_step, 1]");
  }
  if (!(max_step >= initial_step && max_step <= 1.0)) {
    return fail("max_step must be in [initial_step, 1]");
  }
  if (!(intermediate_tolerance > 0.0)) return fail("intermediate_tolerance must be > 0");
  if (!(max_wall_s > 0.0)) return fail("max_wall_s must be > 0");
  if (max_solves < 1) return fail("max_solves must be >= 1, got " + std::to_string(max_solves));
  if (max_iterations_per_solve < 1) {
    return fail("max_iterations_per_solve must be >= 1, got " +
                std::to_string(max_iterations_per_solve));
  }
  return true;
}

std::string ContinuationSummary::BriefReport() const {
  char line[256];
  std::snprintf(line,
                sizeof line,
                "%s at s = %.4f: %d solves (%d failed), %d Ceres iterations, %.3f s; ",
                reached_target ? "reached the target" : "stopped",
                s,
                solves,
                failed_solves,
                iterations,
                wall_s);
  return line + message;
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
    summary->message = error;
    return {};
  }
  // The guess's own end point, in the polar state with its angle unwrapped.
  cr3bp::IntegratorOptions propagation = options.propagation;
  propagation.max_wall_s = std::min(propagation.max_wall_s, continuation.max_wall_s);
  const indirect::MinTimePropagator propagator(
      indirect::MinTimeSystem(problem.engine, problem.mu, 1.0), propagation, problem.lu_km);
  indirect::StateCostate y0;
  y0 << problem.initial, 1.0, lambda;
  cr3bp::Trajectory path;
  const indirect::Propagation run = propagator.Propagate(y0, 0.0, tf, &path);
  if (run.status != indirect::PropagationStatus::kReachedEnd) {
    summary->message =
        "the guess's extremal does not reach tf: " + std::string(indirect::ToString(run.status));
    return {};
  }
  const double theta_end = UnwrappedFinalAngle(path, problem.mu);
  const cr3bp::Vector6 from =
      cr3bp::SynodicToPolar(run.final_state.head<6>(), problem.mu, theta_end);
  cr3bp::Vector6 to = cr3bp::SynodicToPolar(problem.target, problem.mu);
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  to[1] = cr3bp::UnwrapNear(to[1], n_rev ? kTwoPi * *n_rev : theta_end);
  // N_rev as METHOD.md §3.3 counts it, from theta_f = 0 (the paper's targets lie on y = 0).
  summary->target_n_rev = static_cast<int>(std::lround(to[1] / kTwoPi));

  ShootingSolver::Options step_options = options;
  step_options.max_iterations = continuation.max_iterations_per_solve;
  step_options.position_tolerance = continuation.intermediate_tolerance;
  step_options.velocity_tolerance = continuation.intermediate_tolerance;
  IndirectSolution best;
  indirect::Costate current = lambda;
  double current_tf = tf;
  double s = 0.0;
  double step = 0.0;  // the first solve is at s = 0: it sets H(0) = 0 and lm(tf) = 0 exactly
  bool have_solution = false;
  while (summary->solves < continuation.max_solves) {
    if (continuation.interrupt && continuation.interrupt()) {
      summary->message = Format("interrupted by the caller at s = %.4f", s);
      break;
    }
    const double remaining_s = continuation.max_wall_s - elapsed_s();
    if (!(remaining_s > 0.0)) {
      char line[160];
      std::snprintf(line,
                    sizeof line,
                    "wall-clock guard: stopped after %.1f s (max_wall_s %.1f s) at s = %.4f",
                    elapsed_s(),
                    continuation.max_wall_s,
                    s);
      summary->message = line;
      break;
    }
    const double next = std::min(1.0, s + step);
    ShootingProblem p = problem;
    p.target = cr3bp::PolarToSynodic(from + next * (to - from), problem.mu);
    // The final step is judged with the caller's own options. The first has no step to halve, and
    // its failure ends the continuation: it gets the caller's iteration cap.
    ShootingSolver::Options o = next == 1.0 ? options : step_options;
    if (!have_solution) o.max_iterations = options.max_iterations;
    o.max_wall_s = std::min(o.max_wall_s, remaining_s);
    ShootingSolver::Summary solve_summary;
    IndirectSolution solution = ShootingSolver(p, o).Solve(current, current_tf, &solve_summary);
    if (next == 1.0) {
      solution =
          SolveTighter(p, o, continuation.tightening, std::move(solution), &solve_summary);
    }
    ++summary->solves;
    summary->iterations += solve_summary.iterations;
    if (solution.converged) {
      best = solution;
      have_solution = true;
      summary->last = solve_summary;
      current = solution.lambda0;
      current_tf = solution.tf;
      s = next;
      summary->s = s;
      if (s == 1.0) {
        summary->reached_target = true;
        summary->message = "converged at the target";
        break;
      }
      step = step == 0.0 ? continuation.initial_step : std::min(2.0 * step, continuation.max_step);
    } else {
      ++summary->failed_solves;
      if (!have_solution) {
        summary->message =
            "the solve at the guess's own end point failed: " + solve_summary.message;
        break;
      }
      step *= 0.5;
      if (step < continuation.min_step) {
        char line[160];
        std::snprintf(line,
                      sizeof line,
                      "the step fell below %.1e after s = %.4f (tf %.6f): ",
                      continuation.min_step,
                      s,
                      current_tf);
        summary->message = line + solve_summary.message;
        break;
      }
    }
  }
  if (!summary->reached_target && summary->solves >= continuation.max_solves &&
      summary->message == ContinuationSummary{}.message) {
    summary->message = "max_solves reached";
  }
  summary->wall_s = elapsed_s();
  return best;
}

}  // namespace lt3b::shooting
