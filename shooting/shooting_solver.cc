#include "shooting/shooting_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "cr3bp/events.h"
#include "cr3bp/format.h"
#include "cr3bp/state.h"
#include "shooting/finest_tolerance.h"
#include "shooting/solve_support.h"

namespace lt3b::shooting {
namespace {

using indirect::kLm;
using indirect::kLr;
using indirect::kLv;
using indirect::StateCostate;

using internal::ResidualCallback;
using internal::Seconds;

}  // namespace

ShootingProblem ShootingProblem::FromCase(const cr3bp::Case& c) {
  ShootingProblem p;
  p.mu = c.mu;
  p.engine = c.engine();
  p.initial = c.initial;
  p.target = c.target;
  p.lu_km = c.units.lu_km;
  p.min_altitude_km = c.approx.min_altitude_km;
  return p;
}

ShootingProblem ShootingProblem::FixedPoint() const {
  ShootingProblem p = *this;
  p.arrival.reset();
  return p;
}

double UnwrappedFinalAngle(const cr3bp::Trajectory& trajectory, double mu) {
  double theta = cr3bp::SynodicToPolar(trajectory.front().state, mu)[1];
  for (const cr3bp::TrajectorySample& s : trajectory.samples) {
    theta = cr3bp::SynodicToPolar(s.state, mu, theta)[1];
  }
  return theta;
}

UnitCostate ToUnitForm(const indirect::Costate& lambda) {
  UnitCostate z;
  z << 1.0, lambda;
  return z.normalized();
}

indirect::Costate ToMultiplierOne(const UnitCostate& z) { return z.tail<7>() / z[0]; }

std::string_view ToString(ShootingStatus status) {
  switch (status) {
    case ShootingStatus::kNotRun:
      return "not run";
    case ShootingStatus::kConverged:
      return "converged";
    case ShootingStatus::kNotConverged:
      return "not converged";
    case ShootingStatus::kInvalidGuess:
      return "invalid guess";
    case ShootingStatus::kBadMultiplier:
      return "cost multiplier not positive";
    case ShootingStatus::kInvalidOptions:
      return "invalid options";
    case ShootingStatus::kTimedOut:
      return "timed out";
  }
  return "unknown";
}

std::optional<ShootingStatus> ShootingStatusFromString(std::string_view text) {
  for (const ShootingStatus s : {ShootingStatus::kNotRun,
                                 ShootingStatus::kConverged,
                                 ShootingStatus::kNotConverged,
                                 ShootingStatus::kInvalidGuess,
                                 ShootingStatus::kBadMultiplier,
                                 ShootingStatus::kInvalidOptions,
                                 ShootingStatus::kTimedOut}) {
    if (ToString(s) == text) return s;
  }
  return std::nullopt;
}

indirect::AltitudeBound ShootingProblem::Bound() const {
  return indirect::AltitudeBound(mu, (cr3bp::kEarthRadiusKm + min_altitude_km.value()) / lu_km);
}

ShootingCostFunction::ShootingCostFunction(const ShootingProblem& problem,
                                           const cr3bp::IntegratorOptions& propagation,
                                           Clock::time_point deadline,
                                           int touches)
    : problem_(problem),
      propagator_(
          indirect::MinTimeSystem(problem.engine, problem.mu, 0.0), propagation, problem.lu_km),
      deadline_(deadline),
      touches_(touches) {
  set_num_residuals(rows());
  mutable_parameter_block_sizes()->push_back(kUnitCostateSize);
  mutable_parameter_block_sizes()->push_back(1);
  if (touches > 0) mutable_parameter_block_sizes()->push_back(2 * touches);
  if (free_phase()) mutable_parameter_block_sizes()->push_back(1);
}

bool ShootingCostFunction::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians) const {
  return Evaluate(parameters, residuals, jacobians, nullptr);
}

bool ShootingCostFunction::EvaluateWithThrustDerivative(double const* const* parameters,
                                                        double* residuals,
                                                        double** jacobians,
                                                        double* d_ln_tmax) const {
  return Evaluate(parameters, residuals, jacobians, d_ln_tmax);
}

