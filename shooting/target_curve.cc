#include "shooting/target_curve.h"

#include <utility>

namespace lt3b::shooting {

ArclengthProblem TargetCurve(const ShootingProblem& problem,
                             const cr3bp::IntegratorOptions& propagation,
                             std::function<cr3bp::Vector6(double)> target,
                             std::function<cr3bp::Vector6(double)> target_derivative) {
  constexpr int kP = kTargetCurveParameter;
  ArclengthProblem curve;
  curve.unknowns = kP;
  curve.evaluate = [problem,
                    propagation,
                    target = std::move(target),
                    target_derivative = std::move(target_derivative)](
                       const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    ShootingProblem p = problem;
    p.target = target(w[kP]);
    const ShootingCostFunction cost(p, propagation);
    const UnitCostate z = w.head<kUnitCostateSize>();
    const double tf = w[kUnitCostateSize];
    const double* parameters[2] = {z.data(), &tf};
    Residuals r;
    JacobianZ jz;
    JacobianTf jt;
    double* jacobians[2] = {jz.data(), jt.data()};
    if (!cost.Evaluate(parameters, r.data(), jacobian != nullptr ? jacobians : nullptr)) {
      return false;
    }
    *f = r;
    if (jacobian != nullptr) {
      jacobian->setZero(kResidualSize, kP + 1);
      jacobian->leftCols<kUnitCostateSize>() = jz;
      jacobian->col(kUnitCostateSize) = jt;
      jacobian->col(kP).head<6>() = -target_derivative(w[kP]);
    }
    return true;
  };
  return curve;
}

}  // namespace lt3b::shooting
