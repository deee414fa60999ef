#include "shooting/fuel_shooting.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "cr3bp/events.h"
#include "cr3bp/format.h"
#include "cr3bp/state.h"

namespace lt3b::shooting {

namespace {

using indirect::Costate;
using indirect::FuelPropagation;
using indirect::FuelPropagator;
using indirect::FuelSystem;
using indirect::StateCostate;
using Clock = std::chrono::steady_clock;

constexpr int kRows[7] = {0, 1, 2, 3, 4, 5, indirect::kLm};

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

FuelVector Rows(const StateCostate& v) {
  FuelVector out;
  for (int i = 0; i < 7; ++i) out[i] = v[kRows[i]];
  return out;
}

StateCostate Start(const ShootingProblem& problem, const Costate& lambda) {
  StateCostate y0;
  y0 << problem.initial, 1.0, lambda;
  return y0;
}

}  // namespace

FuelEvaluation EvaluateFuel(const ShootingProblem& problem,
                            const cr3bp::IntegratorOptions& propagation,
                            const Costate& lambda,
                            double tf,
                            double eps,
                            bool with_jacobian) {
  FuelEvaluation out;
  if (!(tf > 0.0) || !lambda.allFinite() || !(eps >= 0.0) || lambda.segment<3>(3).norm() == 0.0) {
    out.detail = "tf <= 0, eps < 0, a non-finite costate or lv(0) = 0";
    return out;
  }
  const FuelSystem system(problem.engine, problem.mu, eps);
  const FuelPropagator propagator(system, propagation, problem.lu_km);
  const FuelPropagation run = propagator.Propagate(Start(problem, lambda), 0.0, tf, with_jacobian);
  if (!run.ok()) {
    out.detail = std::string(cr3bp::ToString(run.status)) + ": " + run.detail;
    return out;
  }
  StateCostate target = StateCostate::Zero();
  target.head<6>() = problem.target;
  out.residual = Rows(run.final_state - target);
  out.residual[6] = run.final_state[indirect::kLm];
  out.switches = static_cast<int>(run.switches.size());
  out.m_final = run.final_state[6];
  if (with_jacobian) {
    for (int i = 0; i < 7; ++i) {
      out.d_lambda.row(i) = run.stm.row(kRows[i]).segment<7>(indirect::kLr);
    }
    out.d_tf = Rows(system.Derivative(run.final_state));
    out.d_eps = Rows(run.d_eps);
  }
  out.ok = out.residual.allFinite();
  return out;
}

FuelReintegration ReintegrateFuel(const ShootingProblem& problem,
                                  const cr3bp::IntegratorOptions& propagation,
                                  const Costate& lambda,
                                  double tf,
                                  double eps) {
  FuelReintegration out;
  const FuelSystem system(problem.engine, problem.mu, eps);
  const FuelPropagator propagator(system, propagation, problem.lu_km);
  const std::vector<cr3bp::Event> events = {
      cr3bp::ApsisEvent(cr3bp::Primary::kEarth, cr3bp::Apsis::kPeriapsis, problem.mu),
      cr3bp::ApsisEvent(cr3bp::Primary::kMoon, cr3bp::Apsis::kPeriapsis, problem.mu)};
  const StateCostate y0 = Start(problem, lambda);
  const FuelPropagation run =
      propagator.Propagate(y0, 0.0, tf, false, &out.samples, std::span<const cr3bp::Event>(events));
  out.status = run.status;
  out.switches = run.switches;
  double earth_lu = std::numeric_limits<double>::infinity();
  double moon_lu = earth_lu;
  auto note = [&](const StateCostate& y, int which) {
    const cr3bp::Vector3 r = y.head<3>();
    if (which != 1) earth_lu = std::min(earth_lu, cr3bp::EarthDistance(r, problem.mu));
    if (which != 0) moon_lu = std::min(moon_lu, cr3bp::MoonDistance(r, problem.mu));
  };
  note(y0, -1);
  note(run.final_state, -1);
  for (const auto& [which, y] : run.recorded) note(y, which);
  out.min_altitude = {earth_lu * problem.lu_km - cr3bp::kEarthRadiusKm,
                      moon_lu * problem.lu_km - cr3bp::kMoonRadiusKm};
  JudgeFuelEndPoint(run, problem.target, &out);
  const double h0 = system.Hamiltonian(y0);
  cr3bp::Trajectory path;
  for (const indirect::FuelSample& s : out.samples) {
    out.h_drift = std::max(out.h_drift, std::abs(system.Hamiltonian(s.y) - h0));
    path.samples.push_back(
        {s.t, s.y.head<6>(), s.y[6], s.u * indirect::MinTimeSystem::ThrustDirection(s.y)});
  }
  if (!path.empty()) {
    out.n_rev = static_cast<int>(
        std::lround(UnwrappedFinalAngle(path, problem.mu) / (2.0 * std::numbers::pi)));
  }
  return out;
}

bool FuelOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string message) {
    if (error != nullptr) *error = std::move(message);
    return false;
  };
  if (!propagation.IsValid(error) || !newton_propagation.IsValid(error) ||
      !reintegration.IsValid(error)) {
    return false;
  }
  if (!(position_tolerance > 0.0) || !(velocity_tolerance > 0.0) || !(lm_tolerance > 0.0)) {
    return fail("FuelOptions: the tolerances must be > 0");
  }
  if (!(start_scale > 1.0)) {
    return fail(Format("FuelOptions::start_scale must be > 1, got %g", start_scale));
  }
  if (scale_points < 1) {
    return fail(Format("FuelOptions::scale_points must be >= 1, got %d", scale_points));
  }
  if (!(eps_min > 0.0 && eps_min < 1.0)) {
    return fail(Format("FuelOptions::eps_min must be in (0, 1), got %g", eps_min));
  }
  if (max_newton_iterations < 0) {
    return fail("FuelOptions::max_newton_iterations must be >= 0");
  }
  if (!(newton_tolerance > 0.0)) return fail("FuelOptions::newton_tolerance must be > 0");
  if (!(max_wall_s > 0.0)) {
    return fail(Format("FuelOptions::max_wall_s must be > 0, got %g", max_wall_s));
  }
  return arclength.IsValid(error);
}

