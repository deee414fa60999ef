#include "shooting/thrust_continuation.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "cr3bp/format.h"
#include "shooting/target_curve.h"

namespace lt3b::shooting {
namespace {

// Index of p = ln(T / T0) in w = [z, tf, p].
constexpr int kP = kTargetCurveParameter;
constexpr int kTf = kUnitCostateSize;

ArclengthProblem ThrustCurve(const ShootingProblem& problem,
                             const cr3bp::IntegratorOptions& propagation) {
  ArclengthProblem curve;
  curve.unknowns = kP;
  curve.evaluate = [problem, propagation](
                       const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    const ShootingCostFunction cost(WithThrustRatio(problem, std::exp(w[kP])), propagation);
    const UnitCostate z = w.head<kUnitCostateSize>();
    const double tf = w[kTf];
    const double* parameters[2] = {z.data(), &tf};
    Residuals r;
    JacobianZ jz;
    JacobianTf jt;
    Residuals dp;
    double* jacobians[2] = {jz.data(), jt.data()};
    const bool want = jacobian != nullptr;
    if (!cost.EvaluateWithThrustDerivative(
            parameters, r.data(), want ? jacobians : nullptr, want ? dp.data() : nullptr)) {
      return false;
    }
    *f = r;
    if (want) {
      jacobian->resize(kResidualSize, kP + 1);
      jacobian->leftCols<kUnitCostateSize>() = jz;
      jacobian->col(kTf) = jt;
      jacobian->col(kP) = dp;
    }
    return true;
  };
  return curve;
}

ThrustPathPoint ToPathPoint(const ArclengthPoint& point, double from_thrust_n) {
  ThrustPathPoint out;
  out.thrust_n = from_thrust_n * std::exp(point.w[kP]);
  out.tf = point.w[kTf];
  out.dtf_dthrust = point.tangent[kP] != 0.0 ? point.tangent[kTf] / point.tangent[kP] / out.thrust_n
                                             : std::numeric_limits<double>::infinity();
  out.corrector_iterations = point.corrector_iterations;
  out.turning = point.turning;
  return out;
}

// The fold between two points about a turning point of p, as arclength.h locates it.
ThrustContinuationSummary::Fold FoldBetween(const ArclengthPoint& before,
                                            const ArclengthPoint& after,
                                            double from_thrust_n) {
  const Eigen::VectorXd w = TurningPointBetween(before, after);
  return {from_thrust_n * std::exp(w[kP]), w[kTf], w[0]};
}

}  // namespace

bool ThrustContinuationOptions::IsValid(std::string* error) const {
  if (arclength.IsValid(error)) return true;
  *error = "ThrustContinuationOptions::arclength: " + *error;
  return false;
}

std::string_view ToString(ThrustContinuationTermination termination) {
  switch (termination) {
    case ThrustContinuationTermination::kNotRun:
      return "not run";
    case ThrustContinuationTermination::kConverged:
      return "converged";
    case ThrustContinuationTermination::kFold:
      return "fold";
    case ThrustContinuationTermination::kCurveStopped:
      return "curve stopped";
    case ThrustContinuationTermination::kNotConverged:
      return "not converged";
    case ThrustContinuationTermination::kInvalidOptions:
      return "invalid options";
  }
  return "unknown";
}

std::string ThrustContinuationSummary::BriefReport() const {
  std::string report = Format("thrust %.6g -> %.6g N: %s, %zu points",
                              from_thrust_n,
                              to_thrust_n,
                              std::string(ToString(termination)).c_str(),
                              path.size());
  if (!path.empty()) {
    report += Format(", last point %.6g N, tf %.8f TU", path.back().thrust_n, path.back().tf);
  }
  if (termination == ThrustContinuationTermination::kConverged ||
      termination == ThrustContinuationTermination::kNotConverged) {
    report += "; final solve " + final_solve.BriefReport();
  } else {
    report += "; " + message;
  }
  return report + Format(" (%.1f s)", wall_s);
}

std::string ThrustContinuationSummary::FullReport() const {
  std::string out =
      "Thrust continuation summary\n  " + BriefReport() + "\n  curve: " + curve.BriefReport();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const ThrustPathPoint& p = path[i];
    out += Format("\n  point %3zu  T %.9f N, tf %.9f TU, dtf/dT %.6e TU/N, %d iterations%s",
                  i,
                  p.thrust_n,
                  p.tf,
                  p.dtf_dthrust,
                  p.corrector_iterations,
                  p.turning ? ", past a fold" : "");
  }
  return out;
}

