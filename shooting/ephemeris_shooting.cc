#include "shooting/ephemeris_shooting.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cr3bp/format.h"
#include "shooting/solve_support.h"

namespace lt3b::shooting {
namespace {

using internal::Seconds;
constexpr int kN = indirect::kStateCostateSize;
using indirect::StateCostate;

}  // namespace

EphemerisProblem EphemerisProblem::FromCase(const cr3bp::Case& c,
                                            const ephemeris::Epoch& epoch,
                                            double span_tu,
                                            const std::string& field) {
  return EphemerisProblem{c.mu,
                          c.units,
                          c.engine(),
                          c.initial,
                          c.target,
                          ephemeris::ForceModel(epoch, c.mu, c.units, span_tu, field)};
}

ephemeris::CircularImage EphemerisProblem::Circular() const {
  return ephemeris::CircularImage(model.axes0(), mu);
}

cr3bp::Vector6 EphemerisProblem::Normalised(const cr3bp::Vector6& km) const {
  cr3bp::Vector6 out;
  out.head<3>() = km.head<3>() / units.lu_km;
  out.tail<3>() = km.tail<3>() * units.tu_s / units.lu_km;
  return out;
}

cr3bp::Vector6 EphemerisProblem::InKm(const cr3bp::Vector6& normalised) const {
  cr3bp::Vector6 out;
  out.head<3>() = normalised.head<3>() * units.lu_km;
  out.tail<3>() = normalised.tail<3>() * units.lu_km / units.tu_s;
  return out;
}

BoundaryPoint EphemerisProblem::Departure(double eps) const {
  const ephemeris::SynodicMap fixed(model.epoch(), mu, units, ephemeris::LengthScale::kFixed);
  const cr3bp::Vector6 circle = Circular().StateToInertial(departure, 0.0);
  const cr3bp::Vector6 real = Normalised(fixed.ToInertial(departure, 0.0));
  BoundaryPoint p;
  p.per_eps = real - circle;
  p.x = circle + eps * p.per_eps;
  return p;
}

BoundaryPoint EphemerisProblem::Target(double t, double eps) const {
  const ephemeris::SynodicMap pulsating(
      model.epoch(), mu, units, ephemeris::LengthScale::kPulsating);
  const ephemeris::CircularImage circular = Circular();
  // The point's position moves with the map alone: its rate is the map's velocity of the point at
  // rest (rho' = 0), as the target's own velocity is a state, not a motion of the point. The
  // velocity's rates, and the position's second, by differences of the map's velocities.
  cr3bp::Vector6 at_rest = target;
  at_rest.tail<3>().setZero();
  const auto velocity_at = [&](const cr3bp::Vector6& x, double dt) {
    return Normalised(pulsating.ToInertial(x, t + dt)).tail<3>().eval();
  };
  constexpr double h = kTargetRateStepTu;
  const auto first = [&](const cr3bp::Vector6& x) {
    return ((8.0 * (velocity_at(x, h) - velocity_at(x, -h)) -
             (velocity_at(x, 2.0 * h) - velocity_at(x, -2.0 * h))) /
            (12.0 * h))
        .eval();
  };
  const cr3bp::Vector6 real = Normalised(pulsating.ToInertial(target, t));
  const cr3bp::Vector3 v0 = real.tail<3>();
  const cr3bp::Vector3 second =
      (16.0 * (velocity_at(target, h) + velocity_at(target, -h)) -
       (velocity_at(target, 2.0 * h) + velocity_at(target, -2.0 * h)) - 30.0 * v0) /
      (12.0 * h * h);
  cr3bp::Vector6 real_rate, real_rate2;
  real_rate << velocity_at(at_rest, 0.0), first(target);
  real_rate2 << first(at_rest), second;
  const cr3bp::Vector6 circle = circular.StateToInertial(target, t);
  const cr3bp::Vector6 circle_rate = circular.StateRate(target, t, 1);
  const cr3bp::Vector6 circle_rate2 = circular.StateRate(target, t, 2);
  BoundaryPoint p;
  p.per_eps = real - circle;
  p.rate_per_eps = real_rate - circle_rate;
  p.x = circle + eps * p.per_eps;
  p.rate = circle_rate + eps * p.rate_per_eps;
  p.rate2 = circle_rate2 + eps * (real_rate2 - circle_rate2);
  return p;
}

EphemerisCostFunction::EphemerisCostFunction(const EphemerisProblem& problem,
                                             const cr3bp::IntegratorOptions& propagation,
                                             double eps,
                                             Clock::time_point deadline)
    : problem_(&problem), propagation_(propagation), eps_(eps), deadline_(deadline) {}

bool EphemerisCostFunction::Evaluate(double const* const* parameters,
                                     double* residuals,
                                     double** jacobians) const {
  return EvaluateWithEpsDerivative(parameters, residuals, jacobians, nullptr);
}

bool EphemerisCostFunction::EvaluateWithEpsDerivative(double const* const* parameters,
                                                      double* residuals,
                                                      double** jacobians,
                                                      double* d_eps) const {
  const Eigen::Map<const UnitCostate> z(parameters[0]);
  const double tf = parameters[1][0];
  if (!(tf > 0.0) || !z.allFinite() || z.segment<3>(1 + indirect::kLv - 7).norm() == 0.0) {
    return false;
  }
  cr3bp::IntegratorOptions options = propagation_;
  if (!internal::WithinDeadline(deadline_, &options)) return false;
  const BoundaryPoint start = problem_->Departure(eps_);
  StateCostate y0;
  y0.head<6>() = start.x;
  y0[6] = 1.0;
  y0.tail<7>() = z.tail<7>();
  // Multiplier 0 in the system: H's lambda0 term is z[0], added below.
  const ephemeris::EphemerisMinTimeSystem system(problem_->engine, problem_->model, eps_, 0.0);
  const ephemeris::EphemerisPropagator propagator(system, options, problem_->units.lu_km);
  const bool need_stm = jacobians != nullptr || d_eps != nullptr;
  ephemeris::EpsPropagation run;
  if (need_stm) {
    run = propagator.PropagateWithStm(y0, 0.0, tf);
  } else {
    static_cast<indirect::Propagation&>(run) = propagator.Propagate(y0, 0.0, tf);
  }
  if (run.status != indirect::PropagationStatus::kReachedEnd) return false;
  const StateCostate& yf = run.final_state;
  const BoundaryPoint end = problem_->Target(tf, eps_);
  const StateCostate f = system.Derivative(tf, yf);
  const Eigen::Matrix<double, 6, 1> lrv = yf.segment<6>(indirect::kLr);
  Eigen::Map<Residuals> r(residuals);
  r.head<6>() = yf.head<6>() - end.x;
  r[6] = yf[indirect::kLm];
  r[7] = z[0] + system.Hamiltonian(tf, yf) - lrv.dot(end.rate);
  r[8] = z.squaredNorm() - 1.0;
  if (!need_stm) return true;

  // dH/dy(tf) of row 7: [-lambda', x' - (dx_f/dt, 0)].
  Eigen::Matrix<double, kN, 1> g;
  g.head<7>() = -f.tail<7>();
  g.tail<7>() = f.head<7>();
  g.segment<6>(7) -= end.rate;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<JacobianZ> jz(jacobians[0]);
    jz.setZero();
    jz.block<6, 7>(0, 1) = run.stm.block<6, 7>(0, 7);
    jz.block<1, 7>(6, 1) = run.stm.block<1, 7>(indirect::kLm, 7);
    jz.block<1, 7>(7, 1) = g.transpose() * run.stm.block<kN, 7>(0, 7);
    jz(7, 0) = 1.0;
    jz.row(8) = 2.0 * z.transpose();
  }
  if (jacobians != nullptr && jacobians[1] != nullptr) {
    Eigen::Map<JacobianTf> jt(jacobians[1]);
    jt.head<6>() = f.head<6>() - end.rate;
    jt[6] = f[indirect::kLm];
    jt[7] = system.HamiltonianTimeRate(tf, yf) - f.segment<6>(indirect::kLr).dot(end.rate) -
            lrv.dot(end.rate2);
    jt[8] = 0.0;
  }
  if (d_eps != nullptr) {
    const StateCostate dy = run.d_eps + run.stm.leftCols<6>() * start.per_eps;
    Eigen::Map<Residuals> de(d_eps);
    de.head<6>() = dy.head<6>() - end.per_eps;
    de[6] = dy[indirect::kLm];
    // H's explicit eps dependence is lv . dg/deps, the v rows of df/deps.
    const StateCostate explicit_f = system.EpsDerivative(tf, yf);
    de[7] = g.dot(dy) + yf.segment<3>(indirect::kLv).dot(explicit_f.segment<3>(3)) -
            lrv.dot(end.rate_per_eps);
    de[8] = 0.0;
  }
  return true;
}