std::string_view ToString(FuelTermination termination) {
  switch (termination) {
    case FuelTermination::kConverged:
      return "converged";
    case FuelTermination::kNotConverged:
      return "not converged";
    case FuelTermination::kInvalidInput:
      return "invalid input";
    case FuelTermination::kNotRun:
      return "not run";
  }
  return "unknown";
}

std::string FuelStep::ToText() const {
  const std::string where =
      stage == "bang-bang" ? Format("iteration %d", index) : Format("point %d", index);
  const std::string scale_text = stage == "scale" ? Format("k/k* %.6f, ", scale) : "";
  const std::string work = stage == "bang-bang" ? Format("step 2^-%d", line_search_halvings)
                                                : Format("%d corrector iteration%s",
                                                         corrector_iterations,
                                                         corrector_iterations == 1 ? "" : "s");
  return Format("fuel %s %s: %stf %.8f TU, eps %.4g, m_p %.6f, |F| %.1e, %s, %.1f s",
                stage.c_str(),
                where.c_str(),
                scale_text.c_str(),
                tf,
                eps,
                m_p,
                residual,
                work.c_str(),
                wall_s);
}

std::string FuelSummary::BriefReport() const {
  return Format("Fuel homotopy: %s (%s); last tf %.8f, eps %.3g; %.2f s",
                std::string(ToString(termination)).c_str(),
                message.c_str(),
                last_tf,
                last_eps,
                wall_s);
}

std::string FuelSummary::FullReport() const {
  std::string out = BriefReport();
  for (const FuelStage& s : stages) {
    out += Format("\n  %-9s %-28s %3d points, %4d evaluations, %.2f s",
                  s.name.c_str(),
                  s.termination.c_str(),
                  s.points,
                  s.evaluations,
                  s.wall_s);
  }
  return out;
}