bool ShootingCostFunction::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians,
                                    double* d_ln_tmax) const {
  const Eigen::Map<const UnitCostate> z(parameters[0]);
  const double tf = parameters[1][0];
  const int k_touches = touches_;
  const double* touch = k_touches > 0 ? parameters[2] : nullptr;
  const bool free_phase = problem_.arrival.has_value();
  const int tau_block = k_touches > 0 ? 3 : 2;
  if (!(tf > 0.0) || !z.allFinite() || z.segment<3>(4).norm() == 0.0) return false;
  // The free phase's end point and its derivative along the orbit, dX_h/dtau = f(X_h(tau)); its
  // transversality row is in the multiplier-1 scale, which needs z[0] > 0.
  cr3bp::Vector6 arrival = problem_.target;
  cr3bp::Vector6 along = cr3bp::Vector6::Zero();
  if (free_phase) {
    if (!(z[0] > 0.0)) return false;
    const std::optional<cr3bp::Vector6> x =
        problem_.arrival->orbit.StateAt(parameters[tau_block][0]);
    if (!x) return false;
    arrival = *x;
    along = cr3bp::BallisticDerivative(arrival, problem_.mu);
  }
  for (int k = 0; k < k_touches; ++k) {
    const double previous = k == 0 ? 0.0 : touch[2 * (k - 1)];
    if (!(touch[2 * k] > previous) || !(touch[2 * k] < tf) || !std::isfinite(touch[2 * k + 1])) {
      return false;
    }
  }
  StateCostate y;
  y << problem_.initial, 1.0, z.tail<7>();
  const StateCostate y0 = y;
  const bool want_stm = jacobians != nullptr || d_ln_tmax != nullptr;
  cr3bp::IntegratorOptions options = propagator_.options();
  if (!internal::WithinDeadline(deadline_, &options)) return false;
  const indirect::MinTimePropagator propagator(propagator_.system(), options, problem_.lu_km);
  const indirect::MinTimeSystem& system = propagator_.system();
  const int n_params = 7 + 2 * k_touches;
  // d y / d [costates(0), t_1, nu_1, ..., ln tmax] at the current time, and the touch rows'
  // gradients. The ln tmax column is the mass scaling's initial direction (header) carried along
  // the arcs and jumps as any other.
  const int thrust_column = n_params;
  Eigen::Matrix<double, indirect::kStateCostateSize, Eigen::Dynamic> sensitivity;
  Eigen::MatrixXd touch_rows = Eigen::MatrixXd::Zero(2 * k_touches, n_params + 1);
  const int rows = this->rows();
  Eigen::Map<Eigen::VectorXd> r(residuals, rows);
  std::optional<indirect::AltitudeBound> bound;
  if (k_touches > 0) bound = problem_.Bound();
  double t = 0.0;
  for (int k = 0; k <= k_touches; ++k) {
    const double t_end = k < k_touches ? touch[2 * k] : tf;
    const indirect::Propagation run =
        want_stm ? propagator.PropagateWithStm(y, t, t_end) : propagator.Propagate(y, t, t_end);
    if (run.status != indirect::PropagationStatus::kReachedEnd) return false;
    y = run.final_state;
    t = t_end;
    if (want_stm) {
      if (k == 0) {
        sensitivity.setZero(indirect::kStateCostateSize, n_params + 1);
        sensitivity.leftCols<7>() = run.stm.middleCols<7>(kLr);
        sensitivity.col(thrust_column) = -run.stm.col(6) + z[7] * run.stm.col(kLm);
      } else {
        sensitivity = run.stm * sensitivity;
      }
    }
    if (k == k_touches) break;
    // The touch conditions at t_k-, and the jump to t_k+.
    r[kResidualSize + 2 * k] = bound->Gap(y) * problem_.lu_km / kTouchGapUnitKm;
    r[kResidualSize + 2 * k + 1] = bound->RadialSpeed(y);
    const double nu = touch[2 * k + 1];
    const StateCostate y_plus = bound->Apply(y, nu);
    if (want_stm) {
      const StateCostate f_minus = system.Derivative(y);
      const StateCostate gradients[2] = {bound->GapGradient(y) * problem_.lu_km / kTouchGapUnitKm,
                                         bound->RadialSpeedGradient(y)};
      for (int i = 0; i < 2; ++i) {
        touch_rows.row(2 * k + i) = gradients[i].transpose() * sensitivity;
        touch_rows(2 * k + i, 7 + 2 * k) = gradients[i].dot(f_minus);
      }
      const indirect::Matrix14 jump = bound->ApplyJacobian(nu);
      sensitivity = jump * sensitivity;
      sensitivity.col(7 + 2 * k) = jump * f_minus - system.Derivative(y_plus);
      sensitivity.col(7 + 2 * k + 1) = bound->ApplyNuDerivative(y);
    }
    y = y_plus;
  }
  const StateCostate& yf = y;
  // The multiplier-0 system's H is H without lambda0; H is linear in lambda0.
  const double h0 = system.Hamiltonian(y0) + z[0];

  r.head<6>() = yf.head<6>() - arrival;
  r[6] = yf[kLm];
  r[7] = h0;
  r[8] = z.squaredNorm() - 1.0;
  // [lr, lv](tf): the costates of the end point's position and velocity.
  const cr3bp::Vector6 lambda_f = yf.segment<6>(kLr);
  const int transversality_row = rows - 1;
  if (free_phase) r[transversality_row] = lambda_f.dot(along) / z[0];
  if (!r.allFinite()) return false;
  if (d_ln_tmax != nullptr) {
    Eigen::Map<Eigen::VectorXd> dp(d_ln_tmax, rows);
    const auto& column = sensitivity.col(thrust_column);
    dp.setZero();
    dp.head<6>() = column.head<6>();
    // lm(tf) of the scaled system is lm(tf) / (1 + d ln tmax).
    dp[6] = column[kLm] - yf[kLm];
    // H depends on tmax explicitly: tmax dH/dtmax is the switching function.
    dp[7] = system.SwitchingFunction(y0);
    dp.segment(kResidualSize, 2 * k_touches) = touch_rows.col(thrust_column);
    if (free_phase) dp[transversality_row] = along.dot(column.segment<6>(kLr)) / z[0];
  }
  if (jacobians == nullptr) return true;

  // The rows of r(tf) - rf, v(tf) - vf and lm(tf) in y.
  auto end_rows = [&](const Eigen::MatrixXd& of_y, auto&& out) {
    out.template topRows<6>() = of_y.topRows<6>();
    out.row(6) = of_y.row(kLm);
  };
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kUnitCostateSize, Eigen::RowMajor>> jz(
        jacobians[0], rows, kUnitCostateSize);
    jz.setZero();
    // Column 0 is lambda0, which enters H alone; columns 1..7 are the costates y0[7..13].
    auto costate_columns = jz.block(0, 1, 7, 7);
    end_rows(sensitivity.leftCols<7>(), costate_columns);
    // dH/dlambda = dx/dt at the optimal control (the envelope theorem: alpha minimises H).
    const StateCostate f0 = system.Derivative(y0);
    jz(7, 0) = 1.0;
    jz.block<1, 7>(7, 1) = f0.head<7>().transpose();
    jz.row(8) = 2.0 * z.transpose();
    jz.block(kResidualSize, 1, 2 * k_touches, 7) = touch_rows.leftCols<7>();
    if (free_phase) {
      // lambda(tf) does not depend on z[0] (the multiplier-0 flow): only the 1 / z[0] does.
      jz(transversality_row, 0) = -r[transversality_row] / z[0];
      jz.block<1, 7>(transversality_row, 1) =
          along.transpose() * sensitivity.block<6, 7>(kLr, 0) / z[0];
    }
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::VectorXd> jt(jacobians[1], rows);
    const StateCostate ff = system.Derivative(yf);
    jt.setZero();
    jt.head<6>() = ff.head<6>();
    jt[6] = ff[kLm];
    if (free_phase) jt[transversality_row] = along.dot(ff.segment<6>(kLr)) / z[0];
  }
  if (k_touches > 0 && jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jk(
        jacobians[2], rows, 2 * k_touches);
    jk.setZero();
    auto touch_columns = jk.topRows(7);
    end_rows(sensitivity.middleCols(7, 2 * k_touches), touch_columns);
    jk.block(kResidualSize, 0, 2 * k_touches, 2 * k_touches) =
        touch_rows.middleCols(7, 2 * k_touches);
    if (free_phase) {
      jk.row(transversality_row) =
          along.transpose() * sensitivity.block(kLr, 7, 6, 2 * k_touches) / z[0];
    }
  }
  if (free_phase && jacobians[tau_block] != nullptr) {
    Eigen::Map<Eigen::VectorXd> jtau(jacobians[tau_block], rows);
    jtau.setZero();
    jtau.head<6>() = -along;
    jtau[transversality_row] =
        lambda_f.dot(cr3bp::BallisticJacobian(arrival, problem_.mu) * along) / z[0];
  }
  return true;
}

