#include "cr3bp/halo.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "cr3bp/dynamics.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "tests/test_util.h"

namespace lt3b::cr3bp {
namespace {

// The target of the paper's cases (METHOD.md §1, Table 3): the y = 0 crossing of a southern
// Earth-Moon L1 halo orbit, published by Zhang et al. 2015 (the paper's ref. [36]) with
// mu = 0.0121506683, with which it is periodic (METHOD.md §5).
constexpr double kPublishedMu = 0.0121506683;
constexpr double kPublishedX0 = 0.8233851820674670;
constexpr double kPublishedZ0 = -0.0222775562732323;
constexpr double kPublishedVy0 = 0.1341841702624370;
constexpr double kPaperMu = 0.012150582;

Vector6 PublishedTarget() {
  Vector6 x;
  x << kPublishedX0, 0.0, kPublishedZ0, 0.0, kPublishedVy0, 0.0;
  return x;
}

// The Az of Richardson's guess whose z0 is the published one (bisection: |z0| grows with Az).
double AzWithZ0(double mu, double z0) {
  const AmplitudeRange range = RichardsonAmplitudeRange(mu, LagrangePoint::kL1);
  double lo = range.lo, hi = range.hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double z = RichardsonGuess(mu, LagrangePoint::kL1, HaloBranch::kSouthern, mid).initial[2];
    (std::abs(z) < std::abs(z0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(HaloTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(HaloCorrectorOptions{}.IsValid(&error)) << error;
}

// The linear part of Richardson's expansion against closed forms: c2 is the curvature of the
// potential at the point, (1 - mu) / r_E^3 + mu / r_M^3; lambda solves the characteristic equation
// of the linearised in-plane motion, and k = y / x amplitude satisfies its second equation too.
TEST(HaloTest, RichardsonLinearTermsMatchClosedForms) {
  constexpr double kRoundOff = 1e-12;  // a few ulps of terms of order 10
  for (LagrangePoint point : {LagrangePoint::kL1, LagrangePoint::kL2}) {
    SCOPED_TRACE(std::string(ToString(point)));
    const double mu = kPaperMu;
    const RichardsonCoefficients r = ComputeRichardsonCoefficients(mu, point);
    const double x = LagrangeX(mu, point);
    const double re = x + mu, rm = std::abs(x - (1.0 - mu));
    EXPECT_NEAR(r.gamma, rm, kRoundOff);
    EXPECT_NEAR(r.c2, (1.0 - mu) / (re * re * re) + mu / (rm * rm * rm), kRoundOff);
    const double l2 = r.lambda * r.lambda;
    EXPECT_NEAR(l2 * l2 + (r.c2 - 2.0) * l2 - (r.c2 - 1.0) * (1.0 + 2.0 * r.c2), 0.0, kRoundOff);
    // y'' + 2 x' + (c2 - 1) y = 0 with x = -cos, y = k sin: -k l^2 + 2 l + (c2 - 1) k = 0.
    EXPECT_NEAR(-r.k * l2 + 2.0 * r.lambda + (r.c2 - 1.0) * r.k, 0.0, kRoundOff);
    EXPECT_NEAR(r.delta, l2 - r.c2, kRoundOff);
    // The amplitude constraint leaves the planar Lyapunov orbit (Az = 0) a finite Ax: the halo
    // family bifurcates from it.
    EXPECT_GT(-r.delta / r.l1, 0.0);
  }
}

TEST(HaloTest, BallisticJacobianMatchesCentralDifferences) {
  // Fourth-order differences at h = 1e-4: truncation ~h^4 times fifth derivatives of order 1e3
  // near L1 (~1e-13), round-off ~1e-16 / 1e-4 on terms of order 10.
  constexpr double kStep = 1e-4;
  constexpr double kDifferenceError = 1e-9;
  Vector6 x = PublishedTarget();
  x[1] = 0.03;  // off the symmetry plane, so that no entry vanishes by symmetry
  x[3] = -0.01;
  const Matrix6 a = BallisticJacobian(x, kPaperMu);
  for (int j = 0; j < 6; ++j) {
    const Vector6 column = testing::CentralDifference(
        [&](double h) {
          Vector6 p = x;
          p[j] += h;
          return BallisticDerivative(p, kPaperMu);
        },
        kStep);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a(i, j), column[i], kDifferenceError) << i << j;
  }
}

// The STM of the half-period crossing, and the derivative of the flow to a fixed time, against
// central differences of independent propagations without the STM.
TEST(HaloTest, StmMatchesCentralDifferencesOfTheFlow) {
  // RKF78 at 1e-13 leaves ~1e-13 of noise in each flow; divided by 12 h with h = 1e-5 that is
  // ~1e-9, and the STM's entries are of order 10-100 over half a period.
  constexpr double kStep = 1e-5;
  constexpr double kDifferenceError = 1e-6;
  const HaloCorrectorOptions options;
  const Vector6 x0 = PublishedTarget();
  std::string error;
  const auto crossing =
      NextCrossing(x0, kPublishedMu, 10.0, options.integrator, options.lu_km, &error);
  ASSERT_TRUE(crossing) << error;
  const double t = crossing->t;
  const Model model{Frame::kSynodic, kPublishedMu, options.lu_km, 0.0};
  for (int j = 0; j < 6; ++j) {
    const Vector6 column = testing::CentralDifference(
        [&](double h) {
          BallisticState y0;
          for (int i = 0; i < 6; ++i) y0[i] = x0[i];
          y0[j] += h;
          const auto run =
              Propagate(BallisticSystem{kPublishedMu}, model, y0, 0.0, t, options.integrator);
          EXPECT_TRUE(run.ok()) << run.Message();
          return Vector6(Eigen::Map<const Vector6>(run.y.data()));
        },
        kStep);
    for (int i = 0; i < 6; ++i) {
      EXPECT_TRUE(testing::NearRelative(crossing->stm(i, j), column[i], kDifferenceError))
          << "Phi(" << i << ", " << j << ") = " << crossing->stm(i, j) << ", differences "
          << column[i];
    }
  }
}

// Richardson's third-order guess against the published halo: at the Az that gives the published
// z0, x0 and vy0 agree to the expansion's accuracy. Its remainder is of fourth order in the
// amplitudes, and the in-plane amplitude of an Earth-Moon L1 halo is never small (Ax >= 0.1
// gamma at the bifurcation, ~0.015 LU), so third order is good to a few 1e-4 LU here (5.1e-4 and
// 1.1e-3 measured) and no better.
TEST(HaloTest, RichardsonGuessIsNearThePublishedHalo) {
  constexpr double kThirdOrderPosition = 1e-3;  // LU
  constexpr double kThirdOrderVelocity = 2e-3;  // LU/TU
  const double az = AzWithZ0(kPublishedMu, kPublishedZ0);
  const RichardsonHalo guess =
      RichardsonGuess(kPublishedMu, LagrangePoint::kL1, HaloBranch::kSouthern, az);
  EXPECT_NEAR(guess.initial[2], kPublishedZ0, 1e-15);
  std::printf("Richardson at Az %.1f km: x0 %+.3e, vy0 %+.3e from the published\n",
              az * 384405.0,
              guess.initial[0] - kPublishedX0,
              guess.initial[4] - kPublishedVy0);
  EXPECT_NEAR(guess.initial[0], kPublishedX0, kThirdOrderPosition);
  EXPECT_NEAR(guess.initial[4], kPublishedVy0, kThirdOrderVelocity);
  EXPECT_EQ(guess.initial[1], 0.0);
  EXPECT_EQ(guess.initial[3], 0.0);
  EXPECT_EQ(guess.initial[5], 0.0);
  // The Az of a ~1e4 km halo, in the units of the paper's cases.
  EXPECT_NEAR(az * 384405.0, 8.0e3, 1.5e3);
  // The northern guess is the mirror image in z = 0.
  const RichardsonHalo north =
      RichardsonGuess(kPublishedMu, LagrangePoint::kL1, HaloBranch::kNorthern, az);
  EXPECT_EQ(north.initial[2], -guess.initial[2]);
  EXPECT_EQ(north.initial[0], guess.initial[0]);
}

// From Richardson's guess with the published z0 held, the corrector lands on the published x0 and
// vy0, and its residuals fall quadratically.
TEST(HaloTest, CorrectorReachesThePublishedHaloQuadratically) {
  // x0 and vy0 are fixed by the half-period residual through a matrix of order 1-10: a residual
  // below 1e-11 fixes them to ~1e-12, and the published 16 digits hold ~1e-16.
  constexpr double kPublishedAgreement = 1e-10;
  // Newton: r_{k+1} <= C r_k^2, with C of the order of the second derivatives of the crossing
  // map over the first (about 3 measured), until the propagation's noise floor.
  constexpr double kQuadraticConstant = 30.0;
  constexpr double kNoiseFloor = 1e-12;
  const double az = AzWithZ0(kPublishedMu, kPublishedZ0);
  Vector6 guess =
      RichardsonGuess(kPublishedMu, LagrangePoint::kL1, HaloBranch::kSouthern, az).initial;
  guess[2] = kPublishedZ0;
  const HaloCorrection c = CorrectHalo(guess, kPublishedMu, HaloCorrectorOptions{});
  ASSERT_TRUE(c.summary.IsSolutionUsable()) << c.summary.BriefReport();
  std::printf("%s\n", c.summary.BriefReport().c_str());
  EXPECT_NEAR(c.orbit.initial()[0], kPublishedX0, kPublishedAgreement);
  EXPECT_NEAR(c.orbit.initial()[4], kPublishedVy0, kPublishedAgreement);
  EXPECT_EQ(c.orbit.initial()[2], kPublishedZ0);
  const std::vector<double>& r = c.summary.residuals;
  ASSERT_GE(r.size(), 4u) << "a third-order guess needs a few Newton steps";
  for (std::size_t k = 0; k + 1 < r.size(); ++k) {
    if (r[k + 1] < kNoiseFloor) break;
    EXPECT_LT(r[k + 1], kQuadraticConstant * r[k] * r[k]) << "step " << k;
  }
  EXPECT_LE(r.back(), HaloCorrectorOptions{}.tolerance);
}

// The published target is a halo with the published mu (converged as it is) and not quite one
// with the paper's (METHOD.md §5: vx ~ -3.6e-5 at the half period).
TEST(HaloTest, PublishedTargetIsPeriodicOnlyWithItsOwnMu) {
  constexpr double kPaperMuResidual = 3.6e-5;  // METHOD.md §5, printed to 2 digits
  constexpr double kPrinted = 0.05e-5;
  const HaloCorrection own = CorrectHalo(PublishedTarget(), kPublishedMu, HaloCorrectorOptions{});
  ASSERT_TRUE(own.summary.IsSolutionUsable()) << own.summary.BriefReport();
  EXPECT_EQ(own.summary.iterations, 0);
  const HaloCorrection paper = CorrectHalo(PublishedTarget(), kPaperMu, HaloCorrectorOptions{});
  ASSERT_TRUE(paper.summary.IsSolutionUsable()) << paper.summary.BriefReport();
  EXPECT_NEAR(paper.summary.residuals.front(), kPaperMuResidual, kPrinted);
  EXPECT_GE(paper.summary.iterations, 1);
}

class CorrectedHaloTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const HaloCorrection c = CorrectHalo(PublishedTarget(), kPaperMu, HaloCorrectorOptions{});
    ASSERT_TRUE(c.summary.IsSolutionUsable()) << c.summary.BriefReport();
    orbit_ = new HaloOrbit(c.orbit);
  }
  static void TearDownTestSuite() {
    delete orbit_;
    orbit_ = nullptr;
  }
  static HaloOrbit* orbit_;
};
HaloOrbit* CorrectedHaloTest::orbit_ = nullptr;

// An independent propagation (the core's DOPRI5, not the RKF78 that corrected it) of the corrected
// state returns to it after one period.
TEST_F(CorrectedHaloTest, ReturnsAfterOnePeriodUnderDopri5) {
  // DOPRI5 at 1e-14 over 2.75 TU: local errors ~1e-15, amplified ~1e3 by the orbit's instability.
  constexpr double kReturn = 1e-10;
  IntegratorOptions o = IntegratorOptions::WithTolerance(1e-14);
  o.stepper = StepperKind::kDopri5;
  BallisticState y0;
  for (int i = 0; i < 6; ++i) y0[i] = orbit_->initial()[i];
  const Model model{Frame::kSynodic, kPaperMu, 384405.0, 0.0};
  const auto run = Propagate(BallisticSystem{kPaperMu}, model, y0, 0.0, orbit_->period(), o);
  ASSERT_TRUE(run.ok()) << run.Message();
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(run.y[i] - y0[i]));
  std::printf("DOPRI5 one-period return: %.3e (period %.12f TU)\n", worst, orbit_->period());
  EXPECT_LT(worst, kReturn);
  EXPECT_LT(orbit_->return_error().lpNorm<Eigen::Infinity>(), kReturn);
}

TEST_F(CorrectedHaloTest, StateAtPhaseIsPeriodicAndConservesJacobi) {
  // The ballistic flow conserves C; RKF78 at 1e-13 over at most half a period keeps it to ~1e-13.
  constexpr double kJacobiDrift = 1e-11;
  // X_h(tau) and X_h(tau + T) reduce to the same propagation; X_h near T/2 from either side
  // joins to the integrator's tolerance times the ~30-fold growth over half a period.
  constexpr double kSamePhase = 1e-15;
  constexpr double kHalfPeriodJoin = 1e-10;
  const double t = orbit_->period();
  const double c0 = orbit_->jacobi();
  for (double f : {0.0, 0.1, 0.25, 0.49, 0.51, 0.75, 0.99}) {
    const auto x = orbit_->StateAt(f * t);
    ASSERT_TRUE(x);
    EXPECT_NEAR(JacobiConstant(*x, kPaperMu), c0, kJacobiDrift) << f;
    const auto again = orbit_->StateAt(f * t + 2.0 * t);
    const auto before = orbit_->StateAt(f * t - t);
    EXPECT_LT((*x - *again).lpNorm<Eigen::Infinity>(), kSamePhase) << f;
    EXPECT_LT((*x - *before).lpNorm<Eigen::Infinity>(), kSamePhase) << f;
  }
  EXPECT_EQ(*orbit_->StateAt(0.0), orbit_->initial());
  // The crossing at T/2 lies on y = 0 with vx = vz = 0 (the symmetry), reached forward and
  // backward alike.
  const Vector6 forward = *orbit_->StateAt(0.5 * t);
  const Vector6 backward = *orbit_->StateAt(std::nextafter(0.5 * t, t));
  EXPECT_LT((forward - backward).lpNorm<Eigen::Infinity>(), kHalfPeriodJoin);
  EXPECT_NEAR(forward[1], 0.0, kHalfPeriodJoin);
  EXPECT_NEAR(forward[3], 0.0, kHalfPeriodJoin);
  EXPECT_NEAR(forward[5], 0.0, kHalfPeriodJoin);
}

// The monodromy of a periodic orbit of a Hamiltonian system is symplectic: det 1, eigenvalues in
// reciprocal pairs, one pair at 1 (the flow direction and the family). Its stability index is
// METHOD.md §5's ~1e3.
TEST_F(CorrectedHaloTest, MonodromyIsSymplecticWithAStrongInstability) {
  // The monodromy's entries are up to ~1e3 and carry the propagation's 1e-13 times that growth.
  constexpr double kDeterminant = 1e-6;
  constexpr double kUnitPair = 1e-4;  // a pair at 1 splits as the square root of the error
  const Matrix6& m = orbit_->monodromy();
  EXPECT_NEAR(m.determinant(), 1.0, kDeterminant);
  const Eigen::EigenSolver<Matrix6> eigen(m, false);
  int near_one = 0;
  double largest = 0.0, smallest = 1e300;
  for (int i = 0; i < 6; ++i) {
    const std::complex<double> e = eigen.eigenvalues()[i];
    if (std::abs(e - 1.0) < kUnitPair) ++near_one;
    largest = std::max(largest, std::abs(e));
    smallest = std::min(smallest, std::abs(e));
  }
  EXPECT_EQ(near_one, 2);
  EXPECT_NEAR(largest * smallest, 1.0, kUnitPair);
  EXPECT_GT(orbit_->stability_index(), 500.0);
  EXPECT_LT(orbit_->stability_index(), 2000.0);
  // The monodromy is the STM to T: its flow column maps f(x0) to f(x0).
  const Vector6 f0 = BallisticDerivative(orbit_->initial(), kPaperMu);
  EXPECT_LT((m * f0 - f0).norm(), kUnitPair * f0.norm());
}

// Both ends of the amplitude range, about L1 and L2, north and south, correct from the guess with
// z0 held, and x0 held reaches the same orbit.
TEST(HaloTest, RichardsonGuessesCorrectAcrossTheRange) {
  constexpr double kSameOrbit = 1e-9;  // two converged corrections of one orbit
  for (LagrangePoint point : {LagrangePoint::kL1, LagrangePoint::kL2}) {
    const AmplitudeRange range = RichardsonAmplitudeRange(kPaperMu, point);
    for (double az : {range.lo, range.hi}) {
      for (HaloBranch branch : {HaloBranch::kNorthern, HaloBranch::kSouthern}) {
        SCOPED_TRACE(Format("%s %s az %g", ToString(point).data(), ToString(branch).data(), az));
        const RichardsonHalo guess = RichardsonGuess(kPaperMu, point, branch, az);
        HaloCorrectorOptions options;
        const HaloCorrection z0 = CorrectHalo(guess.initial, kPaperMu, options);
        ASSERT_TRUE(z0.summary.IsSolutionUsable()) << z0.summary.BriefReport();
        EXPECT_EQ(z0.orbit.initial()[2], guess.initial[2]);
        // The branch is the sign of the larger z excursion: at the reference crossing about L1,
        // half a period on about L2.
        const Vector6 half = *z0.orbit.StateAt(0.5 * z0.orbit.period());
        const double z_big = point == LagrangePoint::kL1 ? z0.orbit.initial()[2] : half[2];
        EXPECT_GT(std::abs(z_big),
                  std::abs(point == LagrangePoint::kL1 ? half[2] : guess.initial[2]));
        EXPECT_EQ(std::signbit(z_big), branch == HaloBranch::kSouthern);
        // Third order again: the period to a few 1e-3 of itself.
        EXPECT_NEAR(z0.orbit.period(), guess.period, 5e-3 * guess.period);
        options.hold = HaloHold::kX0;
        Vector6 start = guess.initial;
        start[0] = z0.orbit.initial()[0];
        const HaloCorrection x0 = CorrectHalo(start, kPaperMu, options);
        ASSERT_TRUE(x0.summary.IsSolutionUsable()) << x0.summary.BriefReport();
        EXPECT_EQ(x0.orbit.initial()[0], z0.orbit.initial()[0]);
        EXPECT_LT((x0.orbit.initial() - z0.orbit.initial()).lpNorm<Eigen::Infinity>(), kSameOrbit);
      }
    }
  }
}

// ---- bad input ----

TEST(HaloTest, AmplitudeOutsideTheRangeIsAnError) {
  const AmplitudeRange range = RichardsonAmplitudeRange(kPaperMu, LagrangePoint::kL1);
  for (double az : {0.0, -0.01, 0.5 * range.lo, 1.01 * range.hi, std::nan("")}) {
    EXPECT_THROW(RichardsonGuess(kPaperMu, LagrangePoint::kL1, HaloBranch::kSouthern, az),
                 std::invalid_argument)
        << az;
  }
  try {
    RichardsonGuess(kPaperMu, LagrangePoint::kL1, HaloBranch::kSouthern, 0.1);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "halo: az must be in [0.00301869, 0.0603737] LU for L1 (Az / gamma in [0.02, "
                 "0.4]), got 0.1");
  }
  EXPECT_THROW(RichardsonGuess(0.0, LagrangePoint::kL1, HaloBranch::kSouthern, 0.01),
               std::invalid_argument);
}

