#include "approx/polish.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "cr3bp/case.h"
#include "cr3bp/units.h"

namespace lt3b::approx {
namespace {

// A problem whose answer is known by construction: the target is where a reference law ends, so a
// perturbed law must be brought back to an exactly reachable point.
struct SyntheticProblem {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  PolarPropagator evaluation;
  PolarPropagator sensitivity;
  PolarState initial;
  PolarState target;
  Eigen::VectorXd reference;  // [tf, coefficients]
  static constexpr int kOrderDelta = 2;
  static constexpr int kOrderPhi = 2;
  static constexpr double kTf = 0.6;

  static cr3bp::IntegratorOptions Tolerance(double t) { return PolarIntegratorOptions(t); }

  // a0 sets the mean in-plane angle: 0.1 thrusts nearly along the velocity and raises the
  // perigees; 3.6 (mean delta 1.8 rad) is partly retrograde and lowers them.
  explicit SyntheticProblem(double a0 = 0.1)
      : evaluation(c.engine(), c.mu, c.units.lu_km, Tolerance(1e-13)),
        sensitivity(c.engine(), c.mu, c.units.lu_km, Tolerance(1e-12)) {
    initial.head<6>() = cr3bp::SynodicToPolar(c.initial, c.mu);
    initial[6] = 1.0;
    reference.resize(1 + 10);
    reference << kTf, a0, 0.05, -0.02, 0.03, 0.01, 3.0, 0.1, 0.0, -0.05, 0.02;
    FourierLaw law(kOrderDelta, kOrderPhi);
    law.SetCoefficients(reference.data() + 1);
    target = evaluation.Propagate(law, kTf, initial, false).final_state;
  }

  TerminalVector Error(const PolarState& final_state) const {
    TerminalVector e;
    for (int i = 0; i < 6; ++i) e[i] = final_state[i] - target[i];
    return e;
  }

  Polisher MakePolisher(std::optional<double> required_distance = std::nullopt,
                        const Polisher::Options& options = {}) const {
    return Polisher(
        &evaluation,
        &sensitivity,
        initial,
        kOrderDelta,
        kOrderPhi,
        [this](const PolarState& x, const double*, Eigen::MatrixXd*) { return Error(x); },
        required_distance,
        options);
  }