ShootingProblem WithThrustRatio(const ShootingProblem& problem, double ratio) {
  ShootingProblem p = problem;
  p.engine.tmax *= ratio;
  return p;
}

IndirectSolution SolveByThrustContinuation(
    const ShootingProblem& problem,
    const ShootingSolver::Options& options,
    const ThrustContinuationOptions& continuation,
    const indirect::Costate& lambda,
    double tf,
    double from_thrust_n,
    double to_thrust_n,
    ThrustContinuationSummary* summary,
    const std::function<void(const ThrustPathPoint&)>& progress) {
  const auto clock_start = std::chrono::steady_clock::now();
  *summary = ThrustContinuationSummary{};
  summary->from_thrust_n = from_thrust_n;
  summary->to_thrust_n = to_thrust_n;
  auto finish = [&](ThrustContinuationTermination termination, std::string message) {
    summary->termination = termination;
    summary->message = std::move(message);
    summary->wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  };
  std::string error;
  if (!continuation.IsValid(&error)) {
    finish(ThrustContinuationTermination::kInvalidOptions, error);
    return {};
  }
  if (!(from_thrust_n > 0.0) || !(to_thrust_n > 0.0) || !std::isfinite(from_thrust_n) ||
      !std::isfinite(to_thrust_n)) {
    finish(ThrustContinuationTermination::kInvalidOptions,
           Format("the thrusts must be positive and finite, got %g and %g N",
                  from_thrust_n,
                  to_thrust_n));
    return {};
  }
  ShootingProblem unbounded = problem.FixedPoint();
  unbounded.min_altitude_km.reset();
  const double p_target = std::log(to_thrust_n / from_thrust_n);
  Eigen::VectorXd start(kP + 1);
  start << ToUnitForm(lambda), tf, 0.0;
  ArclengthOptions arclength = continuation.arclength;
  arclength.p_target = p_target;
  arclength.direction = p_target < 0.0 ? -1.0 : 1.0;
  summary->curve = Continue(
      ThrustCurve(unbounded, options.propagation),
      start,
      arclength,
      [&](const ArclengthPoint& point) {
        summary->path.push_back(ToPathPoint(point, from_thrust_n));
        if (progress) progress(summary->path.back());
      },
      [&](const ArclengthPoint& point) {
        return point.w[kP] != p_target && (point.turning || point.w[0] <= 0.0);
      });
  const std::vector<ArclengthPoint>& curve = summary->curve.path;
  if (summary->curve.termination == ArclengthTermination::kStopped) {
    const ArclengthPoint& after = curve.back();
    const ArclengthPoint& before = curve[curve.size() - 2];
    // lambda0 changes sign where t_p does (dtf/dT ~ 1 / lambda0): a turning point either way.
    summary->fold = FoldBetween(before, after, from_thrust_n);
  }
  if (summary->fold) {
    const ThrustContinuationSummary::Fold& fold = *summary->fold;
    finish(ThrustContinuationTermination::kFold,
           Format("the family folds at %.6g N (tf %.6f TU) before %.6g N",
                  fold.thrust_n,
                  fold.tf,
                  to_thrust_n));
    return {};
  }
  if (!summary->curve.IsSolutionUsable()) {
    // A small multiplier says why steps fail: near-abnormal extremals, whose sensitivities grow
    // like 1 / lambda0.
    finish(ThrustContinuationTermination::kCurveStopped,
           Format("the curve stopped (lambda0 %.2e in unit form at its last point): %s",
                  curve.empty() ? 0.0 : curve.back().w[0],
                  summary->curve.BriefReport().c_str()));
    return {};
  }
  const Eigen::VectorXd& end = curve.back().w;
  const ShootingProblem at_target = WithThrustRatio(unbounded, to_thrust_n / from_thrust_n);
  const UnitCostate z = end.head<kUnitCostateSize>();
  IndirectSolution solution =
      ShootingSolver(at_target, options).Solve(z, end[kTf], &summary->final_solve);
  solution = SolveTighter(
      at_target, options, continuation.tightening, std::move(solution), &summary->final_solve);
  summary->n_rev = solution.converged ? solution.reintegration.n_rev : 0;
  finish(solution.converged ? ThrustContinuationTermination::kConverged
                            : ThrustContinuationTermination::kNotConverged,
         summary->final_solve.BriefReport());
  return solution;
}

}  // namespace lt3b::shooting