bool ShootingSolver::Options::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "ShootingSolver::Options::" + message;
    return false;
  };
  std::string inner;
  if (!propagation.IsValid(&inner)) return fail("propagation: " + inner);
  if (!reintegration.IsValid(&inner)) return fail("reintegration: " + inner);
  if (!(position_tolerance > 0.0)) return fail("position_tolerance must be > 0");
  if (!(velocity_tolerance > 0.0)) return fail("velocity_tolerance must be > 0");
  if (!(touch_altitude_tolerance_km > 0.0)) return fail("touch_altitude_tolerance_km must be > 0");
  // A NaN or a non-positive threshold would make every free phase unconverged, or none.
  if (!(transversality_tolerance > 0.0)) return fail("transversality_tolerance must be > 0");
  if (!(residual_tolerance > 0.0)) return fail("residual_tolerance must be > 0");
  if (!(initial_trust_region_radius > 0.0)) return fail("initial_trust_region_radius must be > 0");
  if (!(max_wall_s > 0.0)) return fail("max_wall_s must be > 0");
  if (max_iterations < 1) {
    return fail("max_iterations must be >= 1, got " + std::to_string(max_iterations));
  }
  if (!(function_tolerance >= 0.0)) return fail("function_tolerance must be >= 0");
  if (!(gradient_tolerance >= 0.0)) return fail("gradient_tolerance must be >= 0");
  if (!(parameter_tolerance >= 0.0)) return fail("parameter_tolerance must be >= 0");
  return true;
}