Reintegration ReintegrateEphemeris(const EphemerisProblem& problem,
                                   const cr3bp::IntegratorOptions& options,
                                   const indirect::Costate& lambda,
                                   double tf,
                                   double eps,
                                   cr3bp::Trajectory* samples,
                                   double* terminal_condition) {
  const ephemeris::EphemerisMinTimeSystem system(problem.engine, problem.model, eps, 1.0);
  const ephemeris::EphemerisPropagator propagator(system, options, problem.units.lu_km);
  StateCostate y0;
  y0.head<6>() = problem.Departure(eps).x;
  y0[6] = 1.0;
  y0.tail<7>() = lambda;
  const indirect::Propagation run = propagator.Propagate(y0, 0.0, tf, samples);
  const BoundaryPoint end = problem.Target(tf, eps);
  Reintegration check;
  check.status = run.status;
  check.arrival = end.x;
  check.pos_err = (run.final_state.head<3>() - end.x.head<3>()).norm();
  check.vel_err = (run.final_state.segment<3>(3) - end.x.tail<3>()).norm();
  check.lm_tf = run.final_state[indirect::kLm];
  check.h0 = system.Hamiltonian(0.0, y0);
  if (terminal_condition != nullptr) {
    *terminal_condition = system.Hamiltonian(tf, run.final_state) -
                          run.final_state.segment<6>(indirect::kLr).dot(end.rate);
  }
  if (run.status != indirect::PropagationStatus::kReachedEnd) {
    check.pos_err = check.vel_err = std::numeric_limits<double>::infinity();
  }
  return check;
}