bool NewtonOnFuel(const FuelResidualFunction& evaluate,
                  const FuelOptions& options,
                  Costate* lambda,
                  Clock::time_point deadline,
                  FuelStage* stage,
                  const FuelNewtonObserver& accepted) {
  const auto start = Clock::now();
  *stage = FuelStage();
  stage->name = "bang-bang";
  bool ok = false;
  FuelEvaluation e = evaluate(*lambda, true);
  ++stage->evaluations;
  if (!e.ok) {
    stage->termination = "does not propagate";
  } else {
    for (int it = 0;; ++it) {
      const double norm = e.residual.norm();
      if (norm <= options.newton_tolerance) {
        ok = true;
        stage->termination = Format("|F| %.1e", norm);
        break;
      }
      if (it >= options.max_newton_iterations || Clock::now() > deadline) {
        stage->termination = Format("stalled at |F| %.1e", norm);
        break;
      }
      const Costate step = e.d_lambda.fullPivLu().solve(-e.residual);
      double alpha = 1.0;
      bool improved = false;
      for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
        FuelEvaluation trial = evaluate(*lambda + alpha * step, true);
        ++stage->evaluations;
        if (trial.ok && trial.residual.norm() < norm) {
          *lambda += alpha * step;
          e = std::move(trial);
          improved = true;
          if (accepted) accepted(it + 1, ls, e);
          break;
        }
      }
      stage->points = it + 1;
      if (!improved) {
        stage->termination = Format("line search failed at |F| %.1e", norm);
        break;
      }
    }
  }
  stage->wall_s = Seconds(start);
  return ok;
}

double MinimumTimeScale(const ShootingProblem& problem,
                        const cr3bp::IntegratorOptions& propagation,
                        const Costate& lambda,
                        double tf_min) {
  // With the cost multiplier 0, S = -c |lv| / m - lm < 0 throughout (lm >= 0 on a min-time
  // extremal): the bang-bang flow is the min-time flow, and its samples carry the costates.
  const FuelSystem system(problem.engine, problem.mu, 0.0, 0.0);
  const FuelPropagator propagator(system, propagation, problem.lu_km);
  std::vector<indirect::FuelSample> samples;
  const FuelPropagation run =
      propagator.Propagate(Start(problem, lambda), 0.0, tf_min, false, &samples);
  if (!run.ok() || !run.switches.empty()) return std::numeric_limits<double>::quiet_NaN();
  double q_min = std::numeric_limits<double>::infinity();
  for (const indirect::FuelSample& s : samples) {
    q_min = std::min(
        q_min,
        problem.engine.c * s.y.segment<3>(indirect::kLv).norm() / s.y[6] + s.y[indirect::kLm]);
  }
  return q_min > 0.0 ? 2.0 / q_min : std::numeric_limits<double>::quiet_NaN();
}

namespace {

struct StageResult {
  bool ok = false;
  Eigen::VectorXd w;
};

// A continuation stage's curve, and what its points are in the homotopy's terms for
// FuelOptions::progress: step sets a step's scale, tf and eps from w, and last is the curve's last
// evaluation, which at an accepted point is that point's (the corrector returns the point it has
// just evaluated and found within tolerance).
struct StageCurve {
  ArclengthProblem problem;
  std::function<void(const Eigen::VectorXd& w, FuelStep* step)> step;
  FuelEvaluation last;
};

// Continue's progress for options.progress (none without it): each accepted point as a FuelStep.
std::function<void(const ArclengthPoint&)> StepReporter(const std::string& name,
                                                        const StageCurve& curve,
                                                        const FuelOptions& options) {
  if (!options.progress) return {};
  return [&name, &curve, &options, index = 0, start = Clock::now()](
             const ArclengthPoint& point) mutable {
    FuelStep step;
    step.stage = name;
    step.index = index++;
    curve.step(point.w, &step);
    step.residual = curve.last.residual.norm();
    step.m_p = 1.0 - curve.last.m_final;
    step.corrector_iterations = point.corrector_iterations;
    step.wall_s = Seconds(start);
    options.progress(step);
  };
}

// Runs one continuation stage and records it.
StageResult RunStage(const std::string& name,
                     const StageCurve& curve,
                     const Eigen::VectorXd& start,
                     ArclengthOptions o,
                     bool accept_max_points,
                     Clock::time_point deadline,
                     const FuelOptions& options,
                     FuelSummary* summary) {
  o.max_wall_s = std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
  const ArclengthSummary s = Continue(curve.problem, start, o, StepReporter(name, curve, options));
  FuelStage stage;
  stage.name = name;
  stage.termination = std::string(ToString(s.termination));
  stage.points = static_cast<int>(s.path.size());
  stage.evaluations = s.evaluations;
  stage.wall_s = s.wall_s;
  summary->stages.push_back(stage);
  StageResult out;
  if (!s.path.empty()) out.w = s.path.back().w;
  out.ok = s.IsSolutionUsable() ||
           (accept_max_points && s.termination == ArclengthTermination::kMaxPoints);
  if (!out.ok && !s.path.empty() && s.path.size() > 1) out.w = s.path.back().w;
  return out;
}

// The residual and Jacobian of stages B and C, whose unknowns are w = [lambda / scale, p]: F and
// [dF/dlambda scale | dF/dp].
bool CostateAndParameterResidual(const FuelEvaluation& e,
                                 double scale,
                                 const FuelVector& d_p,
                                 Eigen::VectorXd* f,
                                 Eigen::MatrixXd* j) {
  if (!e.ok) return false;
  *f = e.residual;
  if (j != nullptr) {
    j->resize(7, 8);
    j->leftCols<7>() = e.d_lambda * scale;
    j->col(7) = d_p;
  }
  return true;
}

// Stage B: lambda / s and tf, at eps from lambda at tf0 to tf1.
StageResult ContinueOnTf(const ShootingProblem& problem,
                         const FuelOptions& options,
                         const Costate& lambda,
                         double tf0,
                         double tf1,
                         double eps,
                         double scale,
                         Clock::time_point deadline,
                         FuelSummary* summary) {
  StageCurve curve;
  ArclengthProblem& p = curve.problem;
  p.unknowns = 7;
  p.evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    const Costate l = scale * w.head<7>();
    const FuelEvaluation& e = curve.last =
        EvaluateFuel(problem, options.propagation, l, w[7], eps, j != nullptr);
    return CostateAndParameterResidual(e, scale, e.d_tf, f, j);
  };
  curve.step = [eps](const Eigen::VectorXd& w, FuelStep* step) {
    step->tf = w[7];
    step->eps = eps;
  };
  Eigen::VectorXd start(8);
  start << lambda / scale, tf0;
  ArclengthOptions o = options.arclength;
  o.direction = tf1 >= tf0 ? 1.0 : -1.0;
  o.p_target = tf1;
  o.p_min = 0.5 * std::min(tf0, tf1);
  o.p_max = 2.0 * std::max(tf0, tf1);
  return RunStage("tf", curve, start, o, false, deadline, options, summary);
}

