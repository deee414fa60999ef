#include "shooting/arclength.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lt3b::shooting {
namespace {

// The corrector's tolerance on |F|; the landing is exact to it, and the turning points lie
// between two accepted points, so they are located to the step near them.
constexpr double kTolerance = 1e-12;

// p = u^3 - 3u, written F(u, p) = u^3 - 3u - p: two turning points of p, at u = 1 (p = -2) and
// u = -1 (p = 2). From u = 3 (p = 18) with p decreasing, the curve turns at p = -2, climbs to
// p = 2, turns again and falls: p = -10 is first reached on the third branch, at the real root
// of u^3 - 3u + 10 = 0, u = -(5 + 2 sqrt 6)^(1/3) - (5 - 2 sqrt 6)^(1/3) (Cardano).
ArclengthProblem Cubic() {
  ArclengthProblem problem;
  problem.unknowns = 1;
  problem.evaluate = [](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    const double u = w[0], p = w[1];
    (*f)[0] = u * u * u - 3.0 * u - p;
    if (j != nullptr) *j << 3.0 * u * u - 3.0, -1.0;
    return true;
  };
  return problem;
}

ArclengthOptions Options(double p_target, double direction) {
  ArclengthOptions o;
  o.tolerance = kTolerance;
  o.p_target = p_target;
  o.direction = direction;
  o.max_step = 0.5;
  return o;
}

TEST(ArclengthTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ArclengthOptions{}.IsValid(&error)) << error;
  ArclengthOptions bad;
  bad.direction = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "ArclengthOptions::direction must be +1 or -1, got 0");
}

TEST(ArclengthTest, PassesBothFoldsOfACubicAndLandsOnTheThirdBranch) {
  Eigen::VectorXd start(2);
  start << 3.0, 18.0;
  const ArclengthSummary s = Continue(Cubic(), start, Options(-10.0, -1.0));
  ASSERT_EQ(s.termination, ArclengthTermination::kReachedTarget) << s.BriefReport();
  EXPECT_EQ(s.turning_points, 2);
  const double root =
      -std::cbrt(5.0 + 2.0 * std::sqrt(6.0)) - std::cbrt(5.0 - 2.0 * std::sqrt(6.0));
  EXPECT_NEAR(s.path.back().w[0], root, 1e-11);
  EXPECT_EQ(s.path.back().w[1], -10.0);
  // The turning points fall where dp/du = 0: between the points flagged, p passes its extremum.
  int seen = 0;
  for (std::size_t k = 1; k < s.path.size(); ++k) {
    if (!s.path[k].turning) continue;
    const double u0 = s.path[k - 1].w[0], u1 = s.path[k].w[0];
    const double fold = seen == 0 ? 1.0 : -1.0;
    EXPECT_LE(std::min(u0, u1), fold) << k;
    EXPECT_GE(std::max(u0, u1), fold) << k;
    ++seen;
  }
  EXPECT_EQ(seen, 2);
}

TEST(ArclengthTest, NaturalDirectionReachesATargetBeforeAnyFold) {
  Eigen::VectorXd start(2);
  start << 3.0, 18.0;
  const ArclengthSummary s = Continue(Cubic(), start, Options(2.0, -1.0));
  ASSERT_EQ(s.termination, ArclengthTermination::kReachedTarget) << s.BriefReport();
  EXPECT_EQ(s.turning_points, 0);
  EXPECT_NEAR(s.path.back().w[0], 2.0, 1e-11);  // u^3 - 3u = 2 at u = 2 on the first branch
}

TEST(ArclengthTest, AStartOffTheCurveIsCorrectedAtItsOwnParameter) {
  Eigen::VectorXd start(2);
  start << 2.9, 18.0;  // F = -8.71: Newton at p = 18 goes to u = 3
  const ArclengthSummary s = Continue(Cubic(), start, Options(17.0, -1.0));
  ASSERT_EQ(s.termination, ArclengthTermination::kReachedTarget) << s.BriefReport();
  EXPECT_NEAR(s.path.front().w[0], 3.0, 1e-12);
}

TEST(ArclengthTest, LeavingTheBoundsIsAStatus) {
  Eigen::VectorXd start(2);
  start << 3.0, 18.0;
  ArclengthOptions o = Options(30.0, -1.0);  // p never comes back above 18 on this side
  o.p_min = -20.0;
  const ArclengthSummary s = Continue(Cubic(), start, o);
  EXPECT_EQ(s.termination, ArclengthTermination::kLeftBounds) << s.BriefReport();
  EXPECT_EQ(s.turning_points, 2);
}

