#include "approx/polar_propagator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/odeint.h"
#include "tests/test_util.h"

namespace lt3b::approx {
namespace {

using lt3b::testing::CentralDifference;
using lt3b::testing::NearRelative;

struct Fixture {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  PolarState x0;
  FourierLaw law{3, 4};
  Fixture() {
    x0.head<6>() = cr3bp::SynodicToPolar(c.initial, c.mu);
    x0[6] = 1.0;
    // Near-tangential thrust with some variation in every coefficient.
    const std::vector<double> coefficients = {0.2,
                                              0.1,
                                              -0.05,
                                              0.03,
                                              0.08,
                                              -0.02,
                                              0.04,
                                              3.0,
                                              0.1,
                                              -0.1,
                                              0.05,
                                              0.02,
                                              0.07,
                                              -0.03,
                                              0.01,
                                              0.02,
                                              -0.04};
    law.SetCoefficients(coefficients.data());
  }
  PolarPropagator Propagator(double tolerance) const {
    return PolarPropagator(c.engine(), c.mu, c.units.lu_km, PolarIntegratorOptions(tolerance));
  }
};

TEST(PolarPropagatorTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(PolarIntegratorOptions(1e-12).IsValid(&error)) << error;
}

// The sensitivities of the variational equations against fourth-order central differences of the
// terminal state. Arc of 0.5 TU at 1e-13; step 1e-3: truncation ~1e-12 relative, while the
// adaptive step sequence, which differs between the shifted runs, adds ~1e-13 x steps / h ~ 1e-8.
TEST(PolarPropagatorTest, SensitivitiesMatchCentralDifferences) {
  constexpr double kStep = 1e-3;
  constexpr double kAgreement = 1e-6;
  const Fixture f;
  const PolarPropagator propagator = f.Propagator(1e-13);
  const double tf = 0.5;
  const PolarPropagation base = propagator.Propagate(f.law, tf, f.x0, true);
  ASSERT_EQ(base.status, PropagationStatus::kReachedEnd);
  const int p = 1 + f.law.size();
  ASSERT_EQ(base.sensitivity.cols(), p);
  const std::vector<double> coefficients = f.law.Coefficients();
  for (int k = 0; k < p; ++k) {
    auto at = [&](double h) {
      double t = tf;
      std::vector<double> c = coefficients;
      (k == 0 ? t : c[k - 1]) += h;
      FourierLaw law = f.law;
      law.SetCoefficients(c.data());
      return propagator.Propagate(law, t, f.x0, false).final_state;
    };
    const PolarState fd = CentralDifference(at, kStep);
    const double scale = fd.cwiseAbs().maxCoeff();
    for (int i = 0; i < 7; ++i) {
      EXPECT_TRUE(NearRelative(base.sensitivity(i, k), fd[i], kAgreement, scale))
          << "d x" << i << " / d p" << k << ": " << base.sensitivity(i, k) << " vs " << fd[i];
    }
  }
}

// Perigee gradients against central differences of the located perigee distance, at the last
// perigee of a 1 TU arc, where the law has had time to move it.
TEST(PolarPropagatorTest, PerigeeGradientsMatchCentralDifferences) {
  constexpr double kStep = 1e-3;
  // The perigee is found on a cubic interpolant of each step, good to ~1e-11 LU at 1e-13; its
  // difference quotient is good to ~1e-8 absolute, 1e-4 of the largest gradient entry.
  constexpr double kAgreement = 1e-4;
  const Fixture f;
  const PolarPropagator propagator = f.Propagator(1e-13);
  const double tf = 1.0;
  const PolarPropagation base = propagator.Propagate(f.law, tf, f.x0, true);
  ASSERT_GE(base.perigees.size(), 2u);
  const std::size_t which = base.perigees.size() - 1;
  const double scale = base.perigees[which].gradient.cwiseAbs().maxCoeff();
  const std::vector<double> coefficients = f.law.Coefficients();
  for (int k : {0, 1, 5, 9}) {
    auto at = [&](double h) {
      double t = tf;
      std::vector<double> c = coefficients;
      (k == 0 ? t : c[k - 1]) += h;
      FourierLaw law = f.law;
      law.SetCoefficients(c.data());
      return propagator.Propagate(law, t, f.x0, false).perigees.at(which).distance;
    };
    const double fd = CentralDifference(at, kStep);
    EXPECT_TRUE(NearRelative(base.perigees[which].gradient[k], fd, kAgreement, scale))
        << "parameter " << k << ": " << base.perigees[which].gradient[k] << " vs " << fd;
  }
}

// RKF78 is of order 7: halving the tolerance exponent from 1e-8 to 1e-12 must shrink the error
// against a 1e-14 reference by orders of magnitude; the 1e-12 run is within 1e-10 of it.
TEST(PolarPropagatorTest, TighterToleranceConvergesToTheReference) {
  const Fixture f;
  const double tf = 1.8;
  const PolarState reference = f.Propagator(1e-14).Propagate(f.law, tf, f.x0, false).final_state;
  const double loose =
      (f.Propagator(1e-8).Propagate(f.law, tf, f.x0, false).final_state - reference)
          .cwiseAbs()
          .maxCoeff();
  const double tight =
      (f.Propagator(1e-12).Propagate(f.law, tf, f.x0, false).final_state - reference)
          .cwiseAbs()
          .maxCoeff();
  EXPECT_LT(tight, 1e-10);
  EXPECT_LT(tight, 1e-2 * loose);
}

// The propagator evaluates the law once per distinct stage time and reuses it; the reference here
// evaluates it afresh in every right-hand side (eq. 28 scaled by tf in s = t / tf), both RKF78 at
// 1e-13 over 1.8 TU. Measured: equal to the bit, since the steps are the same; the tolerance is
// each run's own truncation error (measured ~1e-12 against a long-double RKF78 run), which
// would show if the last step were cut differently.
TEST(PolarPropagatorTest, MatchesEq28WithTheLawEvaluatedAtEveryStage) {
  constexpr double kAgreement = 1e-11;
  const Fixture f;
  const double tf = 1.8;
  const PolarPropagation p = f.Propagator(1e-13).Propagate(f.law, tf, f.x0, false);
  ASSERT_EQ(p.status, PropagationStatus::kReachedEnd);
  using State = std::array<double, 7>;
  State x;
  for (int i = 0; i < 7; ++i) x[i] = f.x0[i];
  const cr3bp::Engine engine = f.c.engine();
  boost::numeric::odeint::integrate_adaptive(
      boost::numeric::odeint::make_controlled(
          1e-13, 1e-13, boost::numeric::odeint::runge_kutta_fehlberg78<State>()),
      [&](const State& y, State& dyds, double s) {
        const double phase = std::numbers::pi * s;
        cr3bp::PolarDerivative(y.data(),
                               f.law.delta.Value(phase),
                               f.law.phi.Value(phase),
                               1.0,
                               engine,
                               f.c.mu,
                               dyds.data());
        for (double& v : dyds) v *= tf;
      },
      x,
      0.0,
      1.0,
      1e-5);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(p.final_state[i], x[i], kAgreement) << i;
}

// The swarm's fixed-step regularised propagation is a convergent eighth-order method: against
// the adaptive one at 1e-14 over 1.8 TU (4.6 turns of the fixture's law), its end point error
// falls by at least 2^6 from 8 to 16 steps per revolution and again to 32 (an order-8 method
// gives 2^8 once the steps are small; the margin covers the pre-asymptotic range), and at the
// swarm's 16 it is within 1e-4 of the reference: 500 times below the swarm's dead zone (zeta
// 5e-2). Its mass is the linear law's, and its perigees those the adaptive run locates.
TEST(PolarPropagatorTest, RegularizedFixedStepsConvergeToTheAdaptiveReference) {
  const Fixture f;
  const double tf = 1.8;
  const PolarPropagation reference = f.Propagator(1e-14).Propagate(f.law, tf, f.x0, false);
  ASSERT_EQ(reference.status, PropagationStatus::kReachedEnd);
  const PolarPropagator propagator = f.Propagator(1e-7);
  std::vector<double> errors;
  for (const int k : {8, 16, 32}) {
    const PolarPropagation r = propagator.PropagateRegularized(f.law, tf, f.x0, k);
    ASSERT_EQ(r.status, PropagationStatus::kReachedEnd) << k;
    EXPECT_EQ(r.t_end, tf);
    errors.push_back((r.final_state - reference.final_state).cwiseAbs().maxCoeff());
    EXPECT_NEAR(r.final_state[6], 1.0 - f.c.engine().MassFlow() * tf, 1e-13) << k;
    if (k == 16) {
      EXPECT_LT(errors.back(), 1e-4);
      ASSERT_EQ(r.perigees.size(), reference.perigees.size());
      for (std::size_t i = 0; i < r.perigees.size(); ++i) {
        EXPECT_NEAR(r.perigees[i].distance, reference.perigees[i].distance, 1e-6) << i;
        EXPECT_NEAR(r.perigees[i].t, reference.perigees[i].t, 1e-3) << i;
      }
      EXPECT_NEAR(r.min_earth_distance, reference.min_earth_distance, 1e-6);
    }
  }
  EXPECT_LT(errors[1], errors[0] / 64.0);
  EXPECT_LT(errors[2], errors[1] / 64.0);
}

// The statuses the swarm's penalty relies on, as the adaptive propagation gives them.
TEST(PolarPropagatorTest, RegularizedPropagationReportsTheSameFailures) {
  const Fixture f;
  const PolarPropagator propagator = f.Propagator(1e-7);
  FourierLaw law(0, 0);
  const std::vector<double> inward = {-std::numbers::pi, std::numbers::pi};  // delta = -pi/2
  law.SetCoefficients(inward.data());
  PolarState x0 = f.x0;
  x0[4] = 0.0;
  x0[3] = -1.0;
  EXPECT_EQ(propagator.PropagateRegularized(law, 1.0, x0, 16).status,
            PropagationStatus::kHitPrimary);
  const double burnout = 1.0 / f.c.engine().MassFlow();
  EXPECT_EQ(propagator.PropagateRegularized(f.law, 1.01 * burnout, f.x0, 16).status,
            PropagationStatus::kPropellantExhausted);
  EXPECT_EQ(propagator.PropagateRegularized(f.law, 1.8, f.x0, 0).status,
            PropagationStatus::kInvalidOptions);
}

// Mass in the state follows m = 1 - (tmax/c) t exactly (METHOD.md §2).
TEST(PolarPropagatorTest, MassFollowsTheLinearLaw) {
  const Fixture f;
  const PolarPropagation r = f.Propagator(1e-12).Propagate(f.law, 1.3, f.x0, false);
  EXPECT_NEAR(r.final_state[6], 1.0 - f.c.engine().MassFlow() * 1.3, 1e-13);
}

// Aimed at the Earth's centre, the propagation stops with a status instead of integrating through
// the singularity.
TEST(PolarPropagatorTest, DiveIntoTheEarthIsAStatusNotACrash) {
  const Fixture f;
  FourierLaw law(0, 0);
  const std::vector<double> inward = {-std::numbers::pi, std::numbers::pi};  // delta = -pi/2
  law.SetCoefficients(inward.data());
  PolarState x0 = f.x0;
  x0[4] = 0.0;  // no angular rate: the radial thrust and gravity pull straight in
  x0[3] = -1.0;
  const PolarPropagation r = f.Propagator(1e-10).Propagate(law, 1.0, x0, false);
  EXPECT_EQ(r.status, PropagationStatus::kHitPrimary) << ToString(r.status);
  EXPECT_LT(r.t_end, 1.0);
}

TEST(PolarPropagatorTest, StepGuardStopsTheIntegration) {
  const Fixture f;
  cr3bp::IntegratorOptions o = PolarIntegratorOptions(1e-12);
  o.max_steps = 10;
  const PolarPropagator propagator(f.c.engine(), f.c.mu, f.c.units.lu_km, o);
  const PolarPropagation r = propagator.Propagate(f.law, 1.8, f.x0, false);
  EXPECT_EQ(r.status, PropagationStatus::kTooManySteps);
  EXPECT_EQ(r.steps, 10);
}

// m = m0 - (tmax/c) t under always-on thrust reaches 0 at m0 c/tmax (11.7468 TU for 10 N from
// m0 = 1, METHOD.md §1): a tf past it is refused before the first step, where it used to be
// integrated through m = 0 to a negative mass.
TEST(PolarPropagatorTest, TimePastThePropellantIsAStatus) {
  const Fixture f;
  const PolarPropagator propagator = f.Propagator(1e-9);
  const double burnout = 1.0 / f.c.engine().MassFlow();
  EXPECT_NEAR(burnout, 11.7468, 1e-4);
  PolarState half = f.x0;
  half[6] = 0.5;
  for (const auto& [x0, tf] :
       {std::pair{f.x0, burnout * 1.001}, std::pair{half, 0.5 * burnout * 1.001}}) {
    const PolarPropagation r = propagator.Propagate(f.law, tf, x0, true);
    EXPECT_EQ(r.status, PropagationStatus::kPropellantExhausted) << tf;
    EXPECT_EQ(r.steps, 0);
    EXPECT_EQ(r.t_end, 0.0);
    EXPECT_EQ(r.final_state, x0);
  }
  EXPECT_EQ(ToString(PropagationStatus::kPropellantExhausted), "propellant exhausted");
  // Before it, the integration runs, and the mass falls linearly (RKF78 is exact on it; measured
  // 1e-15 from the closed form).
  constexpr double kRoundOff = 1e-14;
  const PolarPropagation r = propagator.Propagate(f.law, 1.8, half, false);
  ASSERT_EQ(r.status, PropagationStatus::kReachedEnd) << ToString(r.status);
  EXPECT_NEAR(r.final_state[6], 0.5 - f.c.engine().MassFlow() * 1.8, kRoundOff);
}

// On its own grid a propagation is repeated to round-off: the grid holds every accepted step's end
// and the controller's steps are the fixed-step formula.
TEST(PolarPropagatorTest, PropagationOnItsOwnGridIsRepeated) {
  const Fixture f;
  const PolarPropagator propagator = f.Propagator(1e-9);
  const PolarPropagation base = propagator.Propagate(f.law, 1.0, f.x0, true);
  ASSERT_EQ(base.status, PropagationStatus::kReachedEnd);
  ASSERT_EQ(base.grid.size(), static_cast<std::size_t>(base.steps));
  EXPECT_EQ(base.grid.back(), 1.0);
  const PolarPropagation again = propagator.PropagateOnGrid(f.law, 1.0, f.x0, true, base.grid);
  ASSERT_EQ(again.status, PropagationStatus::kReachedEnd);
  EXPECT_EQ(again.rejected_steps, 0);
  EXPECT_EQ(again.grid, base.grid);
  // Round-off only, though not bit for bit (measured 4e-12 relative on sensitivities of ~1).
  constexpr double kRoundOff = 1e-10;
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(NearRelative(again.final_state[i], base.final_state[i], kRoundOff)) << i;
    for (int k = 0; k < base.sensitivity.cols(); ++k) {
      EXPECT_TRUE(NearRelative(again.sensitivity(i, k), base.sensitivity(i, k), kRoundOff))
          << i << ", " << k;
    }
  }
  EXPECT_EQ(propagator.PropagateOnGrid(f.law, 1.0, f.x0, true, {0.5, 0.4, 1.0}).status,
            PropagationStatus::kInvalidOptions);
}

// What the polish's Hessian relies on: a forward difference of the sensitivities between two laws
// on one coarse (1e-9) grid is as good as the same difference at 1e-13, since the coarse grid's
// truncation error is nearly the same on both sides. Reference: fourth-order central differences
// of 1e-13 sensitivities with step 1e-3 (noise ~1e-13 x steps / h ~ 1e-8).
TEST(PolarPropagatorTest, DifferencesOnOneCoarseGridGiveTheDerivative) {
  constexpr double kStep = 1e-5;  // the polish's hessian_step
  constexpr double kReferenceStep = 1e-3;
  constexpr double kTruncation = 2e-4;  // of a forward difference, ~h relative (measured 1.2e-4)
  constexpr double kGridShare = 1e-5;   // what the coarse grid adds (measured <= 6e-6)
  const Fixture f;
  const PolarPropagator coarse = f.Propagator(1e-9);
  const PolarPropagator fine = f.Propagator(1e-13);
  const double tf = 1.0;
  const std::vector<double> coefficients = f.law.Coefficients();
  for (const int k : {0, 3, 12}) {  // tf, a harmonic of delta, one of phi
    auto at = [&](double h, const PolarPropagator& propagator, const std::vector<double>* grid) {
      double t = tf;
      std::vector<double> c = coefficients;
      (k == 0 ? t : c[k - 1]) += h;
      FourierLaw law = f.law;
      law.SetCoefficients(c.data());
      return grid != nullptr ? propagator.PropagateOnGrid(law, t, f.x0, true, *grid)
                             : propagator.Propagate(law, t, f.x0, true);
    };
    auto forward_difference = [&](const PolarPropagator& propagator) {
      const PolarPropagation base = propagator.Propagate(f.law, tf, f.x0, true);
      return Eigen::MatrixXd((at(kStep, propagator, &base.grid).sensitivity - base.sensitivity) /
                             kStep);
    };
    const Eigen::MatrixXd on_coarse = forward_difference(coarse);
    const Eigen::MatrixXd on_fine = forward_difference(fine);
    const Eigen::MatrixXd reference = CentralDifference(
        [&](double h) { return Eigen::MatrixXd(at(h, fine, nullptr).sensitivity); },
        kReferenceStep);
    const double scale = reference.cwiseAbs().maxCoeff();
    EXPECT_LT((on_coarse - reference).cwiseAbs().maxCoeff(), kTruncation * scale) << k;
    EXPECT_LT((on_coarse - on_fine).cwiseAbs().maxCoeff(), kGridShare * scale) << k;
  }
}

// Every accepted step is a sample, in synodic form, consistent with the polar state.
TEST(PolarPropagatorTest, SamplesAreSynodicAndEndAtTf) {
  const Fixture f;
  cr3bp::Trajectory trajectory;
  const PolarPropagation r = f.Propagator(1e-10).Propagate(f.law, 1.0, f.x0, false, &trajectory);
  ASSERT_EQ(trajectory.size(), static_cast<std::size_t>(r.steps + 1));
  EXPECT_EQ(trajectory.back().t, 1.0);
  Eigen::Matrix<double, 6, 1> polar = r.final_state.head<6>();
  EXPECT_LT((trajectory.back().state - cr3bp::PolarToSynodic(polar, f.c.mu)).norm(), 1e-15);
  EXPECT_NEAR(trajectory.back().thrust.norm(), 1.0, 1e-14);
}

}  // namespace
}  // namespace lt3b::approx
