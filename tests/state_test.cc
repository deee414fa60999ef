#include "cr3bp/state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "cr3bp/case.h"

namespace lt3b::cr3bp {
namespace {

constexpr double kMu = 0.012150582;
// Round trips are a few arithmetic operations: a few ulps of the largest component.
constexpr double kRoundTrip = 1e-13;

TEST(StateTest, SynodicPolarRoundTrip) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-1.5, 1.5), vel(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    Vector6 s;
    s << pos(rng), pos(rng), pos(rng), vel(rng), vel(rng), vel(rng);
    const Vector6 back = PolarToSynodic(SynodicToPolar(s, kMu), kMu);
    EXPECT_LT((back - s).cwiseAbs().maxCoeff(), kRoundTrip) << s.transpose();
  }
}

TEST(StateTest, PolarSynodicRoundTripKeepsTheUnwrappedAngle) {
  Vector6 p;
  p << 0.3, 2.0 * std::numbers::pi * 5 + 1.0, 0.01, 0.2, 3.0, -0.1;
  const Vector6 back = SynodicToPolar(PolarToSynodic(p, kMu), kMu, p[1] - 0.5);
  EXPECT_LT((back - p).cwiseAbs().maxCoeff(), kRoundTrip) << back.transpose();
}

// Central differences of the map itself, step 1e-6: truncation h^2/6 |f'''| ~ 1e-12 here, but
// round-off eps |theta| / h ~ 7e-9 with the angle unwrapped to 32 rad dominates.
TEST(StateTest, PolarToSynodicJacobianMatchesCentralDifferences) {
  constexpr double kStep = 1e-6;
  constexpr double kDifference = 2e-8;
  Vector6 p;
  p << 0.3, 2.0 * std::numbers::pi * 5 + 1.0, 0.01, 0.2, 3.0, -0.1;
  const Matrix6 jacobian = PolarToSynodicJacobian(p);
  for (int k = 0; k < 6; ++k) {
    Vector6 plus = p, minus = p;
    plus[k] += kStep;
    minus[k] -= kStep;
    const Vector6 column = (PolarToSynodic(plus, kMu) - PolarToSynodic(minus, kMu)) / (2 * kStep);
    EXPECT_LT((jacobian.col(k) - column).cwiseAbs().maxCoeff(), kDifference) << k;
  }
}

TEST(StateTest, UnwrapNearPicksTheClosestBranch) {
  const double two_pi = 2.0 * std::numbers::pi;
  EXPECT_DOUBLE_EQ(UnwrapNear(0.1, 3 * two_pi), 3 * two_pi + 0.1);
  EXPECT_DOUBLE_EQ(UnwrapNear(3.0, -3.0), 3.0 - two_pi);
}

// METHOD.md §1: the initial state is a GTO perigee 6778 km from the Earth's centre at polar angle
// -2.000 rad, the target a y = 0 crossing at polar angle 0.
TEST(StateTest, PaperBoundaryStatesInPolarForm) {
  const Case c = BuiltinCase("10N");
  const Vector6 initial = SynodicToPolar(c.initial, c.mu);
  EXPECT_NEAR(initial[1], -2.000, 5e-4);
  EXPECT_NEAR(initial[0] * c.units.lu_km, 6778.0, 1.0);
  const Vector6 target = SynodicToPolar(c.target, c.mu);
  EXPECT_EQ(target[1], 0.0);
}

TEST(StateTest, ThrustDirectionIsUnitAndFollowsTheAngles) {
  constexpr double kUnit = 1e-15;
  const double theta = 0.7;
  EXPECT_NEAR(PolarThrustDirection(theta, 0.3, 1.1).norm(), 1.0, kUnit);
  EXPECT_LT((PolarThrustDirection(theta, 0.0, std::numbers::pi / 2) - TransverseAxis(theta)).norm(),
            kUnit);
  EXPECT_LT(
      (PolarThrustDirection(theta, std::numbers::pi / 2, std::numbers::pi / 2) - RadialAxis(theta))
          .norm(),
      kUnit);
  EXPECT_LT((PolarThrustDirection(theta, 0.4, 0.0) - Vector3::UnitZ()).norm(), kUnit);
}

}  // namespace
}  // namespace lt3b::cr3bp