TEST(ArclengthTest, ANonEvaluableRegionEndsWithASmallStep) {
  ArclengthProblem problem = Cubic();
  const auto inner = problem.evaluate;
  problem.evaluate = [inner](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    return w[0] > 1.5 && inner(w, f, j);  // the fold at u = 1 is out of reach
  };
  Eigen::VectorXd start(2);
  start << 3.0, 18.0;
  const ArclengthSummary s = Continue(problem, start, Options(-10.0, -1.0));
  EXPECT_EQ(s.termination, ArclengthTermination::kStepTooSmall) << s.BriefReport();
  EXPECT_GT(s.path.back().w[0], 1.5);
}

// Asked before each step: the continuation ends at the last accepted point, on the curve, with a
// termination of its own (kStopped is the caller's event predicate's).
TEST(ArclengthTest, AnInterruptEndsAtTheLastAcceptedPoint) {
  constexpr int kAsksBeforeYes = 4;
  Eigen::VectorXd start(2);
  start << 3.0, 18.0;
  ArclengthOptions o = Options(-10.0, -1.0);
  int asks = 0;
  o.interrupt = [&asks] { return ++asks == kAsksBeforeYes; };
  const ArclengthSummary s = Continue(Cubic(), start, o);
  EXPECT_EQ(s.termination, ArclengthTermination::kInterrupted) << s.BriefReport();
  EXPECT_EQ(ToString(s.termination), "interrupted");
  EXPECT_EQ(asks, kAsksBeforeYes);
  // The start and one point per step asked before the yes, rejected steps included.
  EXPECT_EQ(static_cast<int>(s.path.size()) + s.rejected_steps, kAsksBeforeYes);
  const Eigen::VectorXd& w = s.path.back().w;
  EXPECT_NEAR(w[0] * w[0] * w[0] - 3.0 * w[0] - w[1], 0.0, kTolerance);
}

// A boundary-value problem solved by shooting, as the thrust curve is, whose family folds in its
// parameter: Bratu's u'' + lambda e^u = 0, u(0) = u(1) = 0. Unknown s = u'(0), residual F =
// u(1; s, lambda), the exact Jacobian [du(1)/ds, du(1)/dlambda] from the variational equations
// integrated with u by the same fixed-step RK4 (the derivative of the discrete flow). Its closed
// form u = -2 ln(cosh((x - 1/2) theta / 2) / cosh(theta / 4)), theta = sqrt(2 lambda)
// cosh(theta / 4), gives s = theta tanh(theta / 4) and lambda = theta^2 / (2 cosh^2(theta / 4)),
// which is largest where (theta / 4) tanh(theta / 4) = 1: the fold, at s = 4, lambda_c =
// 3.5138307191 (Bratu 1914; the classic test of continuation past a turning point). Beyond it no
// solution exists, so a natural-parameter continuation, which asks for one at each lambda, stops.
constexpr int kBratuSteps = 400;  // RK4 over [0, 1]: u(1) to ~1e-11 on these solutions

// u(1) and, when jacobian is set, its derivatives in (s, lambda), integrated in steps steps.
bool Bratu(const Eigen::VectorXd& w, int steps, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
  using State = Eigen::Matrix<double, 6, 1>;  // u, u', du/ds, du'/ds, du/dlambda, du'/dlambda
  const double lambda = w[1];
  const auto rhs = [lambda](const State& y) {
    const double e = std::exp(y[0]);
    State d;
    d << y[1], -lambda * e, y[3], -lambda * e * y[2], y[5], -e - lambda * e * y[4];
    return d;
  };
  State y;
  y << 0.0, w[0], 0.0, 1.0, 0.0, 0.0;
  const double h = 1.0 / steps;
  for (int k = 0; k < steps; ++k) {
    const State k1 = rhs(y), k2 = rhs(y + 0.5 * h * k1), k3 = rhs(y + 0.5 * h * k2),
                k4 = rhs(y + h * k3);
    y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if (!y.allFinite()) return false;
  (*f)[0] = y[0];
  if (jacobian != nullptr) *jacobian << y[2], y[4];
  return true;
}

// x_c, the root of x tanh x = 1 (Newton from 1.2): theta_c / 4 at the fold.
double BratuFoldX() {
  double x = 1.2;
  for (int k = 0; k < 50; ++k) {
    x -= (x * std::tanh(x) - 1.0) / (std::tanh(x) + x / std::pow(std::cosh(x), 2));
  }
  return x;
}

// The closed form's (s, lambda) at lambda on the branch below the fold (lower) or above it.
Eigen::Vector2d BratuSolution(double lambda, bool lower) {
  // theta - sqrt(2 lambda) cosh(theta / 4) has one root each side of theta_c = 4 x_c; bisection
  // on the side asked.
  const auto g = [lambda](double theta) {
    return theta - std::sqrt(2.0 * lambda) * std::cosh(theta / 4.0);
  };
  const double theta_c = 4.0 * BratuFoldX();
  double lo = lower ? 0.0 : theta_c, hi = lower ? theta_c : 40.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((g(mid) > 0.0) == (g(lo) > 0.0) ? lo : hi) = mid;
  }
  const double theta = 0.5 * (lo + hi);
  return {theta * std::tanh(theta / 4.0), lambda};
}

