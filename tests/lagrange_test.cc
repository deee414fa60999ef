#include "cr3bp/lagrange.h"

#include <gtest/gtest.h>

#include "cr3bp/dynamics.h"

namespace lt3b::cr3bp {
namespace {

// g_x(x, 0, 0) of eq. 8: zero at a collinear point.
double AxialGravity(double x, double mu) {
  const double r[3] = {x, 0.0, 0.0};
  double g[3];
  EffectiveGravity(r, mu, g);
  return g[0];
}

// Terms of g_x are at most ~1e2 for these mu (mu / gamma^2 near the Moon); a root to a few ulps
// leaves |g_x| ~1e-14.
constexpr double kGravityAtRoot = 1e-12;

TEST(LagrangeTest, EffectiveGravityVanishesAtL1AndL2) {
  for (double mu : {1e-7, 3.0e-6, 0.012150582, 0.1, 0.3, 0.5}) {
    SCOPED_TRACE(mu);
    const double l1 = LagrangeL1(mu);
    const double l2 = LagrangeL2(mu);
    EXPECT_GT(l1, -mu);
    EXPECT_LT(l1, 1.0 - mu);
    EXPECT_GT(l2, 1.0 - mu);
    EXPECT_NEAR(AxialGravity(l1, mu), 0.0, kGravityAtRoot);
    EXPECT_NEAR(AxialGravity(l2, mu), 0.0, kGravityAtRoot);
  }
}

// Equal masses: L1 is the barycentre by symmetry.
TEST(LagrangeTest, L1OfEqualMassesIsTheBarycentre) { EXPECT_NEAR(LagrangeL1(0.5), 0.0, 1e-15); }

// The Earth-Moon values for mu = 0.01215 as the CR3BP literature quotes them, to 5 digits
// (METHOD.md §1 gives x_L1 ~ 0.8369): half a unit of the last printed digit.
TEST(LagrangeTest, EarthMoonValues) {
  constexpr double kPrinted = 5e-6;
  EXPECT_NEAR(LagrangeL1(0.01215), 0.83692, kPrinted);
  EXPECT_NEAR(LagrangeL2(0.01215), 1.15568, kPrinted);
}

}  // namespace
}  // namespace lt3b::cr3bp
