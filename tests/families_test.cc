#include "validation/families.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace lt3b::validation {
namespace {

using ::testing::HasSubstr;

FamilyExtremal Extremal(int n_rev, double tf, double earth_km) {
  FamilyExtremal e;
  e.n_rev = n_rev;
  e.tf = tf;
  e.m_p = 0.085 * tf;
  e.min_altitude = {earth_km, 60000.0};
  return e;
}

cr3bp::PublishedResult Published(double tf, int n_rev) {
  cr3bp::PublishedResult p;
  p.tf = tf;
  p.n_rev = n_rev;
  p.source = "test";
  return p;
}

// The 10 N scan of shooting/README.md: N_rev 4 at 400 km, 5 to 8 through the Earth; two seeds of
// N_rev 5 that shot to the same extremal (1e-8 apart, as two solves of one extremal are).
std::vector<FamilyExtremal> TenNewtonScan() {
  return DistinctExtremals({Extremal(6, 1.72469222, -721.6),
                            Extremal(5, 1.63737321, -30.1),
                            Extremal(4, 1.54475301, 400.0),
                            Extremal(5, 1.63737322, -30.1),
                            Extremal(7, 1.80651346, -781.2),
                            Extremal(8, 1.88337401, -1185.1)});
}

TEST(FamiliesTest, OneExtremalPerSolutionInRevolutionOrder) {
  const std::vector<FamilyExtremal> e = TenNewtonScan();
  ASSERT_EQ(e.size(), 5u);
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_EQ(e[i].n_rev, 4 + static_cast<int>(i));
}

TEST(FamiliesTest, TwoExtremalsOfOneCountWithDifferentTimesBothStay) {
  EXPECT_EQ(DistinctExtremals({Extremal(5, 1.63737321, -30.1), Extremal(5, 1.70, 10.0)}).size(),
            2u);
}

TEST(FamiliesTest, ThePublishedIndirectTenNewtonIsReproducedAndIsNotTheFastest) {
  const PublishedAssessment a =
      AssessPublished(PublishedKind::kIndirect, Published(1.8065, 5), TenNewtonScan(), 200.0);
  ASSERT_TRUE(a.reproduced);
  EXPECT_EQ(a.reproduced->n_rev, 7);
  ASSERT_TRUE(a.same_count);
  EXPECT_EQ(a.same_count->n_rev, 5);
  ASSERT_TRUE(a.fastest);
  EXPECT_EQ(a.fastest->n_rev, 4);  // the only one above 200 km
  EXPECT_FALSE(a.fastest_any);     // and the fastest of all
  ASSERT_EQ(a.statements.size(), 3u);
  EXPECT_THAT(a.statements[0], HasSubstr("is our extremal of N_rev 7, tf 1.806513 TU"));
  // 1.8065 against 1.63737321: 100 (1.8065 - 1.63737321) / 1.63737321 = +10.3292 %.
  EXPECT_THAT(a.statements[1], HasSubstr("+10.3292 % from our extremal of the same count"));
  // 100 (1.54475301 - 1.8065) / 1.8065 = -14.4892 %.
  EXPECT_THAT(a.statements[2],
              HasSubstr("N_rev 4, tf 1.544753 TU, 400.0 km over the Earth: -14.4892 %"));
}

TEST(FamiliesTest, APublishedTimeBelowItsFamilysExtremalIsNotAchievable) {
  // 1.60 against the N_rev 5 extremal 1.63737321: 100 (1.63737321 - 1.60) / 1.63737321 = 2.2825 %
  // below.
  const PublishedAssessment a =
      AssessPublished(PublishedKind::kApproximate, Published(1.60, 5), TenNewtonScan(), 200.0);
  EXPECT_FALSE(a.reproduced);
  ASSERT_GE(a.statements.size(), 1u);
  EXPECT_THAT(a.statements[0], HasSubstr("2.2825 % below our extremal of the same count"));
  EXPECT_THAT(a.statements[0], HasSubstr("not achievable with N_rev 5"));
}

TEST(FamiliesTest, WithoutAnAltitudeLimitTheFastestMayPassTheLimitOfAnother) {
  // With the limit at the surface N_rev 4 is still the fastest; raise the limit past 400 km and
  // nothing holds, the fastest of all being named with the warning.
  const PublishedAssessment held = AssessPublished(
      PublishedKind::kApproximate, Published(1.8265, 5), TenNewtonScan(), std::nullopt);
  ASSERT_TRUE(held.fastest);
  EXPECT_EQ(held.fastest->n_rev, 4);
  // The paper's approximate 1.8265 against our N_rev 5 extremal 1.63737321: +11.5506 % above it,
  // the extremal 100 (1.8265 - 1.63737321) / 1.8265 = 10.3546 % faster.
  EXPECT_THAT(held.statements[0], HasSubstr("+11.5506 % from our extremal of the same count"));
  EXPECT_THAT(held.statements[0],
              HasSubstr("achievable in that family, the extremal being 10.3546 % faster"));
  const PublishedAssessment none =
      AssessPublished(PublishedKind::kApproximate, Published(1.8265, 5), TenNewtonScan(), 500.0);
  EXPECT_FALSE(none.fastest);
  ASSERT_TRUE(none.fastest_any);
  EXPECT_EQ(none.fastest_any->n_rev, 4);
  EXPECT_THAT(none.statements.back(),
              HasSubstr("no converged extremal stays 500 km over the Earth; the fastest, N_rev 4"));
}

TEST(FamiliesTest, ACountWithoutAnExtremalIsSaid) {
  const PublishedAssessment a =
      AssessPublished(PublishedKind::kApproximate, Published(3.02396, 10), TenNewtonScan(), 200.0);
  EXPECT_FALSE(a.same_count);
  EXPECT_THAT(a.statements[0], HasSubstr("no converged extremal of N_rev 10 was found"));
}

}  // namespace
}  // namespace lt3b::validation
