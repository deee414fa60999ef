#include "indirect/costate_estimate.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "cr3bp/case.h"
#include "tests/random_extremal.h"
#include "tests/test_util.h"

namespace lt3b::indirect {
namespace {

using lt3b::testing::NearRelative;

struct Extremal {
  StateCostate y0;
  cr3bp::Trajectory samples;  // the accepted steps of its RKF78 propagation
};

struct Fixture {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  MinTimeSystem system{c.engine(), c.mu};

  // RKF78 at 1e-13: the samples the estimate sees are as accurate as the tests can make them.
  MinTimePropagator Propagator() const {
    cr3bp::IntegratorOptions o;
    o.abs_tolerance = o.rel_tolerance = 1e-13;
    return MinTimePropagator(system, o, c.units.lu_km);
  }

  // The extremal from the perigee in a random costate direction (fixed seed) with lm(0) set so
  // that lm(tf) = 0, scaled so that H(0) = 0 with multiplier 1, for the first draw where that
  // needs a positive scale (want_positive) or a negative one, and the extremal reaches tf. With
  // stops > 0 the samples also include stops equally spaced times.
  Extremal Draw(std::uint64_t seed, double tf, bool want_positive, int stops = 0) const {
    const MinTimePropagator propagator = Propagator();
    const lt3b::testing::RandomExtremalStart start =
        lt3b::testing::DrawExtremalStart(seed, tf, want_positive, c.initial, system, propagator);
    Extremal e;
    e.y0 = start.y0;
    std::vector<double> stop_times;
    for (int i = 1; i <= stops; ++i) stop_times.push_back(tf * i / stops);
    propagator.Propagate(e.y0, 0.0, tf, &e.samples, stop_times);
    std::printf("seed %llu, draw %d: %zu samples, scale %.4g\n",
                static_cast<unsigned long long>(seed),
                start.draw,
                e.samples.size(),
                start.scale);
    return e;
  }
};

TEST(CostateEstimateTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(EstimateOptions{}.IsValid(&error)) << error;
  EstimateOptions bad;
  bad.min_refinement_gain = 1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "EstimateOptions::min_refinement_gain must be in [0, 1)");
  bad = EstimateOptions{};
  bad.propagation.abs_tolerance = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error,
            "EstimateOptions::propagation: IntegratorOptions::abs_tolerance must be > 0, got 0");
}

// Trapezoidal weights sum to the duration; the "most of the arc" angle is the time-weighted
// kMostOfArc quantile.
TEST(CostateEstimateTest, TimeWeightsAndAngleStatistics) {
  cr3bp::Trajectory t;
  for (double time : {1.0, 1.5, 2.5, 3.0, 3.125}) {
    t.samples.push_back({time, cr3bp::Vector6::Zero(), 1.0, cr3bp::Vector3::UnitX()});
  }
  const std::vector<double> w = TimeWeights(t);
  const std::vector<double> expected = {0.25, 0.75, 0.75, 0.3125, 0.0625};
  ASSERT_EQ(w.size(), expected.size());
  for (std::size_t k = 0; k < w.size(); ++k) EXPECT_DOUBLE_EQ(w[k], expected[k]) << k;
  // Sorted by angle the weights accumulate 0.25, 1, 1.75, 2.0625 (90 % of 2.125 is 1.9125).
  const std::vector<double> angles = {1.0, 2.0, 3.0, 4.0, 50.0};
  const AngleFit fit = AngleStatistics(t, angles);
  EXPECT_DOUBLE_EQ(fit.max_deg, 50.0);
  EXPECT_DOUBLE_EQ(fit.most_deg, 4.0);
  EXPECT_DOUBLE_EQ(
      fit.rms_deg,
      std::sqrt((0.25 * 1 + 0.75 * 4 + 0.75 * 9 + 0.3125 * 16 + 0.0625 * 2500) / 2.125));
}

