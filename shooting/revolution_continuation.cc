#include "shooting/revolution_continuation.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "cr3bp/format.h"

namespace lt3b::shooting {

std::string RevolutionContinuationSummary::BriefReport() const {
  return Format("N_rev %d -> %d: curve %s", from_n_rev, from_n_rev + direction,
                curve.BriefReport().c_str()) +
         (curve.IsSolutionUsable() ? "; final solve " + final_solve.BriefReport() : "");
}

cr3bp::Vector6 RotatedAboutEarth(const cr3bp::Vector6& target, double mu, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  const double x = target[0] + mu, y = target[1];
  cr3bp::Vector6 out = target;
  out[0] = -mu + c * x - s * y;
  out[1] = s * x + c * y;
  out[3] = c * target[3] - s * target[4];
  out[4] = s * target[3] + c * target[4];
  return out;
}

IndirectSolution SolveByRevolutionContinuation(
    const ShootingProblem& problem,
    const ShootingSolver::Options& options,
    const RevolutionContinuationOptions& continuation,
    const indirect::Costate& lambda,
    double tf,
    int from_n_rev,
    int direction,
    RevolutionContinuationSummary* summary,
    const std::function<void(const ArclengthPoint&)>& progress) {
  *summary = RevolutionContinuationSummary{};
  summary->from_n_rev = from_n_rev;
  summary->direction = direction;
  const double turn = 2.0 * std::numbers::pi * direction;
  constexpr int kN = kUnitCostateSize + 1;  // z, tf
  ArclengthProblem curve;
  curve.unknowns = kN;
  curve.evaluate = [&](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    ShootingProblem p = problem;
    p.target = RotatedAboutEarth(problem.target, problem.mu, turn * w[kN]);
    const ShootingCostFunction cost(p, options.propagation);
    const UnitCostate z = w.head<kUnitCostateSize>();
    const double tf_w = w[kUnitCostateSize];
    const double* parameters[2] = {z.data(), &tf_w};
    Residuals r;
    JacobianZ jz;
    JacobianTf jt;
    double* jacobians[2] = {jz.data(), jt.data()};
    if (!cost.Evaluate(parameters, r.data(), jacobian != nullptr ? jacobians : nullptr)) {
      return false;
    }
    *f = r;
    if (jacobian != nullptr) {
      jacobian->setZero(kResidualSize, kN + 1);
      jacobian->leftCols<kUnitCostateSize>() = jz;
      jacobian->col(kUnitCostateSize) = jt;
      // r(tf) - target(p): the target's own derivative enters with a minus sign.
      const cr3bp::Vector6& t = p.target;
      jacobian->col(kN).head<6>() << t[1] * turn, -(t[0] + problem.mu) * turn, 0.0,
          t[4] * turn, -t[3] * turn, 0.0;
    }
    return true;
  };
  Eigen::VectorXd start(kN + 1);
  start << ToUnitForm(lambda), tf, 0.0;
  ArclengthOptions arclength = continuation.arclength;
  arclength.p_target = 1.0;
  arclength.direction = 1.0;
  arclength.p_min = std::min(arclength.p_min, -1.0);
  summary->curve = Continue(curve, start, arclength, progress);
  if (!summary->curve.IsSolutionUsable()) return {};
  const Eigen::VectorXd& end = summary->curve.path.back().w;
  const UnitCostate z = end.head<kUnitCostateSize>();
  IndirectSolution solution =
      ShootingSolver(problem, options).Solve(z, end[kUnitCostateSize], &summary->final_solve);
  solution = SolveTighter(
      problem, options, continuation.tightening, std::move(solution), &summary->final_solve);
  summary->converged = solution.converged;
  return solution;
}

}  // namespace lt3b::shooting
