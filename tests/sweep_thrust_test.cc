// Thrust as a case parameter: cr3bp::CaseAtThrust and lt3b's --thrust-n.

#include <gtest/gtest.h>

#include <cmath>

#include "approx/search_bounds.h"
#include "cr3bp/case.h"
#include "cr3bp/input_error.h"

namespace lt3b::cr3bp {
namespace {

// Two evaluations of one formula in a different order: a few ulps apart.
constexpr double kFormulaTolerance = 1e-14;

TEST(SweepThrustTest, TmaxFollowsTheThrustFromTheCaseData) {
  const Case c = CaseAtThrust(BuiltinCase("10N"), 7.0, "--thrust-n");
  // Tables 1 and 4 of the paper (METHOD.md §1): 1500 kg, 3000 s, LU 384405 km, TU 375676.967 s.
  const double accel_unit = 384405.0e3 / (375676.967 * 375676.967);
  const double expected_tmax = 7.0 / 1500.0 / accel_unit;
  EXPECT_NEAR(c.engine().tmax, expected_tmax, kFormulaTolerance * expected_tmax);
  // The exhaust velocity does not depend on the thrust.
  EXPECT_EQ(c.engine().c, BuiltinCase("10N").engine().c);
  EXPECT_EQ(c.spacecraft.thrust_n, 7.0);
}

TEST(SweepThrustTest, NameReadsAsTheBuiltinNames) {
  EXPECT_EQ(ThrustCaseName(7.0), "7N");
  EXPECT_EQ(ThrustCaseName(2.5), "2.5N");
  EXPECT_EQ(CaseAtThrust(BuiltinCase("10N"), 5.0, "f").name, "5N");
}

TEST(SweepThrustTest, SearchBoxComesFromTheSpiral) {
  const Case at5 = CaseAtThrust(BuiltinCase("10N"), 5.0, "--thrust-n");
  EXPECT_FALSE(at5.approx.tf_bounds);
  EXPECT_FALSE(at5.approx.nrev_bounds);
  // The built-in 5 N case derives its box from the same spacecraft and boundary states, so the
  // two boxes are one computation.
  const approx::SearchBounds derived = approx::ResolveSearchBounds(at5);
  const approx::SearchBounds builtin = approx::ResolveSearchBounds(BuiltinCase("5N"));
  EXPECT_EQ(derived.tf, builtin.tf);
  EXPECT_EQ(derived.n_rev, builtin.n_rev);
}

TEST(SweepThrustTest, PublishedResultsOnlyAtTheTemplatesOwnLevel) {
  const Case same = CaseAtThrust(BuiltinCase("10N"), 10.0, "--thrust-n");
  EXPECT_TRUE(same.published_approx);
  EXPECT_TRUE(same.published_indirect);
  EXPECT_TRUE(same.published_errors);
  const Case other = CaseAtThrust(BuiltinCase("10N"), 20.0, "--thrust-n");
  EXPECT_FALSE(other.published_approx);
  EXPECT_FALSE(other.published_indirect);
  EXPECT_FALSE(other.published_errors);
}

TEST(SweepThrustTest, RangeEndsAndOutside) {
  const Case base = BuiltinCase("10N");
  EXPECT_NO_THROW(CaseAtThrust(base, 50.0, "--thrust-n"));
  EXPECT_NO_THROW(CaseAtThrust(base, 0.5000001, "--thrust-n"));
  for (const double bad : {0.5, 50.5, -1.0, 0.0, std::nan("")}) {
    EXPECT_THROW(CaseAtThrust(base, bad, "--thrust-n"), InputError) << bad;
  }
  try {
    CaseAtThrust(base, 60.0, "plan.toml: axes.thrust_n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "plan.toml: axes.thrust_n must be a thrust in (0.5, 50] N, got 60");
  }
}

}  // namespace
}  // namespace lt3b::cr3bp
