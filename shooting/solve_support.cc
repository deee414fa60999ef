#include "shooting/solve_support.h"

#include <algorithm>

#include "cr3bp/format.h"

namespace lt3b::shooting::internal {

std::string WallGuard::Message() const {
  return Format(
      "wall-clock guard: stopped after %.1f s (max_wall_s %.1f s)", Seconds(start_), max_wall_s_);
}

bool WithinDeadline(std::chrono::steady_clock::time_point deadline,
                    cr3bp::IntegratorOptions* options) {
  if (deadline == std::chrono::steady_clock::time_point::max()) return true;
  const double remaining_s =
      std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
  if (!(remaining_s > 0.0)) return false;
  options->max_wall_s = std::min(options->max_wall_s, remaining_s);
  return true;
}

ceres::Solver::Options CeresOptions(const ShootingSolver::Options& options,
                                    const WallGuard& guard,
                                    ResidualCallback* callback) {
  ceres::Solver::Options o;
  o.trust_region_strategy_type = options.trust_region_strategy;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = options.max_iterations;
  // Ceres' own default (1e9 s) where there is no guard.
  if (std::isfinite(options.max_wall_s)) o.max_solver_time_in_seconds = guard.Remaining();
  o.initial_trust_region_radius = options.initial_trust_region_radius;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  o.num_threads = 1;
  o.callbacks.push_back(callback);
  return o;
}

void RecordCeres(const ceres::Solver::Summary& ceres_summary,
                 std::chrono::steady_clock::time_point start,
                 ShootingSummary* summary) {
  summary->solve_wall_s = Seconds(start);
  summary->ceres_report = ceres_summary.BriefReport();
  summary->iterations = ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps;
  summary->successful_iterations = ceres_summary.num_successful_steps;
}

bool EndsAtBadMultiplier(double z0,
                         const ceres::Solver::Summary& ceres_summary,
                         std::chrono::steady_clock::time_point start,
                         ShootingSummary* summary) {
  if (z0 > 0.0) return false;
  summary->status = ShootingStatus::kBadMultiplier;
  summary->message =
      "Ceres ended at cost multiplier " + std::to_string(z0) + " (" + ceres_summary.message + ")";
  summary->wall_s = Seconds(start);
  return true;
}

}  // namespace lt3b::shooting::internal