EphemerisSolution SolveEphemeris(const EphemerisProblem& problem,
                                 const ShootingSolver::Options& options,
                                 const UnitCostate& z_guess,
                                 double tf_guess,
                                 double eps,
                                 ShootingSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = ShootingSummary{};
  EphemerisSolution solution;
  solution.eps = eps;
  std::string error;
  if (!options.IsValid(&error)) {
    summary->status = ShootingStatus::kInvalidOptions;
    summary->message = error;
    return solution;
  }
  summary->tolerances = TolerancesOf(options);
  UnitCostate z = z_guess.normalized();
  double tf = tf_guess;
  const internal::WallGuard guard(start, options.max_wall_s);
  double* blocks[] = {z.data(), &tf};
  const double* const parameters[] = {z.data(), &tf};
  Residuals r;
  if (!EphemerisCostFunction(problem, options.propagation, eps, guard.deadline())
           .Evaluate(parameters, r.data(), nullptr)) {
    summary->status = guard.TimedOut() ? ShootingStatus::kTimedOut : ShootingStatus::kInvalidGuess;
    summary->message = "the guess does not propagate to tf in the ephemeris model";
    summary->wall_s = Seconds(start);
    return solution;
  }
  summary->initial_residual_norm = r.norm();
  ceres::Problem ceres_problem;
  ceres_problem.AddResidualBlock(
      new EphemerisCostFunction(problem, options.propagation, eps, guard.deadline()),
      nullptr,
      blocks[0],
      blocks[1]);
  internal::ResidualCallback callback(options.residual_tolerance);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(internal::CeresOptions(options, guard, &callback), &ceres_problem, &ceres_summary);
  internal::RecordCeres(ceres_summary, start, summary);
  summary->final_residual_norm = std::sqrt(2.0 * ceres_summary.final_cost);
  const bool solve_timed_out = guard.TimedOut();
  JacobianZ unused_z;
  JacobianTf unused_tf;
  double* jacobians[] = {unused_z.data(), unused_tf.data()};
  if (!EphemerisCostFunction(problem, options.propagation, eps)
           .Evaluate(parameters, r.data(), jacobians)) {
    r.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  solution.unit = z.normalized();
  solution.tf = tf;
  solution.m_p = problem.engine.MassFlow() * tf;
  solution.residual = r;
  if (internal::EndsAtBadMultiplier(z[0], ceres_summary, start, summary)) return solution;
  solution.lambda0 = ToMultiplierOne(solution.unit);
  const auto check_start = std::chrono::steady_clock::now();
  solution.reintegration = ReintegrateEphemeris(problem,
                                                options.reintegration,
                                                solution.lambda0,
                                                tf,
                                                eps,
                                                &solution.trajectory,
                                                &solution.terminal_condition);
  summary->reintegration_wall_s = Seconds(check_start);
  // The one rule, for a fixed end point (no bound, no free phase).
  const ConvergenceCheck check =
      CheckConvergence(ShootingProblem{}, options, solution.reintegration);
  solution.converged = check.converged;
  summary->status = solution.converged ? ShootingStatus::kConverged
                    : solve_timed_out  ? ShootingStatus::kTimedOut
                                       : ShootingStatus::kNotConverged;
  summary->message = check.message + "; Ceres: " + ceres_summary.message;
  summary->wall_s = Seconds(start);
  return solution;
}

UnitCostate MappedUnitCostate(const EphemerisProblem& problem, const indirect::Costate& synodic) {
  StateCostate y;
  y.head<6>() = problem.departure;
  y[6] = 1.0;
  y.tail<7>() = synodic;
  return ToUnitForm(problem.Circular().ToInertial(y, 0.0).tail<7>());
}

EphemerisContinuation ContinueToEphemeris(const EphemerisProblem& problem,
                                          const ShootingSolver::Options& options,
                                          const ArclengthOptions& arclength,
                                          const indirect::Costate& synodic_lambda,
                                          double tf) {
  const auto start = std::chrono::steady_clock::now();
  EphemerisContinuation out;
  constexpr int kUnknowns = kUnitCostateSize + 1;
  ArclengthProblem curve;
  curve.unknowns = kUnknowns;
  curve.evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    const double* const parameters[] = {w.data(), w.data() + kUnitCostateSize};
    const EphemerisCostFunction cost(problem, options.propagation, w[kUnknowns]);
    f->resize(kResidualSize);
    if (jacobian == nullptr) return cost.Evaluate(parameters, f->data(), nullptr);
    JacobianZ jz;
    JacobianTf jt;
    Residuals de;
    double* jacobians[] = {jz.data(), jt.data()};
    if (!cost.EvaluateWithEpsDerivative(parameters, f->data(), jacobians, de.data())) {
      return false;
    }
    jacobian->resize(kResidualSize, kUnknowns + 1);
    jacobian->leftCols<kUnitCostateSize>() = jz;
    jacobian->col(kUnitCostateSize) = jt;
    jacobian->col(kUnknowns) = de;
    return true;
  };
  Eigen::VectorXd w0(kUnknowns + 1);
  w0.head<kUnitCostateSize>() = MappedUnitCostate(problem, synodic_lambda);
  w0[kUnitCostateSize] = tf;
  w0[kUnknowns] = 0.0;
  ArclengthOptions o = arclength;
  o.p_target = 1.0;
  o.p_min = -0.5;
  o.p_max = 1.5;
  out.curve = Continue(curve, w0, o);
  const Eigen::VectorXd& last = out.curve.path.empty() ? w0 : out.curve.path.back().w;
  out.solution = SolveEphemeris(problem,
                                options,
                                last.head<kUnitCostateSize>(),
                                last[kUnitCostateSize],
                                out.curve.IsSolutionUsable() ? 1.0 : last[kUnknowns],
                                &out.summary);
  out.wall_s = Seconds(start);
  return out;
}