// Stage C: lambda / s and p = log10(eps) at tf, from eps = 1 to eps_min.
StageResult ContinueOnEps(const ShootingProblem& problem,
                          const FuelOptions& options,
                          const Costate& lambda,
                          double tf,
                          double scale,
                          double eps_from,
                          double eps_to,
                          Clock::time_point deadline,
                          FuelSummary* summary) {
  StageCurve curve;
  ArclengthProblem& p = curve.problem;
  p.unknowns = 7;
  p.evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    const Costate l = scale * w.head<7>();
    const double eps = std::pow(10.0, w[7]);
    const FuelEvaluation& e = curve.last =
        EvaluateFuel(problem, options.propagation, l, tf, eps, j != nullptr);
    return CostateAndParameterResidual(e, scale, e.d_eps * eps * std::numbers::ln10, f, j);
  };
  curve.step = [tf](const Eigen::VectorXd& w, FuelStep* step) {
    step->tf = tf;
    step->eps = std::pow(10.0, w[7]);
  };
  Eigen::VectorXd start(8);
  start << lambda / scale, std::log10(eps_from);
  ArclengthOptions o = options.arclength;
  o.direction = -1.0;
  o.p_target = std::log10(eps_to);
  o.p_min = o.p_target - 1.0;
  o.p_max = 0.5;
  return RunStage("eps", curve, start, o, false, deadline, options, summary);
}

