#include "approx/search_bounds.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cr3bp/case.h"
#include "cr3bp/input_error.h"
#include "cr3bp/state.h"
#include "indirect/min_time_system.h"

namespace lt3b::approx {
namespace {

// The spiral again with the synodic propagator of the indirect stage (another integrator, frame
// and thrust expression): at the time found, the cylindrical radius from the Earth is the
// target's and the polar angle has turned as many times; before it the radius stays below.
void ExpectSpiralReintegrates(const cr3bp::Case& c) {
  const TransverseSpiral spiral = TransverseThrustSpiral(c);
  const indirect::MinTimeSystem system(c.engine(), c.mu);
  cr3bp::IntegratorOptions options;
  options.abs_tolerance = options.rel_tolerance = 1e-12;
  const indirect::ThrustLaw transverse = [&](double, const indirect::State& x) {
    return cr3bp::TransverseAxis(std::atan2(x[1], x[0] + c.mu));
  };
  indirect::State x0;
  x0 << c.initial, 1.0;
  cr3bp::Trajectory path;
  const indirect::StatePropagation run = indirect::MinTimePropagator(system, options, c.units.lu_km)
                                             .PropagateState(x0, 0.0, spiral.t, transverse, &path);
  ASSERT_EQ(run.status, cr3bp::PropagationStatus::kReachedEnd);

  const cr3bp::Vector6 target = cr3bp::SynodicToPolar(c.target, c.mu);
  double theta = cr3bp::SynodicToPolar(c.initial, c.mu)[1];
  for (const cr3bp::TrajectorySample& s : path.samples) {
    const cr3bp::Vector6 polar = cr3bp::SynodicToPolar(s.state, c.mu, theta);
    theta = polar[1];
    if (s.t < (1.0 - 1e-3) * spiral.t) {
      EXPECT_LT(polar[0], target[0]) << "t = " << s.t;
    }
  }
  // Both integrations hold 1e-11 to 1e-12 per step over a few hundred steps; 1e-7 LU is 40 m.
  constexpr double kTolerance = 1e-7;
  EXPECT_NEAR(cr3bp::SynodicToPolar(path.back().state, c.mu, theta)[0], target[0], kTolerance);
  const double theta_f = std::fmod(target[1] + cr3bp::kTwoPi, cr3bp::kTwoPi);
  EXPECT_NEAR((theta - theta_f) / cr3bp::kTwoPi, spiral.turns, kTolerance);
}

TEST(SearchBoundsTest, TheSpiralReachesTheTargetRadiusWhenItSaysAtEveryThrust) {
  for (const char* name : {"10N", "5N", "2N"}) {
    SCOPED_TRACE(name);
    ExpectSpiralReintegrates(cr3bp::BuiltinCase(name));
  }
}

TEST(SearchBoundsTest, DerivedBoxesFollowTheRuleAndGivenOnesStay) {
  cr3bp::Case c = cr3bp::BuiltinCase("5N");
  ASSERT_FALSE(c.approx.tf_bounds);
  const SearchBounds derived = ResolveSearchBounds(c);
  ASSERT_TRUE(derived.spiral);
  EXPECT_DOUBLE_EQ(derived.tf[0], 0.75 * derived.spiral->t);
  EXPECT_DOUBLE_EQ(derived.tf[1], 1.5 * derived.spiral->t);
  const int turns = static_cast<int>(std::floor(derived.spiral->turns));
  EXPECT_EQ(derived.n_rev[0], turns);
  EXPECT_EQ(derived.n_rev[1], turns + 2);

  const SearchBounds given = ResolveSearchBounds(cr3bp::BuiltinCase("10N"));
  EXPECT_FALSE(given.spiral);
  EXPECT_EQ(given.tf, (std::array{1.2, 2.4}));
  EXPECT_EQ(given.n_rev, (std::array{4, 6}));
}

TEST(SearchBoundsTest, ASpiralThatBurnsOutFirstIsAnInputError) {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  c.spacecraft.isp_s = 1.0;  // burns 1500 kg in 1471 s = 0.0039 TU
  c.approx.tf_bounds.reset();
  EXPECT_THAT([&] { ResolveSearchBounds(c); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
                  "case '10N': the search bounds cannot come from the transverse spiral: it "
                  "burns the propellant before reaching the target radius; give "
                  "approx.tf_bounds and approx.nrev_bounds")));
}

}  // namespace
}  // namespace lt3b::approx