std::string ShootingSummary::BriefReport() const {
  if (!multiple) {
    return Format(
        "%s: %d iterations (%d successful), |residual| %.3e -> %.3e, %.3f s (solve "
        "%.3f s, re-integration %.3f s); %s",
        std::string(ToString(status)).c_str(),
        iterations,
        successful_iterations,
        initial_residual_norm,
        final_residual_norm,
        wall_s,
        solve_wall_s,
        reintegration_wall_s,
        message.c_str());
  }
  const MultipleShootingDetails& m = *multiple;
  const double max_defect = m.node_defects.empty()
                                ? 0.0
                                : *std::max_element(m.node_defects.begin(), m.node_defects.end());
  return Format(
      "%s: K = %d, %d iterations (%d successful), |residual| %.3e -> %.3e, max node "
      "defect %.3e, |d[r,v](tf)/dz| %.3e; its single re-integration pos_err %.3e, "
      "vel_err %.3e; %s; %.3f s (multiple shooting %.3f s, %s); %s",
      std::string(ToString(status)).c_str(),
      m.segments,
      m.iterations,
      m.successful_iterations,
      initial_residual_norm,
      final_residual_norm,
      max_defect,
      m.terminal_sensitivity,
      m.pos_err,
      m.vel_err,
      m.finished_with_single_shooting
          ? Format("single-shooting finish: %d iterations", m.finish_iterations).c_str()
          : "no single-shooting finish",
      wall_s,
      solve_wall_s,
      m.linear_solver.c_str(),
      message.c_str());
}

std::string ShootingSummary::FullReport() const {
  std::string out = Format("Shooting summary (%s)\n", multiple ? "multiple" : "single");
  out += Format("  status                %s\n", std::string(ToString(status)).c_str());
  out += Format("  message               %s\n", message.c_str());
  out += Format("  iterations            %d (%d successful)\n", iterations, successful_iterations);
  out +=
      Format("  |residual|            %.3e -> %.3e\n", initial_residual_norm, final_residual_norm);
  out += Format("  wall time             %.3f s (solve %.3f s, re-integration %.3f s)\n",
                wall_s,
                solve_wall_s,
                reintegration_wall_s);
  if (tolerances) {
    const SolveTolerances& t = *tolerances;
    out += Format(
        "  tolerances            RKF78 solve %.1e/%.1e, check %.1e/%.1e (abs/rel); pos %.1e LU, "
        "vel %.1e VU, touch %.1e km, transversality %.1e, residual %.1e\n",
        t.solve_abs,
        t.solve_rel,
        t.check_abs,
        t.check_rel,
        t.position,
        t.velocity,
        t.touch_altitude_km,
        t.transversality,
        t.residual);
  }
  if (multiple) {
    const MultipleShootingDetails& m = *multiple;
    out += Format("  segments              %d (%s)\n", m.segments, m.linear_solver.c_str());
    out += Format("  multiple shooting     %d iterations (%d successful)\n",
                  m.iterations,
                  m.successful_iterations);
    std::string defects;
    for (double d : m.node_defects) defects += Format(" %.3e", d);
    out += "  node defects         " + (defects.empty() ? std::string(" none") : defects) + "\n";
    out += Format("  |d[r,v](tf)/dz|       %.3e\n", m.terminal_sensitivity);
    out +=
        Format("  its re-integration    pos_err %.3e LU, vel_err %.3e VU\n", m.pos_err, m.vel_err);
    out += m.finished_with_single_shooting ? Format("  single-shooting finish %s, %d iterations\n",
                                                    std::string(ToString(m.finish_status)).c_str(),
                                                    m.finish_iterations)
                                           : std::string("  single-shooting finish none\n");
  }
  out +=
      "  Ceres                 " + (ceres_report.empty() ? std::string("not run") : ceres_report);
  return out;
}

