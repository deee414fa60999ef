#include "shooting/touch_set.h"

#include <gtest/gtest.h>

namespace lt3b::shooting {
namespace {

// w = [z (8), tf, t_1, nu_1, t_2, nu_2, p] with chosen numbers: the bookkeeping of the active set.
Eigen::VectorXd TwoTouches(double nu_1, double nu_2) {
  Eigen::VectorXd w(kBoundCurveFirstTouch + 5);
  w << 0.5, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 1.8, 0.09, nu_1, 0.18, nu_2, 0.25;
  return w;
}

TEST(TouchSetTest, ReadsTheTouchesWithTheCostMultiplierOne) {
  const std::vector<Touch> touches = TouchesOf(TwoTouches(0.3, 0.2));
  ASSERT_EQ(TouchCount(TwoTouches(0.3, 0.2)), 2);
  EXPECT_EQ(touches[0].t, 0.09);
  EXPECT_EQ(touches[1].nu, 0.2 / 0.5);  // nu / z_0
}

// A multiplier that falls from 0.2 to -0.2 between two points vanishes halfway along the chord
// (a linear interpolation's zero); the other one, positive at both, is not a change.
TEST(TouchSetTest, ATouchWhoseMultiplierTurnsNegativeIsDroppedWhereItVanishes) {
  const Eigen::VectorXd previous = TwoTouches(0.3, 0.2);
  const Eigen::VectorXd current = TwoTouches(0.1, -0.2);
  EXPECT_FALSE(FirstNegativeMultiplier(previous, TwoTouches(0.1, 0.05)).has_value());
  const std::optional<MultiplierSignChange> drop = FirstNegativeMultiplier(previous, current);
  ASSERT_TRUE(drop.has_value());
  EXPECT_EQ(drop->touch, 1);
  EXPECT_DOUBLE_EQ(drop->fraction, 0.5);
  const Eigen::VectorXd chord = previous + drop->fraction * (current - previous);
  EXPECT_NEAR(chord[kBoundCurveFirstTouch + 3], 0.0, 1e-16);
  const Eigen::VectorXd without = WithoutTouch(chord, drop->touch);
  ASSERT_EQ(TouchCount(without), 1);
  EXPECT_EQ(without.head(kBoundCurveFirstTouch + 2), chord.head(kBoundCurveFirstTouch + 2));
  EXPECT_EQ(without[without.size() - 1], chord[chord.size() - 1]);  // p stays last
  // Negative at both points: dropped at the previous point itself.
  EXPECT_EQ(FirstNegativeMultiplier(current, current)->fraction, 0.0);
}

TEST(TouchSetTest, AnAddedTouchGoesInTimeOrderWithAZeroMultiplier) {
  const Eigen::VectorXd w = WithTouch(TwoTouches(0.3, 0.2), 0.12);
  ASSERT_EQ(TouchCount(w), 3);
  const std::vector<Touch> touches = TouchesOf(w);
  EXPECT_EQ(touches[0].t, 0.09);
  EXPECT_EQ(touches[1].t, 0.12);
  EXPECT_EQ(touches[1].nu, 0.0);
  EXPECT_EQ(touches[2].t, 0.18);
  EXPECT_EQ(WithoutTouch(w, 1), TwoTouches(0.3, 0.2));
}

}  // namespace
}  // namespace lt3b::shooting