// The recovery test: only the sampled state and thrust direction of a 1 TU extremal go in, and
// lambda(0) comes back to 1e-6 of |lambda|, with or without the extremal
// refinement. The path stages alone are limited to ~5e-9 by the quintic Hermite path (6e-11 of
// the Earth distance, growing to 3e-8 in lv over the arc) seen through the weakest costate
// direction, which the thrust history pins ~3e4 times less than the strongest; the refinement
// against the extremal itself removes the interpolation and reaches ~2e-10.
TEST(CostateEstimateTest, RecoversTheCostatesOfAnExtremal) {
  constexpr double kRecovery = 1e-6;
  constexpr double kTf = 1.0;
  const Fixture f;
  const Extremal e = f.Draw(2024, kTf, true);
  for (bool refine : {false, true}) {
    EstimateOptions options;
    options.refine = refine;
    const CostateGuess guess =
        EstimateCostates(e.samples, f.c.engine(), f.c.mu, f.c.units.lu_km, options);
    ASSERT_EQ(guess.status, EstimateStatus::kSuccess) << guess.message;
    const Costate expected = e.y0.tail<7>();
    const double error = (guess.lambda0 - expected).cwiseAbs().maxCoeff() / expected.norm();
    std::printf(
        "refine %d: max |error| / |lambda| = %.2e; path fit %.2e deg RMS, extremal fit "
        "%.2e deg RMS, %.2e deg max; eigenvalues %.2e, %.2e; %d iterations, kept %d\n",
        refine,
        error,
        guess.path_fit.rms_deg,
        guess.extremal_fit.rms_deg,
        guess.extremal_fit.max_deg,
        guess.fit_eigenvalue,
        guess.second_eigenvalue,
        guess.refinement_iterations,
        guess.refined);
    for (int i = 0; i < 7; ++i) {
      EXPECT_TRUE(NearRelative(guess.lambda0[i], expected[i], kRecovery, expected.norm()))
          << "lambda" << i << ": " << guess.lambda0[i] << " vs " << expected[i];
    }
    EXPECT_DOUBLE_EQ(guess.tf, kTf);
    // The guess satisfies H(0) = 0 by construction, and the unit form is the same point: both to
    // rounding of H's terms (each ~1 with the multiplier 1).
    constexpr double kRounding = 1e-12;
    StateCostate y0 = e.y0;
    y0.tail<7>() = guess.lambda0;
    EXPECT_NEAR(f.system.Hamiltonian(y0), 0.0, kRounding);
    const Eigen::Matrix<double, 8, 1> unit = guess.UnitForm();
    EXPECT_NEAR(unit.norm(), 1.0, kRounding);
    EXPECT_NEAR(unit[1] / unit[0], guess.lambda0[0], kRounding * expected.norm());
  }
}

// A history that is not an extremal's but near one: 1.8 TU of thrust along the inertial
// velocity from the GTO perigee (the classic near-optimal spiral). Measured: the extremal from
// the path stages is 8.7 deg RMS off the given thrust, the refined one 2.3 deg RMS and within
// 4.5 deg for 90 % of the time; the bounds leave a margin for other platforms' rounding.
TEST(CostateEstimateTest, SpiralIsFitToAFewDegreesAndTheRefinementPays) {
  constexpr double kTf = 1.8;
  constexpr double kRefinedRms = 3.0;   // deg
  constexpr double kRefinedMost = 6.0;  // deg, for kMostOfArc of the time
  const Fixture f;
  const ThrustLaw along_inertial_velocity = [](double, const State& x) -> cr3bp::Vector3 {
    const cr3bp::Vector3 r = x.head<3>();
    return (x.segment<3>(3) + cr3bp::Vector3::UnitZ().cross(r)).normalized();
  };
  State x0;
  x0 << f.c.initial, 1.0;
  cr3bp::Trajectory spiral;
  const StatePropagation run =
      MinTimePropagator(f.system, cr3bp::IntegratorOptions{}, f.c.units.lu_km)
          .PropagateState(x0, 0.0, kTf, along_inertial_velocity, &spiral);
  ASSERT_EQ(run.status, PropagationStatus::kReachedEnd);
  const CostateGuess guess = EstimateCostates(spiral, f.c.engine(), f.c.mu, f.c.units.lu_km);
  ASSERT_EQ(guess.status, EstimateStatus::kSuccess) << guess.message;
  std::printf("%s; %d iterations, cost %.3e -> %.3e\n",
              guess.message.c_str(),
              guess.refinement_iterations,
              guess.extremal_cost_before_refinement,
              guess.extremal_cost);
  EXPECT_TRUE(guess.refined);
  constexpr double kMinimumCostRatio = 2.0;  // measured 14
  EXPECT_LT(kMinimumCostRatio * guess.extremal_cost, guess.extremal_cost_before_refinement);
  EXPECT_LT(guess.extremal_fit.rms_deg, kRefinedRms);
  EXPECT_LT(guess.extremal_fit.most_deg, kRefinedMost);
}