TEST(HaloTest, LagrangePointOtherThanL1OrL2IsAnError) {
  EXPECT_EQ(ParseLagrangePoint("L1", "lagrange"), LagrangePoint::kL1);
  EXPECT_EQ(ParseLagrangePoint("L2", "lagrange"), LagrangePoint::kL2);
  try {
    ParseLagrangePoint("L3", "--lagrange");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--lagrange must be L1 or L2 (the collinear points with halo families that lt3b "
                 "builds), got 'L3'");
  }
  EXPECT_THROW(ParseHaloBranch("east", "--branch"), InputError);
}

TEST(HaloTest, CorrectionThatDoesNotConvergeIsAStatus) {
  const Vector6 guess =
      RichardsonGuess(kPaperMu, LagrangePoint::kL1, HaloBranch::kSouthern, 0.03).initial;
  HaloCorrectorOptions options;
  options.max_iterations = 1;
  const HaloCorrection c = CorrectHalo(guess, kPaperMu, options);
  EXPECT_EQ(c.summary.status, HaloStatus::kNotConverged);
  EXPECT_FALSE(c.summary.IsSolutionUsable());
  EXPECT_EQ(c.summary.residuals.size(), 2u);
  // A start far from any halo: its crossing comes back to the Earth.
  Vector6 far = guess;
  far[4] = 0.6;
  const HaloCorrection lost = CorrectHalo(far, kPaperMu, HaloCorrectorOptions{});
  EXPECT_FALSE(lost.summary.IsSolutionUsable()) << lost.summary.BriefReport();
}

TEST(HaloTest, StartOffTheSymmetryPlaneIsAStatus) {
  Vector6 start = PublishedTarget();
  start[3] = 1e-6;
  const HaloCorrection c = CorrectHalo(start, kPaperMu, HaloCorrectorOptions{});
  EXPECT_EQ(c.summary.status, HaloStatus::kNotAPerpendicularCrossing);
  EXPECT_EQ(c.summary.BriefReport(),
            "the start is not a perpendicular y = 0 crossing (y, vx, vz = 0, 1e-06, 0 (each must "
            "be 0 within 1e-12))");
  HaloCorrectorOptions bad;
  bad.tolerance = -1.0;
  EXPECT_EQ(CorrectHalo(PublishedTarget(), kPaperMu, bad).summary.status,
            HaloStatus::kInvalidOptions);
  EXPECT_EQ(HaloSummary{}.BriefReport(), "not run (CorrectHalo was not called)");
}

}  // namespace
}  // namespace lt3b::cr3bp
