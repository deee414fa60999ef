#include "indirect/costate_estimate.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <optional>

#include "cr3bp/dynamics.h"
#include "cr3bp/format.h"
#include "cr3bp/integrator.h"

namespace lt3b::indirect {

std::string_view ToString(EstimateStatus status) {
  switch (status) {
    case EstimateStatus::kNotRun:
      return "not run";
    case EstimateStatus::kSuccess:
      return "success";
    case EstimateStatus::kInvalidTrajectory:
      return "invalid trajectory";
    case EstimateStatus::kRankDeficient:
      return "rank-deficient fit";
    case EstimateStatus::kIllConditioned:
      return "ill-conditioned fit";
    case EstimateStatus::kNegativeScale:
      return "no positive costate scale";
    case EstimateStatus::kExtremalFailed:
      return "extremal propagation failed";
  }
  return "unknown";
}

bool EstimateOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "EstimateOptions::" + message;
    return false;
  };
  if (!(adjoint_tolerance > 0.0)) return fail("adjoint_tolerance must be > 0");
  if (!propagation.IsValid(error)) return fail("propagation: " + *error);
  if (!(thrust_norm_tolerance > 0.0)) return fail("thrust_norm_tolerance must be > 0");
  if (!(max_condition > 1.0)) return fail("max_condition must be > 1");
  if (!(min_eigenvalue_gap >= 0.0)) return fail("min_eigenvalue_gap must be >= 0");
  if (max_refinement_iterations < 1) return fail("max_refinement_iterations must be >= 1");
  if (!(min_refinement_gain >= 0.0 && min_refinement_gain < 1.0)) {
    return fail("min_refinement_gain must be in [0, 1)");
  }
  return true;
}

Eigen::Matrix<double, 8, 1> CostateGuess::UnitForm() const {
  Eigen::Matrix<double, 8, 1> unit;
  unit << 1.0, lambda0;
  return unit.normalized();
}

std::vector<double> TimeWeights(const cr3bp::Trajectory& trajectory) {
  const std::size_t n = trajectory.size();
  std::vector<double> w(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double half = 0.5 * (trajectory.samples[k + 1].t - trajectory.samples[k].t);
    w[k] += half;
    w[k + 1] += half;
  }
  return w;
}

AngleFit AngleStatistics(const cr3bp::Trajectory& trajectory,
                         const std::vector<double>& angle_deg) {
  AngleFit fit;
  const std::vector<double> w = TimeWeights(trajectory);
  double sum = 0.0;
  double total = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    sum += w[k] * angle_deg[k] * angle_deg[k];
    total += w[k];
    fit.max_deg = std::max(fit.max_deg, angle_deg[k]);
  }
  if (!(total > 0.0)) return fit;
  fit.rms_deg = std::sqrt(sum / total);
  std::vector<std::size_t> order(w.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(
      order.begin(), order.end(), [&](auto i, auto j) { return angle_deg[i] < angle_deg[j]; });
  double covered = 0.0;
  for (std::size_t k : order) {
    covered += w[k];
    fit.most_deg = angle_deg[k];
    if (covered >= kMostOfArc * total) break;
  }
  return fit;
}

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix36 = Eigen::Matrix<double, 3, 6>;
using AdjointArray = std::array<double, 36>;  // Phi, column-major