// Stage A, down the costate ray from k = start_scale k* at tf_min, in the coordinates lambda =
// s (p lhat + Q a), p = k / k*, with lhat the min-time costate's direction and Q an orthonormal
// basis of its complement; unknowns [a, tf]. The last point's costate goes to *lambda.
StageResult ContinueDownTheRay(const ShootingProblem& problem,
                               const FuelOptions& options,
                               const Costate& lambda_min_time,
                               double s,
                               double tf_min,
                               Clock::time_point deadline,
                               FuelSummary* summary,
                               Costate* lambda) {
  const Costate lhat = lambda_min_time.normalized();
  const Eigen::Matrix<double, 7, 7> full =
      Eigen::HouseholderQR<Eigen::Matrix<double, 7, 1>>(lhat).householderQ() *
      Eigen::Matrix<double, 7, 7>::Identity();
  const Eigen::Matrix<double, 7, 6> q = full.rightCols<6>();
  StageCurve a;
  a.problem.unknowns = 7;
  a.problem.evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    const Costate l = s * (w[7] * lhat + q * w.head<6>());
    const FuelEvaluation& e = a.last =
        EvaluateFuel(problem, options.propagation, l, w[6], 1.0, j != nullptr);
    if (!e.ok) return false;
    *f = e.residual;
    if (j != nullptr) {
      j->resize(7, 8);
      j->leftCols<6>() = e.d_lambda * s * q;
      j->col(6) = e.d_tf;
      j->col(7) = e.d_lambda * s * lhat;
    }
    return true;
  };
  a.step = [](const Eigen::VectorXd& w, FuelStep* step) {
    step->scale = w[7];
    step->tf = w[6];
    step->eps = 1.0;
  };
  Eigen::VectorXd wa(8);
  wa << Eigen::VectorXd::Zero(6), tf_min, options.start_scale;
  ArclengthOptions oa = options.arclength;
  oa.direction = -1.0;
  oa.p_target = 0.0;
  oa.p_min = 0.01;
  oa.p_max = 2.0 * options.start_scale;
  oa.max_points = options.scale_points + 1;
  const StageResult ra = RunStage("scale", a, wa, oa, true, deadline, options, summary);
  if (ra.w.size() == 8) *lambda = s * (ra.w[7] * lhat + q * ra.w.head<6>());
  return ra;
}

// The wall-clock guard of a solve that started at start.
Clock::time_point DeadlineAfter(Clock::time_point start, double max_wall_s) {
  return start +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_wall_s));
}

// The end of a homotopy whose continuation on tf at eps stalled: the last tf it reached.
void StalledOnTf(const StageResult& rb, double eps, Clock::time_point start, FuelSummary* summary) {
  if (rb.w.size() == 8) summary->last_tf = rb.w[7];
  summary->last_eps = eps;
  summary->termination = FuelTermination::kNotConverged;
  summary->message = Format("the continuation on tf at eps = %g stalled", eps);
  summary->wall_s = Seconds(start);
}

FuelSolution Finish(const ShootingProblem& problem,
                    const FuelOptions& options,
                    const Costate& lambda,
                    double tf,
                    double eps,
                    FuelSolution out) {
  out.lambda0 = lambda;
  out.tf = tf;
  out.eps = eps;
  out.reintegration = ReintegrateFuel(problem, options.reintegration, lambda, tf, eps);
  const FuelReintegration& r = out.reintegration;
  out.converged = eps == 0.0 && r.status == indirect::PropagationStatus::kReachedEnd &&
                  r.pos_err <= options.position_tolerance &&
                  r.vel_err <= options.velocity_tolerance &&
                  std::abs(r.lm_tf) <= options.lm_tolerance;
  return out;
}

// Newton on F(lambda, tf, 0) of the CR3BP (stage D).
bool BangBangNewton(const ShootingProblem& problem,
                    const FuelOptions& options,
                    Costate* lambda,
                    double tf,
                    Clock::time_point deadline,
                    FuelSummary* summary) {
  FuelStage stage;
  FuelNewtonObserver accepted;
  if (options.progress) {
    accepted = [&options, tf, start = Clock::now()](
                   int iteration, int halvings, const FuelEvaluation& e) {
      FuelStep step;
      step.stage = "bang-bang";
      step.index = iteration;
      step.tf = tf;
      step.residual = e.residual.norm();
      step.m_p = 1.0 - e.m_final;
      step.line_search_halvings = halvings;
      step.wall_s = Seconds(start);
      options.progress(step);
    };
  }
  const bool ok = NewtonOnFuel(
      [&](const Costate& l, bool with_jacobian) {
        return EvaluateFuel(problem, options.newton_propagation, l, tf, 0.0, with_jacobian);
      },
      options,
      lambda,
      deadline,
      &stage,
      accepted);
  summary->stages.push_back(stage);
  return ok;
}