SolveTolerances TolerancesOf(const ShootingSolver::Options& options) {
  SolveTolerances t;
  t.solve_abs = options.propagation.abs_tolerance;
  t.solve_rel = options.propagation.rel_tolerance;
  t.check_abs = options.reintegration.abs_tolerance;
  t.check_rel = options.reintegration.rel_tolerance;
  t.position = options.position_tolerance;
  t.velocity = options.velocity_tolerance;
  t.touch_altitude_km = options.touch_altitude_tolerance_km;
  t.transversality = options.transversality_tolerance;
  t.residual = options.residual_tolerance;
  return t;
}

ShootingSolver::Options WithTolerances(ShootingSolver::Options options, const SolveTolerances& t) {
  options.propagation.abs_tolerance = t.solve_abs;
  options.propagation.rel_tolerance = t.solve_rel;
  options.reintegration.abs_tolerance = t.check_abs;
  options.reintegration.rel_tolerance = t.check_rel;
  options.position_tolerance = t.position;
  options.velocity_tolerance = t.velocity;
  options.touch_altitude_tolerance_km = t.touch_altitude_km;
  options.transversality_tolerance = t.transversality;
  options.residual_tolerance = t.residual;
  return options;
}

ConvergenceCheck CheckConvergence(const ShootingProblem& problem,
                                  const ShootingSolver::Options& options,
                                  const Reintegration& check,
                                  int touches,
                                  std::optional<double> tau) {
  ConvergenceCheck out;
  // The touch conditions: the altitude's distance from the bound (km) and the radial speed
  // d.v / |d| = (dS/dt) / (2 |d|) (VU).
  for (const Reintegration::TouchCheck& t : check.touches) {
    out.touch_gap_km =
        std::max(out.touch_gap_km, std::abs(t.altitude_km - problem.min_altitude_km.value()));
    out.touch_speed =
        std::max(out.touch_speed, std::abs(t.ds_dt) / (2.0 * problem.Bound().radius()));
  }
  out.converged = check.status == indirect::PropagationStatus::kReachedEnd &&
                  check.pos_err < options.position_tolerance &&
                  check.vel_err < options.velocity_tolerance &&
                  out.touch_gap_km < options.touch_altitude_tolerance_km &&
                  out.touch_speed < options.velocity_tolerance &&
                  std::abs(check.transversality) < options.transversality_tolerance;
  out.message =
      Format("re-integration: %s, pos_err %.3e LU, vel_err %.3e VU (tolerances %.1e, %.1e)",
             std::string(indirect::ToString(check.status)).c_str(),
             check.pos_err,
             check.vel_err,
             options.position_tolerance,
             options.velocity_tolerance);
  if (touches > 0) {
    out.message += Format(", %d touches: |altitude - bound| <= %.3e km, |radial speed| <= %.3e VU",
                          touches,
                          out.touch_gap_km,
                          out.touch_speed);
  }
  if (problem.arrival) {
    out.message += Format(", arrival phase %.9f TU, |lambda(tf) . dX_h/dtau| %.3e (tolerance %.1e)",
                          tau.value_or(std::numeric_limits<double>::quiet_NaN()),
                          std::abs(check.transversality),
                          options.transversality_tolerance);
  }
  return out;
}

ShootingSolver::ShootingSolver(const ShootingProblem& problem, const Options& options)
    : problem_(problem), options_(options) {}

IndirectSolution ShootingSolver::Solve(const indirect::Costate& lambda,
                                       double tf_guess,
                                       Summary* summary,
                                       std::span<const Touch> touches,
                                       std::optional<double> tau_guess) const {
  return Solve(ToUnitForm(lambda), tf_guess, summary, touches, tau_guess);
}