double AngleDeg(const cr3bp::Vector3& a, const cr3bp::Vector3& b) {
  // atan2 of |a x b| and a.b stays accurate near 0 and pi, where acos does not.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// Quintic Hermite interpolation of the position over one sample interval from position, velocity
// and acceleration at both ends: error O(h^6), at worst 6e-11 of the Earth distance between the
// steps of a 1e-13 RKF78 propagation from the perigee.
class PositionInterpolant {
 public:
  PositionInterpolant(const cr3bp::TrajectorySample& a,
                      const cr3bp::TrajectorySample& b,
                      const cr3bp::Engine& engine,
                      double mu)
      : t0_(a.t), h_(b.t - a.t) {
    const cr3bp::Vector3 acc0 = Acceleration(a, engine, mu);
    const cr3bp::Vector3 acc1 = Acceleration(b, engine, mu);
    p0_ = a.state.head<3>();
    p1_ = b.state.head<3>();
    d0_ = h_ * a.state.tail<3>();
    d1_ = h_ * b.state.tail<3>();
    s0_ = h_ * h_ * acc0;
    s1_ = h_ * h_ * acc1;
  }

  cr3bp::Vector3 Position(double t) const {
    const double u = (t - t0_) / h_;
    const double u2 = u * u;
    const double u3 = u2 * u;
    const double u4 = u3 * u;
    const double u5 = u4 * u;
    const double h5 = 10 * u3 - 15 * u4 + 6 * u5;
    return (1.0 - h5) * p0_ + h5 * p1_ + (u - 6 * u3 + 8 * u4 - 3 * u5) * d0_ +
           (-4 * u3 + 7 * u4 - 3 * u5) * d1_ + (0.5 * (u2 - 3 * u3 + 3 * u4 - u5)) * s0_ +
           (0.5 * (u3 - 2 * u4 + u5)) * s1_;
  }

 private:
  // v' of eq. 8 with the sample's own thrust vector (throttle times direction).
  static cr3bp::Vector3 Acceleration(const cr3bp::TrajectorySample& s,
                                     const cr3bp::Engine& engine,
                                     double mu) {
    State x;
    x << s.state, s.mass;
    State dx;
    cr3bp::SynodicDerivative(x.data(), s.thrust.data(), 1.0, engine, mu, dx.data());
    return dx.segment<3>(3);
  }

  double t0_;
  double h_;
  cr3bp::Vector3 p0_, p1_, d0_, d1_, s0_, s1_;
};

// d/dt Phi for p = [lr; lv] along a given path: lr' = -G lv, lv' = -lr - Hv^T lv (eqs. 17-18),
// linear in p because the path, not the costates, fixes G.
struct AdjointSystem {
  const PositionInterpolant* path;
  double mu;

  void operator()(const AdjointArray& y, AdjointArray& dy, double t) const {
    const cr3bp::Vector3 r = path->Position(t);
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> g;
    EffectiveGravityGradient(r.data(), mu, g.data());
    const Eigen::Map<const Matrix6> phi(y.data());
    Eigen::Map<Matrix6> dphi(dy.data());
    dphi.topRows<3>().noalias() = -g * phi.bottomRows<3>();
    dphi.row(3) = -phi.row(0) + 2.0 * phi.row(4);
    dphi.row(4) = -phi.row(1) - 2.0 * phi.row(3);
    dphi.row(5) = -phi.row(2);
  }
};

std::string Describe(const char* format, double a, double b = 0.0) { return Format(format, a, b); }

// The trajectory is usable input, or the reason it is not.
std::string ValidationError(const cr3bp::Trajectory& trajectory, const EstimateOptions& options) {
  if (trajectory.size() < 3) {
    return "the trajectory has " + std::to_string(trajectory.size()) +
           " samples, at least 3 needed";
  }
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const cr3bp::TrajectorySample& s = trajectory.samples[k];
    const std::string at = "sample " + std::to_string(k) + ": ";
    if (!s.state.allFinite() || !s.thrust.allFinite() || !std::isfinite(s.t) || !(s.mass > 0.0)) {
      return at + "non-finite time, state or thrust, or a mass that is not positive";
    }
    if (k > 0 && !(s.t > trajectory.samples[k - 1].t)) return at + "time is not increasing";
    if (!(std::abs(s.thrust.norm() - 1.0) <= options.thrust_norm_tolerance)) {
      return at + Describe("|thrust| = %.17g, but the minimum-time control is full thrust (u = 1)",
                           s.thrust.norm());
    }
  }
  return "";
}

// The lv rows B_k of the adjoint transition matrix at every sample: lv(t_k) = B_k [lr; lv](t0).
std::vector<Matrix36> AdjointAtSamples(const cr3bp::Trajectory& trajectory,
                                       const cr3bp::Engine& engine,
                                       double mu,
                                       double tolerance) {
  std::vector<Matrix36> b;
  b.reserve(trajectory.size());
  AdjointArray phi;
  Eigen::Map<Matrix6>(phi.data()).setIdentity();
  cr3bp::IntegratorOptions options = cr3bp::IntegratorOptions::WithTolerance(tolerance);
  for (std::size_t k = 0;; ++k) {
    b.push_back(Eigen::Map<const Matrix6>(phi.data()).bottomRows<3>());
    if (k + 1 == trajectory.size()) break;
    const cr3bp::TrajectorySample& from = trajectory.samples[k];
    const cr3bp::TrajectorySample& to = trajectory.samples[k + 1];
    const PositionInterpolant path(from, to, engine, mu);
    // One step of the source's own integrator spans the interval: a good first trial. The path
    // was checked when it was integrated: the adjoint has no position of its own to guard.
    options.initial_step = to.t - from.t;
    phi = cr3bp::Propagate(AdjointSystem{&path, mu}, cr3bp::Model{}, phi, from.t, to.t, options).y;
  }
  return b;
}