namespace {

constexpr int kFuelRows[7] = {0, 1, 2, 3, 4, 5, indirect::kLm};

FuelVector FuelRows(const StateCostate& v) {
  FuelVector out;
  for (int i = 0; i < 7; ++i) out[i] = v[kFuelRows[i]];
  return out;
}

StateCostate FuelStart(const EphemerisProblem& problem,
                       const indirect::Costate& lambda,
                       double eps) {
  StateCostate y0;
  y0 << problem.Departure(eps).x, 1.0, lambda;
  return y0;
}

}  // namespace

FuelEvaluation EvaluateEphemerisFuel(const EphemerisProblem& problem,
                                     const cr3bp::IntegratorOptions& propagation,
                                     const indirect::Costate& lambda,
                                     double tf,
                                     double eps,
                                     double smoothing,
                                     bool with_jacobian) {
  FuelEvaluation out;
  if (!(tf > 0.0) || !lambda.allFinite() || !(smoothing >= 0.0) ||
      lambda.segment<3>(3).norm() == 0.0) {
    out.detail = "tf <= 0, smoothing < 0, a non-finite costate or lv(0) = 0";
    return out;
  }
  const ephemeris::EphemerisFuelSystem system(problem.engine, problem.model, eps, smoothing);
  const ephemeris::EphemerisFuelPropagator propagator(system, propagation, problem.units.lu_km);
  const BoundaryPoint start = problem.Departure(eps);
  const indirect::FuelPropagation run =
      propagator.Propagate(FuelStart(problem, lambda, eps), 0.0, tf, with_jacobian);
  if (!run.ok()) {
    out.detail = std::string(cr3bp::ToString(run.status)) + ": " + run.detail;
    return out;
  }
  const BoundaryPoint end = problem.Target(tf, eps);
  StateCostate target = StateCostate::Zero();
  target.head<6>() = end.x;
  out.residual = FuelRows(run.final_state - target);
  out.switches = static_cast<int>(run.switches.size());
  out.m_final = run.final_state[6];
  if (with_jacobian) {
    for (int i = 0; i < 7; ++i) {
      out.d_lambda.row(i) = run.stm.row(kFuelRows[i]).segment<7>(indirect::kLr);
    }
    StateCostate end_rate = StateCostate::Zero();
    end_rate.head<6>() = end.rate;
    out.d_tf = FuelRows(system.Derivative(tf, run.final_state) - end_rate);
    StateCostate end_per_eps = StateCostate::Zero();
    end_per_eps.head<6>() = end.per_eps;
    out.d_eps = FuelRows(run.d_eps + run.stm.leftCols<6>() * start.per_eps - end_per_eps);
  }
  out.ok = out.residual.allFinite();
  return out;
}

