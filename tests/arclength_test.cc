#include "shooting/arclength.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace lt3b::shooting