// lv at the sample times as a function of p = [lr; lv](t0), with its derivative when asked:
// calls visit(k, lv_k, dlv_k/dp or null) for every sample and returns false if it cannot.
using Vector6 = Eigen::Matrix<double, 6, 1>;
using LvVisitor = std::function<void(int k, const cr3bp::Vector3& lv, const Matrix36* jacobian)>;
using LvModel = std::function<bool(const Vector6& p, bool with_jacobian, const LvVisitor& visit)>;

// lv_k = B_k p along the given path.
LvModel PathModel(const std::vector<Matrix36>* b) {
  return [b](const Vector6& p, bool with_jacobian, const LvVisitor& visit) {
    for (std::size_t k = 0; k < b->size(); ++k) {
      visit(static_cast<int>(k), (*b)[k] * p, with_jacobian ? &(*b)[k] : nullptr);
    }
    return true;
  };
}

// lv_k of the extremal from (x0, p, lm = 0), dlv_k/dp from its STM. The mass costate and the
// scale of p do not steer, so lm(0) = 0 is as good as any.
StateCostate ExtremalStart(const cr3bp::Trajectory& trajectory, const Vector6& p) {
  StateCostate y0;
  y0 << trajectory.front().state, trajectory.front().mass, p, 0.0;
  return y0;
}
LvModel ExtremalModel(const MinTimePropagator* propagator,
                      const cr3bp::Trajectory* trajectory,
                      const std::vector<double>* times) {
  return [=](const Vector6& p, bool with_jacobian, const LvVisitor& visit) {
    const StopVisitor stop = [&](int k, const StateCostate& y, const Matrix14* stm) {
      if (stm == nullptr) return visit(k, y.segment<3>(kLv), nullptr);
      const Matrix36 jacobian = stm->block<3, 6>(kLv, kLr);
      visit(k, y.segment<3>(kLv), &jacobian);
    };
    const StateCostate y0 = ExtremalStart(*trajectory, p);
    const Propagation run =
        with_jacobian
            ? propagator->PropagateWithStm(y0, times->front(), times->back(), nullptr, *times, stop)
            : propagator->Propagate(y0, times->front(), times->back(), nullptr, *times, stop);
    return run.status == PropagationStatus::kReachedEnd;
  };
}

// The residuals sqrt(w_k) (alpha_k - a_k) of the thrust alpha = -lv/|lv| against the given one:
// unlike sin^2 they see the sign of lv and weigh every sample by its angle alone.
class ThrustResidual final : public ceres::CostFunction {
 public:
  ThrustResidual(LvModel model, const cr3bp::Trajectory* trajectory, const std::vector<double>* w)
      : model_(std::move(model)), trajectory_(trajectory), weights_(w) {
    set_num_residuals(3 * static_cast<int>(trajectory->size()));
    mutable_parameter_block_sizes()->push_back(6);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;  // null for the cost alone
    const LvVisitor visit = [&](int k, const cr3bp::Vector3& lv, const Matrix36* dlv) {
      const double sqrt_w = std::sqrt((*weights_)[k]);
      const cr3bp::Vector3 alpha = -lv.normalized();
      Eigen::Map<cr3bp::Vector3>(residuals + 3 * k) =
          sqrt_w * (alpha - trajectory_->samples[k].thrust);
      if (dlv == nullptr) return;
      // d alpha / d lv = -(I - alpha alpha^T) / |lv|.
      const Eigen::Matrix3d dalpha =
          -(Eigen::Matrix3d::Identity() - alpha * alpha.transpose()) / lv.norm();
      Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>>(jacobian + 18 * k) =
          sqrt_w * dalpha * *dlv;
    };
    return model_(Eigen::Map<const Vector6>(parameters[0]), jacobian != nullptr, visit);
  }

  // The squared norm of the residuals, or nullopt where the model fails.
  std::optional<double> Cost(const Vector6& p) const {
    Eigen::VectorXd r(num_residuals());
    const double* parameters[] = {p.data()};
    if (!Evaluate(parameters, r.data(), nullptr)) return std::nullopt;
    return r.squaredNorm();
  }

 private:
  LvModel model_;
  const cr3bp::Trajectory* trajectory_;
  const std::vector<double>* weights_;
};