// C then D at tf from lambda, a solution at eps_from.
FuelSolution EpsThenBangBang(const ShootingProblem& problem,
                             const FuelOptions& options,
                             const Costate& lambda_from,
                             double eps_from,
                             double tf,
                             double scale,
                             Clock::time_point deadline,
                             FuelSolution out,
                             FuelSummary* summary) {
  summary->last_tf = tf;
  summary->last_eps = eps_from;
  // eps down a decade at a time from 1e-2 to eps_min, with a bang-bang Newton tried at each
  // checkpoint (and from wherever a stalled continuation ended, once eps < 0.05): near eps = 0
  // the continuation's steps shrink as the throttle's ramps sharpen (at 1.4 tf_min on N_rev 5:
  // 426 points from 1 to 2e-3 in 300 s), while Newton from eps = 1e-2 often lands already. A start
  // at or below 1e-2 is itself the first checkpoint.
  std::vector<double> checkpoints;
  if (eps_from <= 1e-2) checkpoints.push_back(eps_from);
  for (double e = 1e-2; e > options.eps_min * (1.0 + 1e-12); e *= 0.1) {
    if (e < eps_from * (1.0 - 1e-12)) checkpoints.push_back(e);
  }
  if (options.eps_min < eps_from * (1.0 - 1e-12)) checkpoints.push_back(options.eps_min);
  Costate lambda = lambda_from;
  double eps = eps_from;
  bool newton = false;
  for (double target : checkpoints) {
    bool continued = true;
    if (target < eps) {
      const StageResult c =
          ContinueOnEps(problem, options, lambda, tf, scale, eps, target, deadline, summary);
      if (c.w.size() == 8) {
        lambda = scale * c.w.head<7>();
        eps = std::pow(10.0, c.w[7]);
      }
      continued = c.ok;
    }
    summary->last_eps = eps;
    if (!continued && !(eps < 0.05)) break;
    Costate trial = lambda;
    newton = BangBangNewton(problem, options, &trial, tf, deadline, summary);
    // The re-integration judges, not Newton's own |F| <= newton_tolerance: at 1.4 tf_min on
    // N_rev 5 the line search stopped at |F| 2.1e-10, an end point the check accepts.
    FuelSolution checked = Finish(problem, options, trial, tf, 0.0, out);
    if (checked.converged) {
      checked.lambda_smoothed = lambda;
      checked.eps_smoothed = eps;
      summary->last_eps = 0.0;
      summary->termination = FuelTermination::kConverged;
      summary->message = Format("%zu switches", checked.reintegration.switches.size());
      return checked;
    }
    if (!continued || Clock::now() > deadline) break;
  }
  summary->termination = FuelTermination::kNotConverged;
  summary->message = newton ? "the bang-bang re-integration misses the target"
                            : "the continuation on eps or the bang-bang Newton stalled";
  return Finish(problem, options, lambda, tf, eps, out);
}

bool CheckInput(const FuelOptions& options, double tf, double tf_min, FuelSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) {
    summary->termination = FuelTermination::kInvalidInput;
    summary->message = error;
    return false;
  }
  if (!std::isfinite(tf) || !std::isfinite(tf_min) || !(tf_min > 0.0) || tf < tf_min) {
    summary->termination = FuelTermination::kInvalidInput;
    summary->message =
        Format("tf must be finite and >= the family's minimum time %.8g, got %.8g", tf_min, tf);
    return false;
  }
  return true;
}

}  // namespace

FuelSolution SolveFuelFromMinimumTime(const ShootingProblem& problem,
                                      const Costate& lambda_min_time,
                                      double tf_min,
                                      double tf,
                                      const FuelOptions& options,
                                      FuelSummary* summary) {
  const auto start = Clock::now();
  const Clock::time_point deadline = DeadlineAfter(start, options.max_wall_s);
  *summary = FuelSummary();
  FuelSolution out;
  out.family_tf_min = tf_min;
  out.tf = tf;
  if (!CheckInput(options, tf, tf_min, summary) || !lambda_min_time.allFinite()) {
    if (summary->termination != FuelTermination::kInvalidInput) {
      summary->termination = FuelTermination::kInvalidInput;
      summary->message = "the minimum-time costates are not finite";
    }
    return out;
  }
  const double k_star = MinimumTimeScale(problem, options.propagation, lambda_min_time, tf_min);
  if (!std::isfinite(k_star)) {
    summary->termination = FuelTermination::kInvalidInput;
    summary->message = "the minimum-time extremal does not propagate with u = 1 (not an extremal?)";
    return out;
  }
  const double s = k_star * lambda_min_time.norm();
  summary->last_tf = tf_min;
  summary->last_eps = 1.0;

  const Costate on_ray = options.start_scale * k_star * lambda_min_time;
  if (tf == tf_min) {
    // The min-time extremal itself: u = 1 throughout, no switch.
    out = Finish(problem, options, on_ray, tf, 0.0, out);
    out.lambda_smoothed = on_ray;
    out.eps_smoothed = 1.0;
    summary->termination =
        out.converged ? FuelTermination::kConverged : FuelTermination::kNotConverged;
    summary->message = "tf = tf_min: the minimum-time extremal (u = 1 throughout)";
    summary->last_eps = 0.0;
    summary->wall_s = Seconds(start);
    return out;
  }

  Costate la = Costate::Zero();
  const StageResult ra =
      ContinueDownTheRay(problem, options, lambda_min_time, s, tf_min, deadline, summary, &la);
  if (!ra.ok || ra.w.size() != 8 || !(ra.w[6] > tf_min)) {
    summary->termination = FuelTermination::kNotConverged;
    summary->message = "the continuation down the costate scale did not leave tf_min";
    summary->wall_s = Seconds(start);
    return out;
  }
  summary->last_tf = ra.w[6];
  const StageResult rb = ContinueOnTf(problem, options, la, ra.w[6], tf, 1.0, s, deadline, summary);
  if (!rb.ok) {
    StalledOnTf(rb, 1.0, start, summary);
    out.tf = summary->last_tf;
    if (rb.w.size() == 8) {
      out = Finish(problem, options, Costate(s * rb.w.head<7>()), rb.w[7], 1.0, out);
    }
    return out;
  }
  out = EpsThenBangBang(
      problem, options, Costate(s * rb.w.head<7>()), 1.0, tf, s, deadline, out, summary);
  summary->wall_s = Seconds(start);
  return out;
}