EphemerisFuelReintegration ReintegrateEphemerisFuel(const EphemerisProblem& problem,
                                                    const cr3bp::IntegratorOptions& options,
                                                    const indirect::Costate& lambda,
                                                    double tf,
                                                    double eps,
                                                    double smoothing) {
  EphemerisFuelReintegration out;
  const ephemeris::EphemerisFuelSystem system(problem.engine, problem.model, eps, smoothing);
  const ephemeris::EphemerisFuelPropagator propagator(system, options, problem.units.lu_km);
  const indirect::FuelPropagation run =
      propagator.Propagate(FuelStart(problem, lambda, eps), 0.0, tf, false, &out.samples);
  out.status = run.status;
  out.switches = run.switches;
  out.arrival = problem.Target(tf, eps).x;
  JudgeFuelEndPoint(run, out.arrival, &out);
  if (!run.ok()) out.pos_err = out.vel_err = std::numeric_limits<double>::infinity();
  return out;
}

indirect::Costate MappedCostate(const EphemerisProblem& problem, const indirect::Costate& synodic) {
  StateCostate y;
  y << problem.departure, 1.0, synodic;
  return problem.Circular().ToInertial(y, 0.0).tail<7>();
}

EphemerisFuelContinuation ContinueFuelToEphemeris(const EphemerisProblem& problem,
                                                  const FuelOptions& options,
                                                  const ArclengthOptions& arclength,
                                                  const indirect::Costate& synodic_lambda,
                                                  double tf,
                                                  double smoothing) {
  const auto start = std::chrono::steady_clock::now();
  EphemerisFuelContinuation out;
  const indirect::Costate image = MappedCostate(problem, synodic_lambda);
  // The unknowns are lambda / |lambda_image|, as the CR3BP's stages scale theirs, so that the
  // continuation's step norm weighs the costates and eps alike.
  const double scale = image.norm();
  ArclengthProblem curve;
  curve.unknowns = 7;
  curve.evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    const FuelEvaluation e = EvaluateEphemerisFuel(problem,
                                                   options.propagation,
                                                   indirect::Costate(scale * w.head<7>()),
                                                   tf,
                                                   w[7],
                                                   smoothing,
                                                   j != nullptr);
    if (!e.ok) return false;
    *f = e.residual;
    if (j != nullptr) {
      j->resize(7, 8);
      j->leftCols<7>() = e.d_lambda * scale;
      j->col(7) = e.d_eps;
    }
    return true;
  };
  Eigen::VectorXd w0(8);
  w0 << image / scale, 0.0;
  ArclengthOptions o = arclength;
  o.p_target = 1.0;
  o.p_min = -0.5;
  o.p_max = 1.5;
  out.curve = Continue(curve, w0, o);
  const Eigen::VectorXd& last = out.curve.path.empty() ? w0 : out.curve.path.back().w;
  indirect::Costate lambda = scale * last.head<7>();
  const double eps = out.curve.IsSolutionUsable() ? 1.0 : last[7];
  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(options.max_wall_s));
  NewtonOnFuel(
      [&](const indirect::Costate& l, bool with_jacobian) {
        return EvaluateEphemerisFuel(
            problem, options.newton_propagation, l, tf, eps, smoothing, with_jacobian);
      },
      options,
      &lambda,
      deadline,
      &out.newton);
  EphemerisFuelSolution& s = out.solution;
  s.lambda0 = lambda;
  s.tf = tf;
  s.eps = eps;
  s.smoothing = smoothing;
  s.reintegration =
      ReintegrateEphemerisFuel(problem, options.reintegration, lambda, tf, eps, smoothing);
  const EphemerisFuelReintegration& r = s.reintegration;
  s.m_p = 1.0 - r.m_final;
  s.converged = r.status == indirect::PropagationStatus::kReachedEnd &&
                r.pos_err <= options.position_tolerance &&
                r.vel_err <= options.velocity_tolerance &&
                std::abs(r.lm_tf) <= options.lm_tolerance;
  out.wall_s = Seconds(start);
  return out;
}

}  // namespace lt3b::shooting