struct Refinement {
  Vector6 p;
  double cost = 0.0;
  int iterations = 0;
  bool kept = false;
};

// Levenberg-Marquardt on the unit sphere from p (whose cost is given); the result is kept only
// where it lowers the cost by at least the relative gain.
Refinement Refine(ThrustResidual* residual,
                  const Vector6& p,
                  double cost,
                  const EstimateOptions& options) {
  Refinement out{p, cost};
  Vector6 refined = p;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(residual, nullptr, refined.data());
  problem.SetManifold(refined.data(), new ceres::SphereManifold<6>());
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_refinement_iterations;
  solver_options.logging_type = ceres::SILENT;
  // The thrust history of a 1 TU extremal pins its weakest costate direction ~1e4 times less
  // than its strongest, so the gradient there is tiny long before the fit is: stop on the cost
  // and the step instead.
  solver_options.gradient_tolerance = 0.0;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  const double refined_cost = 2.0 * summary.final_cost;  // Ceres' cost is half the squared norm
  if (summary.IsSolutionUsable() && refined_cost < (1.0 - options.min_refinement_gain) * cost) {
    out = {refined.normalized(), refined_cost, out.iterations, true};
  }
  return out;
}

// Angles between -lv_k of a model and the given thrust, degrees; empty where the model fails.
std::vector<double> ThrustAngles(const LvModel& model,
                                 const Vector6& p,
                                 const cr3bp::Trajectory& trajectory) {
  std::vector<double> angles(trajectory.size());
  const bool ok = model(p, false, [&](int k, const cr3bp::Vector3& lv, const Matrix36*) {
    angles[k] = AngleDeg(-lv, trajectory.samples[k].thrust);
  });
  return ok ? angles : std::vector<double>{};
}

// The closed-form start. lv(t_k) = B_k p; minimise sum_k w_k |(I - a_k a_k^T) B_k p|^2 over
// sum_k w_k |B_k p|^2, the mean sin^2 of the angle between lv and the thrust line weighted by
// w_k |lv_k|^2: a generalised eigenproblem whose solution does not depend on the units of lr
// against lv. It is solved as an SVD of the stacked rows (A for the numerator, C for the
// denominator) whitened by C, so that the conditioning is that of C, not of its square. Sets
// the eigenvalues, or the status and message of a fit that does not determine p.
std::optional<Vector6> EigenFit(const std::vector<Matrix36>& b,
                                const cr3bp::Trajectory& trajectory,
                                const std::vector<double>& w,
                                const EstimateOptions& options,
                                CostateGuess* guess) {
  const std::size_t n = trajectory.size();
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::MatrixXd c(3 * n, 6);
  for (std::size_t k = 0; k < n; ++k) {
    const cr3bp::Vector3& thrust = trajectory.samples[k].thrust;
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - thrust * thrust.transpose();
    c.middleRows<3>(3 * k) = std::sqrt(w[k]) * b[k];
    a.middleRows<3>(3 * k) = projector * c.middleRows<3>(3 * k);
  }
  auto fail = [&](EstimateStatus status, const std::string& message) {
    guess->status = status;
    guess->message = message;
    return std::nullopt;
  };
  const Vector6 column_norms = c.colwise().norm().transpose();
  if (!(column_norms.minCoeff() > 0.0) || !column_norms.allFinite()) {
    return fail(EstimateStatus::kRankDeficient, "the adjoint along the path is zero or non-finite");
  }
  const Matrix6 unscale = column_norms.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> c_svd(c * unscale, Eigen::ComputeFullV);
  const Eigen::VectorXd sigma = c_svd.singularValues();
  if (!(sigma[5] * options.max_condition > sigma[0])) {
    return fail(EstimateStatus::kRankDeficient,
                Describe("the adjoint rows have condition number %.3g > %.3g: the samples do "
                         "not determine lv(t)",
                         sigma[0] / sigma[5],
                         options.max_condition));
  }
  const Matrix6 whiten = unscale * c_svd.matrixV() * sigma.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> fit_svd(a * whiten, Eigen::ComputeFullV);
  const Eigen::VectorXd s = fit_svd.singularValues();
  guess->fit_eigenvalue = s[5] * s[5];
  guess->second_eigenvalue = s[4] * s[4];
  if (!(guess->second_eigenvalue - guess->fit_eigenvalue >= options.min_eigenvalue_gap)) {
    return fail(EstimateStatus::kIllConditioned,
                Describe("the two best costate directions fit with mean sin^2 %.3e and %.3e: "
                         "the direction is not determined",
                         guess->fit_eigenvalue,
                         guess->second_eigenvalue));
  }
  Vector6 p = (whiten * fit_svd.matrixV().col(5)).normalized();
  // sin^2 is blind to the sign; alpha = -lv / |lv| needs lv against the thrust on the whole.
  double alignment = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    alignment += w[k] * (b[k] * p).dot(trajectory.samples[k].thrust);
  }
  return alignment > 0.0 ? Vector6(-p) : p;
}

}  // namespace