FuelSolution SolveFuelFromFuel(const ShootingProblem& problem,
                               const FuelSolution& previous,
                               double tf,
                               const FuelOptions& options,
                               FuelSummary* summary) {
  const auto start = Clock::now();
  const Clock::time_point deadline = DeadlineAfter(start, options.max_wall_s);
  *summary = FuelSummary();
  FuelSolution out;
  out.family_tf_min = previous.family_tf_min;
  out.tf = tf;
  if (!CheckInput(options, tf, previous.family_tf_min, summary)) return out;
  const double s = previous.lambda_smoothed.norm();
  const double eps = previous.eps_smoothed;
  summary->last_tf = previous.tf;
  const StageResult rb = ContinueOnTf(
      problem, options, previous.lambda_smoothed, previous.tf, tf, eps, s, deadline, summary);
  if (!rb.ok) {
    StalledOnTf(rb, eps, start, summary);
    return out;
  }
  out = EpsThenBangBang(
      problem, options, Costate(s * rb.w.head<7>()), eps, tf, s, deadline, out, summary);
  summary->wall_s = Seconds(start);
  return out;
}

std::vector<FuelSweepPoint> SweepFuel(const ShootingProblem& problem,
                                      const Costate& lambda_min_time,
                                      double tf_min,
                                      int family_n_rev,
                                      const std::vector<double>& tfs,
                                      const FuelOptions& options,
                                      const std::function<void(const FuelSweepPoint&)>& progress) {
  std::vector<FuelSweepPoint> points;
  for (const double tf : tfs) {
    FuelSweepPoint point;
    point.solution =
        points.empty()
            ? SolveFuelFromMinimumTime(
                  problem, lambda_min_time, tf_min, tf, options, &point.summary)
            : SolveFuelFromFuel(problem, points.back().solution, tf, options, &point.summary);
    point.other_family =
        point.solution.converged && point.solution.reintegration.n_rev != family_n_rev;
    points.push_back(point);
    if (progress) progress(points.back());
    if (!point.solution.converged || point.other_family) break;
  }
  return points;
}

FuelSolution SolveBangBang(const ShootingProblem& problem,
                           const Costate& lambda,
                           double tf,
                           const FuelOptions& options,
                           FuelSummary* summary) {
  const auto start = Clock::now();
  const Clock::time_point deadline = DeadlineAfter(start, options.max_wall_s);
  *summary = FuelSummary();
  Costate l = lambda;
  const bool newton = BangBangNewton(problem, options, &l, tf, deadline, summary);
  FuelSolution out = Finish(problem, options, l, tf, 0.0, FuelSolution());
  summary->termination =
      out.converged ? FuelTermination::kConverged : FuelTermination::kNotConverged;
  summary->message = newton ? "Newton converged" : "Newton stalled";
  summary->last_tf = tf;
  summary->last_eps = 0.0;
  summary->wall_s = Seconds(start);
  return out;
}

}  // namespace lt3b::shooting