  // Terminal error and lowest perigee by an independent re-integration at 1e-14.
  double ReintegratedError(const Eigen::VectorXd& p, double* lowest_perigee = nullptr) const {
    const PolarPropagator check(c.engine(), c.mu, c.units.lu_km, Tolerance(1e-14));
    FourierLaw law(kOrderDelta, kOrderPhi);
    law.SetCoefficients(p.data() + 1);
    const PolarPropagation prop = check.Propagate(law, p[0], initial, false);
    double worst = 0.0;
    for (double v : Error(prop.final_state)) worst = std::max(worst, std::abs(v));
    if (lowest_perigee != nullptr) {
      // The first perigee is the initial state's own (it starts at a GTO perigee), which no law
      // can move: it is left out.
      *lowest_perigee = INFINITY;
      for (std::size_t k = 1; k < prop.perigees.size(); ++k) {
        *lowest_perigee = std::min(*lowest_perigee, prop.perigees[k].distance);
      }
    }
    return worst;
  }
};

// The polish's Newton tolerance is 1e-11; an independent integration at 1e-14 of a 0.6 TU arc
// agrees with the polish's 1e-13 one to ~1e-12, so the exact point is met to 1e-10.
constexpr double kFeasible = 1e-10;

TEST(PolisherTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(Polisher::Options{}.IsValid(&error)) << error;
  Polisher::Options bad;
  bad.hessian_refresh = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "Polisher::Options::hessian_refresh must be >= 1");
}

TEST(PolisherTest, RestoreReachesAnExactlyReachableTargetAtFixedTf) {
  const SyntheticProblem problem;
  const Polisher polisher = problem.MakePolisher();
  Eigen::VectorXd p = problem.reference;
  p.tail(10) += Eigen::VectorXd::Constant(10, 0.02);  // about 1e-2 LU off at the end
  ASSERT_GT(problem.ReintegratedError(p), 1e-3);
  Polisher::Report report;
  ASSERT_TRUE(polisher.Restore(&p, &report));
  EXPECT_EQ(p[0], SyntheticProblem::kTf);  // fixed tf sufficed
  EXPECT_LT(problem.ReintegratedError(p), kFeasible);
  EXPECT_GT(report.newton_iterations, 0);
}

// The time-optimal descent keeps every iterate feasible and lowers tf: the reference law is not
// time-optimal for its own end point.
TEST(PolisherTest, MinimizeTimeLowersTfAndStaysFeasible) {
  const SyntheticProblem problem;
  Polisher::Options options;
  options.max_descent_steps = 6;
  const Polisher polisher = problem.MakePolisher(std::nullopt, options);
  Eigen::VectorXd p = problem.reference;
  Polisher::Report report;
  polisher.MinimizeTime(&p, &report);
  EXPECT_GT(report.descent_steps, 0) << ToString(report.stop);
  EXPECT_LT(p[0], SyntheticProblem::kTf - 1e-4);
  EXPECT_LT(problem.ReintegratedError(p), kFeasible);
}

// A minimum perigee distance 1 km below the reference's lowest perigee (the first perigee, the
// initial state's own, is left out: no law moves it): the descent lowers tf and never takes a
// perigee below the minimum.
TEST(PolisherTest, PerigeeConstraintIsHeldDuringTheDescent) {
  const SyntheticProblem problem(3.6);
  double lowest = 0.0;
  problem.ReintegratedError(problem.reference, &lowest);
  ASSERT_LT(lowest, problem.initial[0]);
  const double required = lowest - 1.0 / problem.c.units.lu_km;
  Polisher::Options options;
  options.max_descent_steps = 6;
  const Polisher polisher = problem.MakePolisher(required, options);
  Eigen::VectorXd p = problem.reference;
  Polisher::Report report;
  polisher.MinimizeTime(&p, &report);
  EXPECT_GT(report.descent_steps, 0) << ToString(report.stop);
  EXPECT_LT(p[0], SyntheticProblem::kTf);
  double after = 0.0;
  // This law's perigees pass 4500 km from the Earth's centre, where 1e-13 and 1e-14 integrations
  // of the same law differ by ~1e-9.
  constexpr double kFeasibleDeepPerigee = 1e-8;
  EXPECT_LT(problem.ReintegratedError(p, &after), kFeasibleDeepPerigee);
  // Held to the Newton tolerance (1e-11 LU) plus the re-integration's own difference.
  constexpr double kAltitudeHeld = 1e-9;
  EXPECT_GT(after, required - kAltitudeHeld);
}

// The BFGS update meets the secant condition W+ s = y when the curvature s.y is large enough,
// keeps W symmetric positive definite, and with negative curvature (a plain update would lose
// definiteness) meets the damped one, W+ s = r with s.r = 0.2 s.W.s.
TEST(PolisherTest, DampedBfgsUpdateMeetsItsSecantConditionAndStaysPositive) {
  Eigen::MatrixXd w(3, 3);
  w << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  const Eigen::VectorXd s = Eigen::Vector3d(0.3, -0.2, 0.5);
  const Eigen::VectorXd y = Eigen::Vector3d(1.0, 0.1, 0.9);  // s.y = 0.73 > 0.2 s.W.s
  Eigen::MatrixXd updated = w;
  DampedBfgsUpdate(s, y, &updated);
  EXPECT_LT((updated * s - y).norm(), 1e-14);
  EXPECT_LT((updated - updated.transpose()).norm(), 1e-14);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(updated).eigenvalues().minCoeff(), 0.0);

  const Eigen::VectorXd negative = -y;  // s.y < 0: damped
  Eigen::MatrixXd damped = w;
  DampedBfgsUpdate(s, negative, &damped);
  const double sws = s.dot(w * s);
  EXPECT_NEAR(s.dot(damped * s), 0.2 * sws, 1e-13);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(damped).eigenvalues().minCoeff(), 0.0);

  Eigen::MatrixXd indefinite = -w;  // not positive along s: left alone
  DampedBfgsUpdate(s, y, &indefinite);
  EXPECT_EQ(indefinite, -w);
}

}  // namespace
}  // namespace lt3b::approx