CostateGuess EstimateCostates(const cr3bp::Trajectory& trajectory,
                              const cr3bp::Engine& engine,
                              double mu,
                              double lu_km,
                              const EstimateOptions& options) {
  CostateGuess guess;
  auto fail = [&](EstimateStatus status, const std::string& message) {
    guess.status = status;
    guess.message = message;
    return guess;
  };
  if (const std::string error = ValidationError(trajectory, options); !error.empty()) {
    return fail(EstimateStatus::kInvalidTrajectory, error);
  }
  guess.tf = trajectory.back().t - trajectory.front().t;
  const std::vector<double> w = TimeWeights(trajectory);
  std::vector<double> times;
  for (const cr3bp::TrajectorySample& sample : trajectory.samples) times.push_back(sample.t);

  // 1. The closed-form fit along the given path, 2. its refinement against the angles along the
  // same path (cheap: lv is linear in p there), 3. the refinement against the thrust of the
  // extremal itself, which leaves the path as soon as the fit is imperfect.
  const std::vector<Matrix36> b =
      AdjointAtSamples(trajectory, engine, mu, options.adjoint_tolerance);
  const std::optional<Vector6> eigen = EigenFit(b, trajectory, w, options, &guess);
  if (!eigen) return guess;
  ThrustResidual path(PathModel(&b), &trajectory, &w);
  const Vector6 p_path = Refine(&path, *eigen, *path.Cost(*eigen), options).p;
  guess.path_fit = AngleStatistics(trajectory, ThrustAngles(PathModel(&b), p_path, trajectory));

  const MinTimePropagator propagator(MinTimeSystem(engine, mu), options.propagation, lu_km);
  const LvModel extremal_model = ExtremalModel(&propagator, &trajectory, &times);
  ThrustResidual extremal(extremal_model, &trajectory, &w);
  const std::optional<double> cost = extremal.Cost(p_path);
  if (!cost) {
    return fail(
        EstimateStatus::kExtremalFailed,
        "the extremal from the path fit does not reach tf: " +
            std::string(ToString(
                propagator.Propagate(ExtremalStart(trajectory, p_path), times.front(), times.back())
                    .status)));
  }
  guess.extremal_cost_before_refinement = *cost;
  Refinement final{p_path, *cost};
  if (options.refine) final = Refine(&extremal, p_path, *cost, options);
  guess.extremal_cost = final.cost;
  guess.refined = final.kept;
  guess.refinement_iterations = final.iterations;
  guess.extremal_angle_deg = ThrustAngles(extremal_model, final.p, trajectory);
  guess.extremal_fit = AngleStatistics(trajectory, guess.extremal_angle_deg);

  // lm' does not depend on lm, so the extremal from lm(0) = 0 ends at -lm(0) of the one with
  // lm(tf) = 0 (eq. 23); then H = scale * k + 1 for the costates scale * unit.
  StateCostate unit = ExtremalStart(trajectory, final.p);
  unit[kLm] = -propagator.Propagate(unit, times.front(), times.back()).final_state[kLm];
  const MinTimeSystem& system = propagator.system();
  const double k = system.Hamiltonian(unit) - system.lambda0();
  const double scale = -system.lambda0() / k;
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return fail(EstimateStatus::kNegativeScale,
                Describe("H(0) = 0 needs the costate scale %.6g: the thrust history is not that "
                         "of a minimum-time extremal (H without the multiplier is %.6g per unit)",
                         scale,
                         k));
  }
  guess.lambda0 = scale * unit.tail<7>();
  guess.status = EstimateStatus::kSuccess;
  guess.message = Describe("extremal thrust within %.3f deg RMS, %.3f deg max of the given",
                           guess.extremal_fit.rms_deg,
                           guess.extremal_fit.max_deg);
  if (guess.refined) guess.message += " (refined)";
  return guess;
}

}  // namespace lt3b::indirect
