#include "validation/compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "cr3bp/case.h"

namespace lt3b::validation {
namespace {

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// The check figures of METHOD.md §2 are printed to 3 decimals: half a unit of the last one.
constexpr double kThreeDecimals = 5e-4;
// Arithmetic on a handful of doubles: a few ulps of numbers of order 1 to 100.
constexpr double kRoundoff = 1e-12;

// Table 5's indirect figures (METHOD.md §4), converged, with clean residuals.
shooting::RecordedExtremal PublishedLikeIndirect() {
  shooting::RecordedExtremal f;
  f.solution.tf = 1.8065;
  f.solution.m_p = 0.1538;
  f.solution.reintegration.n_rev = 5;
  f.solution.reintegration.min_altitude = {400.0, 50000.0};
  f.solution.converged = true;
  f.record.status = shooting::ShootingStatus::kConverged;
  f.record.message = "the re-integration meets the target";
  return f;
}

// Table 5's approximate figures.
approx::ApproxSolution PublishedLikeApprox() {
  approx::ApproxSolution f;
  f.tf = 1.8265;
  f.m_p = 0.1554;
  f.n_rev = 5;
  f.min_altitude = {300.0, 60000.0};
  return f;
}

TEST(CompareTest, PercentErrorOfThePapersPrintedValues) {
  // METHOD.md §2: from Table 5's rounded values the errors are 1.107 % (tf) and 1.040 % (m_p).
  EXPECT_NEAR(PercentError(1.8265, 1.8065), 1.107, kThreeDecimals);
  EXPECT_NEAR(PercentError(0.1554, 0.1538), 1.040, kThreeDecimals);
}

TEST(CompareTest, PercentErrorIsSignedAgainstTheReference) {
  EXPECT_DOUBLE_EQ(PercentError(3.0, 2.0), 50.0);
  EXPECT_DOUBLE_EQ(PercentError(1.0, 2.0), -50.0);
  EXPECT_DOUBLE_EQ(PercentError(2.0, 2.0), 0.0);
}

TEST(CompareTest, PublishedColumnIsRecomputedBesideThePrintedOne) {
  const Report r = Compare(cr3bp::BuiltinCase("10N"), std::nullopt, std::nullopt);
  ASSERT_TRUE(r.errors.published_approx_vs_published_indirect.has_value());
  const Difference& d = *r.errors.published_approx_vs_published_indirect;
  ASSERT_TRUE(d.m_p_pct.has_value());
  EXPECT_NEAR(*d.m_p_pct, 1.040, kThreeDecimals);
  EXPECT_NEAR(d.tf_pct, 1.107, kThreeDecimals);
  EXPECT_EQ(d.n_rev, 0);
  EXPECT_TRUE(d.same_family);
  ASSERT_TRUE(r.errors.printed.has_value());
  EXPECT_EQ(r.errors.printed->m_p_pct, 1.1016);
  EXPECT_EQ(r.errors.printed->tf_pct, 1.1097);
  EXPECT_EQ(r.errors.printed->n_rev, 0);
  EXPECT_FALSE(r.errors.approx_vs_indirect.has_value());
  EXPECT_FALSE(r.errors.approx_vs_published_approx.has_value());
  EXPECT_FALSE(r.errors.indirect_vs_published_indirect.has_value());
}

TEST(CompareTest, DaysFollowTheCasesTimeUnit) {
  const Report r = Compare(cr3bp::BuiltinCase("10N"), std::nullopt, std::nullopt);
  // By hand: 1.8065 TU x 375676.967 s/TU / 86400 s/day = 7.854866 days.
  EXPECT_NEAR(r.Days(1.8065), 7.854866, 1e-6);
  EXPECT_EQ(r.tu_s, 375676.967);
}

TEST(CompareTest, ApproxAgainstIndirectOfOneFamily) {
  approx::ApproxSolution a = PublishedLikeApprox();
  const Report r = Compare(cr3bp::BuiltinCase("10N"), a, PublishedLikeIndirect());
  ASSERT_TRUE(r.errors.approx_vs_indirect.has_value());
  const Difference& d = *r.errors.approx_vs_indirect;
  ASSERT_TRUE(d.m_p_pct.has_value());
  EXPECT_NEAR(*d.m_p_pct, 100.0 * 0.0016 / 0.1538, kRoundoff);
  EXPECT_NEAR(d.tf_pct, 100.0 * 0.02 / 1.8065, kRoundoff);
  EXPECT_EQ(d.n_rev, 0);
  EXPECT_TRUE(d.same_family);
  // Our indirect is the published one: the same family, no error against it.
  ASSERT_TRUE(r.errors.indirect_vs_published_indirect.has_value());
  EXPECT_TRUE(r.errors.indirect_vs_published_indirect->same_family);
  EXPECT_NEAR(r.errors.indirect_vs_published_indirect->tf_pct, 0.0, kRoundoff);
  ASSERT_TRUE(r.errors.approx_vs_published_approx.has_value());
  EXPECT_NEAR(r.errors.approx_vs_published_approx->tf_pct, 0.0, kRoundoff);
  EXPECT_THAT(r.notes,
              ElementsAre(AllOf(HasSubstr("our indirect extremal reproduces the published one"),
                                HasSubstr("the paper gives it N_rev = 5, METHOD.md section 3.3 "
                                          "counts 5"))));
}

TEST(CompareTest, NrevDifferenceIsApproxMinusIndirectAndNoted) {
  approx::ApproxSolution a = PublishedLikeApprox();
  a.n_rev = 6;
  const Report r = Compare(cr3bp::BuiltinCase("10N"), a, PublishedLikeIndirect());
  ASSERT_TRUE(r.errors.approx_vs_indirect.has_value());
  EXPECT_EQ(r.errors.approx_vs_indirect->n_rev, 1);
  EXPECT_FALSE(r.errors.approx_vs_indirect->same_family);
  EXPECT_EQ(r.errors.approx_vs_published_approx->n_rev, 1);
  EXPECT_FALSE(r.errors.approx_vs_published_approx->same_family);
  EXPECT_THAT(r.notes,
              Contains(AllOf(HasSubstr("the shooting moved to another revolution family"),
                             HasSubstr("N_rev = 6, tf = 1.826500 TU"),
                             HasSubstr("N_rev = 5, tf = 1.806500 TU"))));
}

// Without our extremal reproducing the published one, the paper's N_rev is its own count, and
// the report says that the families are not matched.
TEST(CompareTest, AnUnmatchedPublishedNrevIsFlaggedAsThePapersCount) {
  const Report r = Compare(cr3bp::BuiltinCase("10N"), PublishedLikeApprox(), std::nullopt);
  ASSERT_TRUE(r.errors.approx_vs_published_approx.has_value());
  EXPECT_THAT(r.notes,
              Contains(AllOf(HasSubstr("the published N_rev = 5 is the paper's own count"),
                             HasSubstr("is not established here"))));
}

// Table 6 has no indirect column: the report sends the reader to the families instead.
TEST(CompareTest, WithoutAPublishedIndirectTheFamiliesJudgeThePublishedTime) {
  const Report r = Compare(cr3bp::BuiltinCase("5N"), PublishedLikeApprox(), std::nullopt);
  EXPECT_THAT(r.notes,
              Contains(AllOf(HasSubstr("the paper gives no indirect solution for this case"),
                             HasSubstr("its N_rev = 10 is its own count"))));
}

// A thrust history against itself on another time scale is 0 deg away; against a copy turned by
// a fixed angle about z (in-plane thrust), that angle everywhere.
TEST(CompareTest, ThrustAngleAtEqualFractionsOfTheDuration) {
  cr3bp::Trajectory a;
  cr3bp::Trajectory slower;
  cr3bp::Trajectory turned;
  constexpr double kTurn = 10.0 * std::numbers::pi / 180.0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    const double angle = 3.0 * t;  // the direction sweeps in the plane
    cr3bp::TrajectorySample p;
    p.t = t;
    p.thrust = cr3bp::Vector3(std::cos(angle), std::sin(angle), 0.0);
    a.samples.push_back(p);
    p.t = 2.0 * t;
    slower.samples.push_back(p);
    p.t = t;
    p.thrust = cr3bp::Vector3(std::cos(angle + kTurn), std::sin(angle + kTurn), 0.0);
    turned.samples.push_back(p);
  }
  const std::optional<ThrustAngle> same = CompareThrust(a, slower);
  ASSERT_TRUE(same.has_value());
  EXPECT_NEAR(same->rms_deg, 0.0, 1e-6);
  EXPECT_NEAR(same->max_deg, 0.0, 1e-6);
  const std::optional<ThrustAngle> off = CompareThrust(a, turned);
  ASSERT_TRUE(off.has_value());
  EXPECT_NEAR(off->rms_deg, 10.0, 1e-9);
  EXPECT_NEAR(off->max_deg, 10.0, 1e-9);
  EXPECT_NEAR(off->most_deg, 10.0, 1e-9);
  EXPECT_FALSE(CompareThrust(cr3bp::Trajectory{}, a).has_value());
}

TEST(CompareTest, SameExtremalIsTfWithinTolerance) {
  const double tf = 1.8065;
  EXPECT_TRUE(SameExtremal(tf * (1.0 + 0.9 * kSameExtremalTfTolerance), tf));
  EXPECT_TRUE(SameExtremal(tf * (1.0 - 0.9 * kSameExtremalTfTolerance), tf));
  EXPECT_FALSE(SameExtremal(tf * (1.0 + 1.1 * kSameExtremalTfTolerance), tf));
  EXPECT_FALSE(SameExtremal(tf * (1.0 - 1.1 * kSameExtremalTfTolerance), tf));
}

// `lt3b scan --case 10N --nrev 3..8`: the N_rev 7 extremal (our counting) at 1.80651346 TU is
// the published one, which the paper counts as N_rev 5; the paper's approximate N_rev 5 then
// reads as 7 in our counting, the family of an N_rev 7 approximate solution.
TEST(CompareTest, AReproducedExtremalMapsThePublishedNrevIntoOurCounting) {
  shooting::RecordedExtremal i = PublishedLikeIndirect();
  i.solution.tf = 1.80651346;
  i.solution.reintegration.n_rev = 7;
  approx::ApproxSolution a = PublishedLikeApprox();
  a.n_rev = 7;
  const Report r = Compare(cr3bp::BuiltinCase("10N"), a, i);
  ASSERT_TRUE(r.errors.indirect_vs_published_indirect.has_value());
  EXPECT_TRUE(r.errors.indirect_vs_published_indirect->same_family);
  EXPECT_EQ(r.errors.indirect_vs_published_indirect->n_rev, 2);
  ASSERT_TRUE(r.errors.approx_vs_published_approx.has_value());
  EXPECT_TRUE(r.errors.approx_vs_published_approx->same_family);
  EXPECT_EQ(r.errors.approx_vs_published_approx->n_rev, 0);
  EXPECT_THAT(r.notes,
              ElementsAre(HasSubstr("the paper gives it N_rev = 5, METHOD.md section 3.3 counts 7"),
                          "the published approximate solution's N_rev = 5 reads as 7 in our "
                          "counting, by the offset of the reproduced indirect extremal"));
}

// shooting/README.md: from seed 1 the shooting finds the N_rev 6 extremal at 1.72469222 TU.
TEST(CompareTest, IndirectOfAnotherNrevIsADifferentFamily) {
  shooting::RecordedExtremal i = PublishedLikeIndirect();
  i.solution.tf = 1.72469222;
  i.solution.reintegration.n_rev = 6;
  const Report r = Compare(cr3bp::BuiltinCase("10N"), std::nullopt, i);
  ASSERT_TRUE(r.errors.indirect_vs_published_indirect.has_value());
  const Difference& d = *r.errors.indirect_vs_published_indirect;
  EXPECT_FALSE(d.same_family);
  EXPECT_EQ(d.n_rev, 1);
  EXPECT_NEAR(d.tf_pct, 100.0 * (1.72469222 - 1.8065) / 1.8065, kRoundoff);
  EXPECT_THAT(r.notes,
              Contains("our indirect extremal (N_rev = 6, tf = 1.724692 TU) and the published "
                       "indirect one (Zhang et al. 2015 (paper's ref. [36]); N_rev = 5, tf = "
                       "1.806500 TU) belong to different revolution families: the figures between "
                       "them measure the distance between two families, not an error"));
}

// The same count of revolutions but 9 % faster (shooting/README.md, seed 3): the paper may count
// revolutions differently, so equal N_rev alone does not make one family.
TEST(CompareTest, IndirectOfEqualNrevButOtherTfIsADifferentFamily) {
  shooting::RecordedExtremal i = PublishedLikeIndirect();
  i.solution.tf = 1.63737321;
  const Report r = Compare(cr3bp::BuiltinCase("10N"), std::nullopt, i);
  ASSERT_TRUE(r.errors.indirect_vs_published_indirect.has_value());
  EXPECT_FALSE(r.errors.indirect_vs_published_indirect->same_family);
  EXPECT_EQ(r.errors.indirect_vs_published_indirect->n_rev, 0);
  EXPECT_THAT(r.notes,
              Contains(AllOf(HasSubstr("the same N_rev count, but tf differs by -9.362 %"),
                             HasSubstr("more than the 0.1 % of one extremal"))));
}

TEST(CompareTest, UnconvergedIndirectClaimsNoError) {
  shooting::RecordedExtremal i = PublishedLikeIndirect();
  i.record.status = shooting::ShootingStatus::kNotConverged;
  i.record.message = "Ceres stopped after 50 iterations";
  const Report r = Compare(cr3bp::BuiltinCase("10N"), PublishedLikeApprox(), i);
  EXPECT_FALSE(r.errors.approx_vs_indirect.has_value());
  EXPECT_FALSE(r.errors.indirect_vs_published_indirect.has_value());
  ASSERT_TRUE(r.indirect.has_value());  // still shown, as what the solve reached
  EXPECT_TRUE(r.errors.approx_vs_published_approx.has_value());
  EXPECT_THAT(r.notes,
              Contains(AllOf(HasSubstr("our indirect solve did not converge"),
                             HasSubstr("not converged: Ceres stopped after 50 iterations"),
                             HasSubstr("no approximate-vs-indirect error is claimed"))));
}

// A costate estimate that fails leaves the pipeline without any extremal: the report has no
// indirect column (not one of tf 0) and says why in no_extremal, from the summary's record.
TEST(CompareTest, ARunWithoutAnExtremalHasNoIndirectColumnButItsReason) {
  approx::ApproxSolution approx;
  approx.tf = 2.222003;
  approx.m_p = 0.1;
  approx.n_rev = 6;
  approx.min_altitude = {400.0, 50000.0};
  shooting::PipelineSummary summary;
  summary.has_solution = false;
  summary.record.status = shooting::ShootingStatus::kInvalidGuess;
  summary.record.message = "costate estimate failed (extremal propagation failed): hit a primary";
  summary.record.wall_s = 0.25;
  const Report r =
      VerifyReport(cr3bp::BuiltinCase("10N"), approx, shooting::IndirectSolution{}, summary);
  EXPECT_FALSE(r.indirect.has_value());
  ASSERT_TRUE(r.no_extremal.has_value());
  EXPECT_EQ(r.no_extremal->status, shooting::ShootingStatus::kInvalidGuess);
  EXPECT_EQ(r.no_extremal->message, summary.record.message);
  EXPECT_EQ(r.no_extremal->wall_s, 0.25);
  EXPECT_FALSE(r.errors.approx_vs_indirect.has_value());
  EXPECT_FALSE(r.thrust_angle.has_value());
  ASSERT_TRUE(r.approx.has_value());
  EXPECT_EQ(r.approx->tf, approx.tf);
}

// 5N has a published approximate solution without m_p and no indirect one (METHOD.md §4).
TEST(CompareTest, MissingPublishedFiguresLeaveTheirBlocksOut) {
  approx::ApproxSolution a;
  a.tf = 3.0;
  a.m_p = 0.25;
  a.n_rev = 10;
  a.min_altitude = {300.0, 60000.0};
  const Report r = Compare(cr3bp::BuiltinCase("5N"), a, std::nullopt);
  EXPECT_FALSE(r.published_indirect.has_value());
  EXPECT_FALSE(r.errors.published_approx_vs_published_indirect.has_value());
  EXPECT_FALSE(r.errors.printed.has_value());
  ASSERT_TRUE(r.errors.approx_vs_published_approx.has_value());
  EXPECT_FALSE(r.errors.approx_vs_published_approx->m_p_pct.has_value());
  EXPECT_NEAR(
      r.errors.approx_vs_published_approx->tf_pct, 100.0 * (3.0 - 3.02396) / 3.02396, kRoundoff);

  cr3bp::Case bare = cr3bp::BuiltinCase("5N");
  bare.published_approx = std::nullopt;
  const Report none = Compare(bare, a, std::nullopt);
  EXPECT_FALSE(none.errors.approx_vs_published_approx.has_value());
  EXPECT_FALSE(none.published_approx.has_value());
  EXPECT_THAT(none.notes, IsEmpty());
}

TEST(CompareTest, AltitudesAreCheckedAgainstTheLimitAndTheSurfaces) {
  EXPECT_EQ(CheckAltitudes({250.0, 1000.0}, 200.0), AltitudeStatus::kHeld);
  EXPECT_EQ(CheckAltitudes({150.0, 1000.0}, 200.0), AltitudeStatus::kBelowRequired);
  EXPECT_EQ(CheckAltitudes({150.0, 1000.0}, std::nullopt), AltitudeStatus::kHeld);
  EXPECT_EQ(CheckAltitudes({-30.1, 1000.0}, std::nullopt), AltitudeStatus::kBelowSurface);
  EXPECT_EQ(CheckAltitudes({250.0, -1.0}, 200.0), AltitudeStatus::kBelowSurface);
}

TEST(CompareTest, AltitudesBelowTheLimitOrTheSurfaceAreNoted) {
  approx::ApproxSolution a = PublishedLikeApprox();
  a.min_altitude.earth_km = 150.0;
  shooting::RecordedExtremal i = PublishedLikeIndirect();
  i.solution.reintegration.min_altitude.earth_km = -721.6;
  const Report r = Compare(cr3bp::BuiltinCase("10N"), a, i);
  EXPECT_EQ(r.required_min_altitude_km, 200.0);
  EXPECT_THAT(r.notes,
              Contains("approximate (ours): minimum altitude over the Earth 150.0 km, below the "
                       "case's 200 km"));
  EXPECT_THAT(r.notes,
              Contains("indirect (ours): minimum altitude -721.6 km over the Earth: the path "
                       "passes through the Earth"));
}

}  // namespace
}  // namespace lt3b::validation