// From the lower branch at lambda = 3 up through the fold and down the upper branch to lambda =
// 2.9, where the continuation lands: lambda rises then falls along the arclength, the turning
// point is flagged once, between the two points about s = 4, and the fold there, located as the
// thrust continuation reports its folds (TurningPointBetween), is nearer the closed form's than
// either point; every accepted point is a solution when integrated again in four times the steps.
TEST(ArclengthTest, PassesTheFoldOfBratusProblemByShooting) {
  ArclengthProblem problem;
  problem.unknowns = 1;
  problem.evaluate = [](const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* j) {
    return Bratu(w, kBratuSteps, f, j);
  };
  const double x_c = BratuFoldX();
  const double lambda_c = 8.0 * x_c * x_c / std::pow(std::cosh(x_c), 2);
  ArclengthOptions o = Options(2.9, 1.0);
  o.tolerance = 1e-12;
  o.max_step = 0.25;
  const Eigen::VectorXd start = BratuSolution(3.0, true);
  const ArclengthSummary s = Continue(problem, start, o);
  ASSERT_EQ(s.termination, ArclengthTermination::kReachedTarget) << s.FullReport();
  EXPECT_EQ(s.turning_points, 1);
  std::size_t turn = 0;
  for (std::size_t k = 1; k < s.path.size(); ++k) {
    if (s.path[k].turning) turn = k;
  }
  ASSERT_GT(turn, 0u);
  for (std::size_t k = 1; k < s.path.size(); ++k) {
    // lambda up to the turning point, down after it.
    if (k < turn) {
      EXPECT_GT(s.path[k].w[1], s.path[k - 1].w[1]) << k;
    }
    if (k > turn) {
      EXPECT_LT(s.path[k].w[1], s.path[k - 1].w[1]) << k;
    }
    EXPECT_LT(s.path[k].w[1], lambda_c) << k;  // no solution beyond the fold
    // RK4's error at 400 steps, ~1e-11 here (h^4 = 4e-11 times derivatives of order 1), is what
    // the finer integration may find in u(1) beside the corrector's 1e-12.
    Eigen::VectorXd f(1);
    ASSERT_TRUE(Bratu(s.path[k].w, 4 * kBratuSteps, &f, nullptr));
    EXPECT_LT(std::abs(f[0]), 1e-9) << k;
  }
  const ArclengthPoint& before = s.path[turn - 1];
  const ArclengthPoint& after = s.path[turn];
  EXPECT_LT(before.w[0], 4.0);
  EXPECT_GT(after.w[0], 4.0);
  const Eigen::VectorXd fold = TurningPointBetween(before, after);
  std::printf("fold between s = %.6f and %.6f: s %.9f, lambda %.12f (closed form 4, %.12f)\n",
              before.w[0],
              after.w[0],
              fold[0],
              fold[1],
              lambda_c);
  EXPECT_LT(std::abs(fold[1] - lambda_c), std::min(lambda_c - before.w[1], lambda_c - after.w[1]));
  EXPECT_LT(std::abs(fold[0] - 4.0), std::min(4.0 - before.w[0], after.w[0] - 4.0));
  // Landed on the upper branch: the closed form's s there, to RK4's error (above) divided by
  // |dF/ds|, which is of order 0.1 on that branch.
  EXPECT_NEAR(s.path.back().w[0], BratuSolution(2.9, false)[0], 1e-8);
  EXPECT_EQ(s.path.back().w[1], 2.9);

  // The natural-parameter step past the fold: at lambda 0.1 % beyond lambda_c there is nothing
  // to converge to, from the last point before the fold.
  Eigen::VectorXd beyond = before.w;
  beyond[1] = lambda_c * 1.001;
  EXPECT_EQ(Continue(problem, beyond, o).termination, ArclengthTermination::kStartNotOnCurve);
}

}  // namespace
}  // namespace lt3b::shooting