IndirectSolution ShootingSolver::Solve(const UnitCostate& z_guess,
                                       double tf_guess,
                                       Summary* summary,
                                       std::span<const Touch> touches,
                                       std::optional<double> tau_guess) const {
  const auto start = std::chrono::steady_clock::now();
  *summary = Summary{};
  IndirectSolution solution;
  std::string error;
  if (!options_.IsValid(&error)) {
    summary->status = ShootingStatus::kInvalidOptions;
    summary->message = error;
    return solution;
  }
  summary->tolerances = TolerancesOf(options_);
  if (!touches.empty() && !problem_.min_altitude_km) {
    summary->status = ShootingStatus::kInvalidOptions;
    summary->message = "touches of the altitude bound given to a problem without one";
    return solution;
  }
  const bool free_phase = problem_.arrival.has_value();
  if (tau_guess && !free_phase) {
    summary->status = ShootingStatus::kInvalidOptions;
    summary->message = "an arrival phase given to a problem with a fixed target";
    return solution;
  }
  double tau = free_phase ? tau_guess.value_or(problem_.arrival->target_tau) : 0.0;
  UnitCostate z = z_guess.normalized();
  double tf = tf_guess;
  const int k_touches = static_cast<int>(touches.size());
  // [t_1, nu_1, ...] with nu in z's scale.
  std::vector<double> touch_parameters;
  for (const Touch& touch : touches) {
    touch_parameters.push_back(touch.t);
    touch_parameters.push_back(touch.nu * z[0]);
  }
  const internal::WallGuard guard(start, options_.max_wall_s);
  const ShootingCostFunction evaluate(problem_, options_.propagation, guard.deadline(), k_touches);
  const int rows = evaluate.rows();
  Eigen::VectorXd r(rows);
  // The blocks in the cost function's order: z, tf, the touches if any, tau if free.
  std::vector<double*> blocks = {z.data(), &tf};
  if (k_touches > 0) blocks.push_back(touch_parameters.data());
  if (free_phase) blocks.push_back(&tau);
  const std::vector<const double*> parameter_vector(blocks.begin(), blocks.end());
  const double* const* parameters = parameter_vector.data();
  if (!evaluate.Evaluate(parameters, r.data(), nullptr)) {
    summary->status = guard.TimedOut() ? ShootingStatus::kTimedOut : ShootingStatus::kInvalidGuess;
    summary->message = guard.TimedOut()
                           ? guard.Message() + " in the guess's first propagation"
                           : "the guess does not propagate to tf: tf <= 0, |lv(0)| = 0, "
                             "non-finite or a primary hit";
    summary->wall_s = Seconds(start);
    return solution;
  }
  summary->initial_residual_norm = r.norm();

  ceres::Problem problem;
  // The problem owns the cost function.
  problem.AddResidualBlock(
      new ShootingCostFunction(problem_, options_.propagation, guard.deadline(), k_touches),
      nullptr,
      blocks);
  ResidualCallback callback(options_.residual_tolerance);
  const ceres::Solver::Options ceres_options = internal::CeresOptions(options_, guard, &callback);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(ceres_options, &problem, &ceres_summary);
  internal::RecordCeres(ceres_summary, start, summary);
  summary->final_residual_norm = std::sqrt(2.0 * ceres_summary.final_cost);

  // With the STM, as Ceres evaluated its iterates: the STM's error control changes the steps, and
  // on a multi-revolution arc that moves the end point by more than residual_tolerance.
  std::vector<double> unused_z(rows * kUnitCostateSize), unused_tf(rows),
      unused_touches(rows * 2 * k_touches), unused_tau(rows);
  std::vector<double*> jacobians = {unused_z.data(), unused_tf.data()};
  if (k_touches > 0) jacobians.push_back(unused_touches.data());
  if (free_phase) jacobians.push_back(unused_tau.data());
  const bool solve_timed_out = guard.TimedOut();
  // A fresh allowance: past the solve's deadline this evaluation would be refused.
  const ShootingCostFunction final_evaluate(problem_,
                                            options_.propagation,
                                            guard.DeadlineFrom(std::chrono::steady_clock::now()),
                                            k_touches);
  if (!final_evaluate.Evaluate(parameters, r.data(), jacobians.data())) {
    r.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  solution.unit = z.normalized();
  solution.tf = tf;
  solution.m_p = problem_.engine.MassFlow() * tf;
  solution.residual = r.head<kPhysicalResidualSize>();
  if (free_phase) solution.tau = tau;
  if (internal::EndsAtBadMultiplier(z[0], ceres_summary, start, summary)) return solution;
  solution.lambda0 = ToMultiplierOne(solution.unit);
  for (int k = 0; k < k_touches; ++k) {
    solution.touches.push_back(
        {touch_parameters[2 * k], touch_parameters[2 * k + 1] / solution.unit[0]});
  }

  const auto check_start = std::chrono::steady_clock::now();
  solution.reintegration =
      Reintegrate(solution.lambda0, tf, &solution.trajectory, solution.touches, solution.tau);
  summary->reintegration_wall_s = Seconds(check_start);
  const ConvergenceCheck check =
      CheckConvergence(problem_, options_, solution.reintegration, k_touches, solution.tau);
  solution.converged = check.converged;
  summary->status = solution.converged ? ShootingStatus::kConverged
                    : solve_timed_out  ? ShootingStatus::kTimedOut
                                       : ShootingStatus::kNotConverged;
  summary->message = check.message + "; " +
                     (solve_timed_out && !solution.converged ? guard.Message() + "; " : "") +
                     "Ceres: " + ceres_summary.message;
  summary->wall_s = Seconds(start);
  return solution;
}

Reintegration ShootingSolver::Reintegrate(const indirect::Costate& lambda,
                                          double tf,
                                          cr3bp::Trajectory* samples,
                                          std::span<const Touch> touches,
                                          std::optional<double> tau) const {
  const indirect::MinTimeSystem system(problem_.engine, problem_.mu, 1.0);
  cr3bp::IntegratorOptions propagation = options_.reintegration;
  propagation.max_wall_s = std::min(propagation.max_wall_s, options_.max_wall_s);
  const indirect::MinTimePropagator propagator(system, propagation, problem_.lu_km);
  StateCostate y;
  y << problem_.initial, 1.0, lambda;
  Reintegration out;
  out.h0 = system.Hamiltonian(y);
  cr3bp::Trajectory local;
  cr3bp::Trajectory& path = samples != nullptr ? *samples : local;
  path.samples.clear();
  // The altitudes are the located periapses' (and the end points'): the steps, which an observer
  // never changes, sample H and the trajectory.
  const std::vector<cr3bp::Event> events = {
      cr3bp::ApsisEvent(cr3bp::Primary::kEarth, cr3bp::Apsis::kPeriapsis, problem_.mu),
      cr3bp::ApsisEvent(cr3bp::Primary::kMoon, cr3bp::Apsis::kPeriapsis, problem_.mu)};
  cr3bp::Watch<indirect::StateCostateArray> watch;
  watch.events = events;
  watch.event_components = indirect::kStateCostateSize;
  double earth_lu = std::numeric_limits<double>::infinity();
  double moon_lu = earth_lu;
  auto note_distances = [&](const StateCostate& state) {
    const cr3bp::Vector3 r = state.head<3>();
    earth_lu = std::min(earth_lu, cr3bp::EarthDistance(r, problem_.mu));
    moon_lu = std::min(moon_lu, cr3bp::MoonDistance(r, problem_.mu));
  };
  watch.observer = [&](double t, const indirect::StateCostateArray& y_t) {
    const Eigen::Map<const StateCostate> state(y_t.data());
    out.h_drift = std::max(out.h_drift, std::abs(system.Hamiltonian(state) - out.h0));
    // An arc's first point is the previous arc's last (after its jump): one sample per time.
    if (!path.samples.empty() && path.samples.back().t == t) path.samples.pop_back();
    path.samples.push_back(
        {t, state.head<6>(), y_t[6], indirect::MinTimeSystem::ThrustDirection(state)});
  };
  note_distances(y);
  // The arcs between the touches; each touch's jump is applied at the end of its arc.
  double t = 0.0;
  out.status = indirect::PropagationStatus::kReachedEnd;
  for (std::size_t k = 0; k <= touches.size(); ++k) {
    const double t_end = k < touches.size() ? touches[k].t : tf;
    const auto run = propagator.Run(y, t, t_end, watch);
    for (const auto& hit : run.events) {
      const cr3bp::Vector3 r(hit.y[0], hit.y[1], hit.y[2]);
      if (hit.event == 0) {
        const double d = cr3bp::EarthDistance(r, problem_.mu);
        earth_lu = std::min(earth_lu, d);
        out.perigee_t.push_back(hit.t);
        out.perigee_km.push_back(d * problem_.lu_km - cr3bp::kEarthRadiusKm);
      }
      if (hit.event == 1) moon_lu = std::min(moon_lu, cr3bp::MoonDistance(r, problem_.mu));
    }
    y = Eigen::Map<const StateCostate>(run.y.data());
    note_distances(y);
    if (run.status != indirect::PropagationStatus::kReachedEnd) {
      out.status = run.status;
      break;
    }
    t = t_end;
    if (k == touches.size()) break;
    const indirect::AltitudeBound bound = problem_.Bound();
    const StateCostate y_plus = bound.Apply(y, touches[k].nu);
    const double d = bound.FromEarth(y).norm();
    out.touches.push_back({d * problem_.lu_km - cr3bp::kEarthRadiusKm,
                           2.0 * bound.FromEarth(y).dot(y.segment<3>(3)),
                           system.Hamiltonian(y_plus) - system.Hamiltonian(y),
                           bound.Jump(y, touches[k].nu)});
    // The touch is a perigee at the arc's end, where the event (a sign change inside a step)
    // may or may not see it: it is listed here once.
    if (out.perigee_t.empty() || std::abs(out.perigee_t.back() - t) > 1e-9) {
      out.perigee_t.push_back(t);
      out.perigee_km.push_back(out.touches.back().altitude_km);
    }
    y = y_plus;
  }
  const StateCostate& yf = y;
  out.arrival = problem_.target;
  if (problem_.arrival) {
    const std::optional<cr3bp::Vector6> x =
        tau ? problem_.arrival->orbit.StateAt(*tau) : std::nullopt;
    if (x) {
      out.arrival = *x;
      out.transversality = yf.segment<6>(kLr).dot(cr3bp::BallisticDerivative(*x, problem_.mu));
    } else {
      // No arrival state to compare with: the check cannot pass.
      out.arrival.setConstant(std::numeric_limits<double>::quiet_NaN());
      out.transversality = std::numeric_limits<double>::quiet_NaN();
    }
  }
  out.pos_err = (yf.head<3>() - out.arrival.head<3>()).norm();
  out.vel_err = (yf.segment<3>(3) - out.arrival.tail<3>()).norm();
  out.lm_tf = yf[kLm];
  out.min_altitude = {earth_lu * problem_.lu_km - cr3bp::kEarthRadiusKm,
                      moon_lu * problem_.lu_km - cr3bp::kMoonRadiusKm};
  // N_rev as METHOD.md §3.3: theta unwrapped from atan2 of the initial state, theta_f = 0.
  const double theta = UnwrappedFinalAngle(path, problem_.mu);
  out.n_rev = static_cast<int>(std::lround(theta / (2.0 * std::numbers::pi)));
  return out;
}

IndirectSolution SolveTighter(const ShootingProblem& problem,
                              const ShootingSolver::Options& options,
                              const Tightening& tightening,
                              IndirectSolution solution,
                              ShootingSolver::Summary* summary,
                              const std::function<void(const std::string&)>& report) {
  ShootingSolver::Options tight = options;
  // The next solve's tolerance against the tightest up to the rounding of the divisions by 10
  // (1e-13 / 10 / 10 / 10 is 1.0000000000000001e-16, which a plain comparison takes for a
  // tolerance above 1e-16 and tightens once more).
  const auto next = [&] { return tight.propagation.rel_tolerance / 10.0; };
  while (!solution.converged && summary->status == ShootingStatus::kNotConverged &&
         std::max(solution.reintegration.pos_err, solution.reintegration.vel_err) <
             tightening.below &&
         next() >= tightening.tightest_solve_tolerance * (1.0 - 1e-9)) {
    const double solve_tolerance = next();
    tight.propagation = cr3bp::IntegratorOptions::WithTolerance(solve_tolerance);
    tight.reintegration = cr3bp::IntegratorOptions::WithTolerance(
        std::max(kFinestCheckTolerance,
                 std::min(tight.reintegration.rel_tolerance, solve_tolerance / 10.0)));
    ShootingSolver::Summary again;
    solution = ShootingSolver(problem, tight)
                   .Solve(solution.unit, solution.tf, &again, solution.touches, solution.tau);
    if (report) {
      report(Format("solve again with the integration at %.0e (check at %.0e): ",
                    solve_tolerance,
                    tight.reintegration.rel_tolerance) +
             again.BriefReport());
    }
    again.iterations += summary->iterations;
    again.successful_iterations += summary->successful_iterations;
    again.wall_s += summary->wall_s;
    again.initial_residual_norm = summary->initial_residual_norm;
    *summary = std::move(again);
  }
  return solution;
}

}  // namespace lt3b::shooting