// A guess no estimate produced says so: it must not read as a failed estimate of a bad path.
TEST(CostateEstimateTest, AGuessStartsNotRun) {
  const CostateGuess guess;
  EXPECT_EQ(guess.status, EstimateStatus::kNotRun);
  EXPECT_EQ(ToString(guess.status), "not run");
  EXPECT_EQ(guess.message, "EstimateCostates was not called");
}

TEST(CostateEstimateTest, InvalidTrajectoriesAreStatuses) {
  const Fixture f;
  cr3bp::Trajectory two;
  two.samples.resize(2);
  CostateGuess guess = EstimateCostates(two, f.c.engine(), f.c.mu, f.c.units.lu_km);
  EXPECT_EQ(guess.status, EstimateStatus::kInvalidTrajectory);
  EXPECT_EQ(guess.message, "the trajectory has 2 samples, at least 3 needed");

  const Extremal e = f.Draw(2024, 0.2, true);
  cr3bp::Trajectory coasting = e.samples;
  coasting.samples[5].thrust *= 0.5;
  guess = EstimateCostates(coasting, f.c.engine(), f.c.mu, f.c.units.lu_km);
  EXPECT_EQ(guess.status, EstimateStatus::kInvalidTrajectory);
  EXPECT_EQ(guess.message,
            "sample 5: |thrust| = 0.5, but the minimum-time control is full thrust (u = 1)");

  cr3bp::Trajectory backwards = e.samples;
  backwards.samples[3].t = backwards.samples[2].t;
  guess = EstimateCostates(backwards, f.c.engine(), f.c.mu, f.c.units.lu_km);
  EXPECT_EQ(guess.status, EstimateStatus::kInvalidTrajectory);
  EXPECT_EQ(guess.message, "sample 3: time is not increasing");
}

// A thrust history whose fitted costates need a negative scale for H(0) = 0 is the history of an
// extremal of the wrong sign of the multiplier, not of a minimum-time one.
TEST(CostateEstimateTest, NegativeScaleIsAStatus) {
  const Fixture f;
  const Extremal e = f.Draw(99, 0.3, false);
  const CostateGuess guess = EstimateCostates(e.samples, f.c.engine(), f.c.mu, f.c.units.lu_km);
  EXPECT_EQ(guess.status, EstimateStatus::kNegativeScale) << guess.message;
  EXPECT_NE(guess.message.find("H(0) = 0 needs the costate scale -"), std::string::npos)
      << guess.message;
}

// A very short arc turns the thrust too little to single out a costate direction.
TEST(CostateEstimateTest, ShortArcIsIllConditioned) {
  const Fixture f;
  const Extremal e = f.Draw(2024, 1e-5, true, 5);
  const CostateGuess guess = EstimateCostates(e.samples, f.c.engine(), f.c.mu, f.c.units.lu_km);
  std::printf("%s\n", guess.message.c_str());
  EXPECT_EQ(guess.status, EstimateStatus::kIllConditioned) << guess.message;
  EXPECT_NE(guess.message.find("the direction is not determined"), std::string::npos);
}

// The remaining statuses through their options: a condition limit the fit exceeds, and an
// extremal propagation that runs out of steps.
TEST(CostateEstimateTest, ConditionLimitAndExtremalFailureAreStatuses) {
  const Fixture f;
  const Extremal e = f.Draw(2024, 0.2, true);
  EstimateOptions options;
  options.max_condition = 1.5;
  CostateGuess guess = EstimateCostates(e.samples, f.c.engine(), f.c.mu, f.c.units.lu_km, options);
  EXPECT_EQ(guess.status, EstimateStatus::kRankDeficient) << guess.message;
  EXPECT_NE(guess.message.find("the samples do not determine lv(t)"), std::string::npos);

  options = EstimateOptions{};
  options.propagation.max_steps = 5;
  guess = EstimateCostates(e.samples, f.c.engine(), f.c.mu, f.c.units.lu_km, options);
  EXPECT_EQ(guess.status, EstimateStatus::kExtremalFailed) << guess.message;
  EXPECT_EQ(ToString(guess.status), "extremal propagation failed");
}

}  // namespace
}  // namespace lt3b::indirect
