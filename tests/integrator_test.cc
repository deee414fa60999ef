#include "cr3bp/integrator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/events.h"

namespace lt3b::cr3bp {
namespace {

using State7 = std::array<double, 7>;
using State6 = std::array<double, 6>;

// Event times are asked to 1e-12 TU; the propagations run at 1e-13, whose state error over a few
// Kepler periods stays below 1e-12 of the state.
constexpr double kEventTimeTolerance = 1e-12;
constexpr double kPropagationTolerance = 1e-13;

// The CR3BP with mu = 0 and no thrust: the two-body problem of a unit-GM Earth at the origin,
// seen from a frame turning at unit rate. The Earth distance does not depend on the frame, so its
// apsides fall at Kepler's times.
struct TwoBody {
  void operator()(const State7& x, State7& dx, double) const {
    const double alpha[3] = {1.0, 0.0, 0.0};
    SynodicDerivative(x.data(), alpha, 0.0, Engine{0.0, 1.0}, 0.0, dx.data());
  }
};

// An ellipse of semi-major axis a and eccentricity e, at true anomaly nu0 at t = 0 (the inertial
// and turning frames coincide then), in the turning frame.
struct Kepler {
  double a = 0.05;
  double e = 0.5;
  double nu0 = 1.0;

  double MeanMotion() const { return std::pow(a, -1.5); }
  double Period() const { return 2.0 * std::numbers::pi / MeanMotion(); }
  double MeanAnomaly0() const {
    const double E = 2.0 * std::atan(std::sqrt((1.0 - e) / (1.0 + e)) * std::tan(nu0 / 2.0));
    return E - e * std::sin(E);
  }
  // The k-th periapsis after t = 0 (k >= 1), and the apoapsis half a period later.
  double Periapsis(int k) const {
    return (2.0 * std::numbers::pi * k - MeanAnomaly0()) / MeanMotion();
  }
  State7 Initial() const {
    const double p = a * (1.0 - e * e);
    const double r = p / (1.0 + e * std::cos(nu0));
    const double x = r * std::cos(nu0), y = r * std::sin(nu0);
    const double s = std::sqrt(1.0 / p);
    const double vx = -s * std::sin(nu0), vy = s * (e + std::cos(nu0));
    // v_turning = v_inertial - omega x r, omega = +z.
    return {x, y, 0.0, vx + y, vy - x, 0.0, 1.0};
  }
};

const Model kTwoBodyModel{Frame::kSynodic, 0.0, 384405.0, 0.0};

TEST(IntegratorTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(IntegratorOptions{}.IsValid(&error)) << error;
  Event e = PlaneCrossingEvent(1, 0.0, EventDirection::kBoth);
  EXPECT_TRUE(e.IsValid(&error)) << error;
}

TEST(IntegratorTest, KeplerApsidesAtKeplersTimes) {
  const Kepler k;
  const std::vector<Event> events = {ApsisEvent(Primary::kEarth, Apsis::kPeriapsis, 0.0),
                                     ApsisEvent(Primary::kEarth, Apsis::kApoapsis, 0.0)};
  for (StepperKind stepper : {StepperKind::kRkf78, StepperKind::kDopri5}) {
    SCOPED_TRACE(std::string(ToString(stepper)));
    IntegratorOptions o = IntegratorOptions::WithTolerance(kPropagationTolerance);
    o.stepper = stepper;
    Watch<State7> watch;
    watch.events = events;
    const double t1 = 3.2 * k.Period();
    const auto run = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, t1, o, watch);
    ASSERT_EQ(run.status, PropagationStatus::kReachedEnd) << run.Message();
    // nu0 = 1 rad: the apoapsis comes first, then a periapsis, three of each by 3.2 periods.
    ASSERT_EQ(run.events.size(), 6u);
    for (int j = 0; j < 6; ++j) {
      const EventHit<State7>& hit = run.events[j];
      const bool periapsis = j % 2 == 1;
      EXPECT_EQ(hit.event, periapsis ? 0 : 1);
      EXPECT_EQ(hit.rising, periapsis);
      const int n = j / 2 + 1;
      const double expected = periapsis ? k.Periapsis(n) : k.Periapsis(n) - 0.5 * k.Period();
      EXPECT_NEAR(hit.t, expected, kEventTimeTolerance) << "event " << j;
      const double distance = std::hypot(hit.y[0], hit.y[1]);
      const double expected_distance = periapsis ? k.a * (1 - k.e) : k.a * (1 + k.e);
      EXPECT_NEAR(distance, expected_distance, 1e-12) << "event " << j;
    }
  }
}

// z'' = -1 from z = 0, z' = 1: z = t - t^2 / 2, a parabola that RKF78 integrates exactly and its
// cubic interpolant reproduces, so one step can hold several roots at known times.
struct Ballistic {
  void operator()(const State6& y, State6& dy, double) const {
    dy = {y[3], y[4], y[5], 0.0, 0.0, -1.0};
  }
};
const State6 kThrow = {0.0, 0.0, 0.0, 0.5, 0.0, 1.0};
const Model kNoModel{};

IntegratorOptions OneStep() {
  // The first trial step spans the whole interval, and the parabola has no error to reject it.
  IntegratorOptions o = IntegratorOptions::WithTolerance(1e-12);
  o.initial_step = 10.0;
  return o;
}

TEST(IntegratorTest, SeveralRootsInOneStepInTimeOrder) {
  // The plane z = 0.3 is crossed at 1 -+ sqrt(0.4), z = 0.1 at 1 -+ sqrt(0.8).
  const std::vector<Event> events = {PlaneCrossingEvent(2, 0.3, EventDirection::kBoth),
                                     PlaneCrossingEvent(2, 0.1, EventDirection::kBoth)};
  Watch<State6> watch;
  watch.events = events;
  const auto run = Propagate(Ballistic{}, kNoModel, kThrow, 0.0, 2.0, OneStep(), watch);
  ASSERT_EQ(run.status, PropagationStatus::kReachedEnd) << run.Message();
  EXPECT_EQ(run.steps, 1);
  ASSERT_EQ(run.events.size(), 4u);
  const double expected[4] = {
      1 - std::sqrt(0.8), 1 - std::sqrt(0.4), 1 + std::sqrt(0.4), 1 + std::sqrt(0.8)};
  const int which[4] = {1, 0, 0, 1};
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(run.events[j].t, expected[j], kEventTimeTolerance) << j;
    EXPECT_EQ(run.events[j].event, which[j]) << j;
    EXPECT_EQ(run.events[j].rising, j < 2) << j;
    EXPECT_NEAR(run.events[j].y[0], 0.5 * expected[j], 1e-12) << j;
  }
}

TEST(IntegratorTest, DirectionFiltersTheRoots) {
  for (EventDirection direction : {EventDirection::kRising, EventDirection::kFalling}) {
    const std::vector<Event> events = {PlaneCrossingEvent(2, 0.3, direction)};
    Watch<State6> watch;
    watch.events = events;
    const auto run = Propagate(Ballistic{}, kNoModel, kThrow, 0.0, 2.0, OneStep(), watch);
    ASSERT_EQ(run.events.size(), 1u);
    const bool rising = direction == EventDirection::kRising;
    EXPECT_EQ(run.events[0].rising, rising);
    EXPECT_NEAR(
        run.events[0].t, rising ? 1 - std::sqrt(0.4) : 1 + std::sqrt(0.4), kEventTimeTolerance);
  }
}

TEST(IntegratorTest, StopEventEndsThePropagationThere) {
  // The throw lands (z = 0, falling) at t = 2; a record event after it is never reached.
  const std::vector<Event> events = {
      PlaneCrossingEvent(2, 0.0, EventDirection::kFalling, EventAction::kStop),
      PlaneCrossingEvent(0, 1.2, EventDirection::kBoth)};
  Watch<State6> watch;
  watch.events = events;
  std::vector<double> observed;
  watch.observer = [&](double t, const State6&) { observed.push_back(t); };
  IntegratorOptions o = IntegratorOptions::WithTolerance(1e-12);
  o.initial_step = 0.1;
  const auto run = Propagate(Ballistic{}, kNoModel, kThrow, 0.0, 5.0, o, watch);
  ASSERT_EQ(run.status, PropagationStatus::kStoppedByEvent) << run.Message();
  EXPECT_NEAR(run.t_end, 2.0, kEventTimeTolerance);
  EXPECT_NEAR(run.y[2], 0.0, 1e-12);
  EXPECT_NEAR(run.y[0], 1.0, 1e-12);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].event, 0);
  EXPECT_EQ(observed.back(), run.t_end);
}

TEST(IntegratorTest, AnEventAtTheStartIsNotReported) {
  // z = 0 at t = 0 is the start; the landing at t = 2 is the only crossing.
  const std::vector<Event> events = {PlaneCrossingEvent(2, 0.0, EventDirection::kBoth)};
  Watch<State6> watch;
  watch.events = events;
  const auto run = Propagate(Ballistic{}, kNoModel, kThrow, 0.0, 3.0, OneStep(), watch);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_NEAR(run.events[0].t, 2.0, kEventTimeTolerance);
}

TEST(IntegratorTest, RefinementWithoutRateUsesTheSecant) {
  Event e = ApsisEvent(Primary::kEarth, Apsis::kPeriapsis, 0.0);
  e.rate = nullptr;
  const std::vector<Event> events = {e};
  const Kepler k;
  Watch<State7> watch;
  watch.events = events;
  const auto run = Propagate(TwoBody{},
                             kTwoBodyModel,
                             k.Initial(),
                             0.0,
                             1.1 * k.Period(),
                             IntegratorOptions::WithTolerance(kPropagationTolerance),
                             watch);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_NEAR(run.events[0].t, k.Periapsis(1), kEventTimeTolerance);
}

TEST(IntegratorTest, DenseSamplesDoNotChangeTheSteps) {
  const Kepler k;
  const IntegratorOptions o = IntegratorOptions::WithTolerance(kPropagationTolerance);
  const auto plain = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), o);
  std::vector<double> times;
  for (int i = 1; i < 1000; ++i) times.push_back(k.Period() * i / 1000.0);
  Watch<State7> watch;
  watch.sample_times = times;
  int seen = 0;
  watch.at_sample = [&](int, const State7&) { ++seen; };
  const auto sampled = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), o, watch);
  EXPECT_EQ(seen, 999);
  EXPECT_EQ(sampled.steps, plain.steps);
  EXPECT_EQ(sampled.y, plain.y);  // bit for bit
}

TEST(IntegratorTest, DenseSamplesOfAParabolaAreExact) {
  // Both interpolants reproduce a quadratic exactly: the samples are the closed form to
  // round-off, inside steps that span many samples.
  for (StepperKind stepper : {StepperKind::kRkf78, StepperKind::kDopri5}) {
    IntegratorOptions o = IntegratorOptions::WithTolerance(1e-12);
    o.stepper = stepper;
    o.initial_step = 0.3;
    std::vector<double> times;
    for (int i = 1; i < 100; ++i) times.push_back(0.02 * i);
    Watch<State6> watch;
    watch.sample_times = times;
    double worst = 0.0;
    watch.at_sample = [&](int i, const State6& y) {
      const double t = times[i];
      worst = std::max({worst,
                        std::abs(y[2] - (t - 0.5 * t * t)),
                        std::abs(y[0] - 0.5 * t),
                        std::abs(y[5] - (1.0 - t))});
    };
    const auto run = Propagate(Ballistic{}, kNoModel, kThrow, 0.0, 2.0, o, watch);
    ASSERT_TRUE(run.ok());
    EXPECT_LT(run.steps, 20);
    EXPECT_LT(worst, 1e-14) << ToString(stepper);
  }
}

TEST(IntegratorTest, StopTimesGiveExactStates) {
  const Kepler k;
  const IntegratorOptions o = IntegratorOptions::WithTolerance(kPropagationTolerance);
  const std::vector<double> stops = {0.25 * k.Period(), 0.5 * k.Period()};
  Watch<State7> watch;
  watch.stop_times = stops;
  std::vector<State7> at;
  watch.at_stop = [&](int, const State7& y) { at.push_back(y); };
  Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), o, watch);
  ASSERT_EQ(at.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    const auto direct = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, stops[j], o);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(at[j][i], direct.y[i], 1e-11) << j << " " << i;
  }
}

TEST(IntegratorTest, DopriAgreesWithRkf78) {
  const Kepler k;
  IntegratorOptions rkf = IntegratorOptions::WithTolerance(kPropagationTolerance);
  IntegratorOptions dopri = rkf;
  dopri.stepper = StepperKind::kDopri5;
  const auto a = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 2 * k.Period(), rkf);
  const auto b = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 2 * k.Period(), dopri);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.y[i], b.y[i], 1e-10) << i;
  EXPECT_GT(b.steps, 2 * a.steps);  // DOPRI5 pays its order in steps
}

// Each outcome, reached by a constructed case.
TEST(IntegratorTest, HitPrimaryAtTheGuardSphere) {
  // Released at rest in the inertial frame 0.02 LU from a unit-GM Earth: it falls straight in.
  const State7 y0 = {0.02, 0.0, 0.0, 0.0, -0.02, 0.0, 1.0};
  const auto run = Propagate(TwoBody{}, kTwoBodyModel, y0, 0.0, 1.0, IntegratorOptions{});
  EXPECT_EQ(run.status, PropagationStatus::kHitPrimary);
  EXPECT_NE(run.Message().find("the Earth"), std::string::npos) << run.Message();
  EXPECT_LT(std::hypot(run.y[0], run.y[1]), kTwoBodyModel.EarthGuardLu(IntegratorOptions{}));
}

TEST(IntegratorTest, GuardSpheresFollowTheCaseUnits) {
  // A case whose length unit is 10^6 km: the Earth's guard sphere (0.1 of 6378.137 km) is
  // 6.378e-4 LU there, where the paper's unit makes it 1.659e-3 LU.
  const Case paper = LoadCase("10N");
  std::string text = CaseToToml(paper);
  const std::string from = "lu_km = 384405.0";
  ASSERT_NE(text.find(from), std::string::npos) << text;
  text.replace(text.find(from), from.size(), "lu_km = 1000000.0");
  const Case other = ParseCaseToml(text, "other units");
  const IntegratorOptions o;
  const Model model{Frame::kSynodic, 0.0, other.units.lu_km, 0.0};
  const Model paper_model{Frame::kSynodic, 0.0, paper.units.lu_km, 0.0};
  EXPECT_DOUBLE_EQ(model.EarthGuardLu(o), 0.1 * kEarthRadiusKm / 1e6);
  // A radial fall goes past the paper's sphere and stops inside the case's own.
  const State7 y0 = {0.02, 0.0, 0.0, 0.0, -0.02, 0.0, 1.0};
  const auto run = Propagate(TwoBody{}, model, y0, 0.0, 1.0, o);
  ASSERT_EQ(run.status, PropagationStatus::kHitPrimary);
  const double r = std::hypot(run.y[0], run.y[1]);
  EXPECT_LT(r, model.EarthGuardLu(o));
  EXPECT_LT(model.EarthGuardLu(o), paper_model.EarthGuardLu(o));
}

struct NanAfterHalf {
  void operator()(const State6& y, State6& dy, double t) const {
    dy = {y[3], y[4], y[5], 0.0, 0.0, t > 0.5 ? std::nan("") : -1.0};
  }
};

TEST(IntegratorTest, NonFiniteState) {
  const auto run = Propagate(NanAfterHalf{}, kNoModel, kThrow, 0.0, 1.0, IntegratorOptions{});
  EXPECT_EQ(run.status, PropagationStatus::kNonFinite) << run.Message();
  EXPECT_LE(run.t_end, 1.0);
}

TEST(IntegratorTest, TooManySteps) {
  const Kepler k;
  IntegratorOptions o;
  o.max_steps = 3;
  const auto run = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), o);
  EXPECT_EQ(run.status, PropagationStatus::kTooManySteps);
  EXPECT_EQ(run.steps, 3);
}

struct Slow {
  void operator()(const State6& y, State6& dy, double t) const {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    Ballistic{}(y, dy, t);
  }
};

TEST(IntegratorTest, TimedOut) {
  IntegratorOptions o;
  o.max_wall_s = 0.05;
  o.initial_step = 1e-6;  // the parabola would otherwise finish in a few steps
  o.max_steps = 1000000;
  const auto run = Propagate(Slow{}, kNoModel, kThrow, 0.0, 1e3, o);
  EXPECT_EQ(run.status, PropagationStatus::kTimedOut) << run.Message();
}

TEST(IntegratorTest, PropellantExhaustedBeforeTheFirstStep) {
  const Kepler k;
  const Model model{Frame::kSynodic, 0.0, 384405.0, 0.5};  // the mass lasts 2 time units
  const auto run = Propagate(TwoBody{}, model, k.Initial(), 0.0, 2.0, IntegratorOptions{});
  EXPECT_EQ(run.status, PropagationStatus::kPropellantExhausted);
  EXPECT_EQ(run.steps, 0);
  EXPECT_EQ(run.t_end, 0.0);
}

TEST(IntegratorTest, InvalidCombinationsAreAStatus) {
  const Kepler k;
  IntegratorOptions bad;
  bad.abs_tolerance = 0.0;
  auto run = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 1.0, bad);
  EXPECT_EQ(run.status, PropagationStatus::kInvalidOptions);
  EXPECT_EQ(run.detail, "IntegratorOptions::abs_tolerance must be > 0, got 0");

  IntegratorOptions wrong_size;
  wrong_size.abs_tolerances = {1e-12, 1e-12};
  run = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 1.0, wrong_size);
  EXPECT_EQ(run.detail, "IntegratorOptions::abs_tolerances has 2 entries for 7 components");

  Event no_value;
  no_value.name = "empty";
  const std::vector<Event> events = {no_value};
  Watch<State7> watch;
  watch.events = events;
  run = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 1.0, IntegratorOptions{}, watch);
  EXPECT_EQ(run.status, PropagationStatus::kInvalidOptions);
  EXPECT_EQ(run.detail, "Watch::events[0]: Event 'empty': value must be set");

  const std::vector<double> backwards = {0.5, 0.2};
  Watch<State7> stops;
  stops.stop_times = backwards;
  run = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 1.0, IntegratorOptions{}, stops);
  EXPECT_EQ(run.detail, "Watch::stop_times must be finite and run from t0 toward t1");

  Event zero_tolerance = PlaneCrossingEvent(1, 0.0, EventDirection::kBoth);
  zero_tolerance.time_tolerance = 0.0;
  std::string error;
  EXPECT_FALSE(zero_tolerance.IsValid(&error));
  EXPECT_EQ(error,
            "Event 'y = 0': time_tolerance must be > 0 (infinity: the interpolant's root), got 0");
}

TEST(IntegratorTest, PerComponentTolerancesMatchTheScalarOnesWhenEqual) {
  const Kepler k;
  const IntegratorOptions scalar = IntegratorOptions::WithTolerance(1e-11);
  IntegratorOptions each = scalar;
  each.abs_tolerances.assign(7, 1e-11);
  const auto a = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), scalar);
  const auto b = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), each);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.steps, b.steps);
  // Loosening the mass alone, which does not move, changes nothing; loosening positions and
  // velocities takes fewer steps.
  each.abs_tolerances.back() = 1e-3;
  const auto c = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), each);
  EXPECT_EQ(c.y, a.y);
  each.abs_tolerances = {1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-11};
  const auto d = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, k.Period(), each);
  EXPECT_LT(d.steps, a.steps);
}

TEST(IntegratorTest, BackwardPropagationReturns) {
  const Kepler k;
  const IntegratorOptions o = IntegratorOptions::WithTolerance(kPropagationTolerance);
  const auto forward = Propagate(TwoBody{}, kTwoBodyModel, k.Initial(), 0.0, 0.7 * k.Period(), o);
  const auto back = Propagate(TwoBody{}, kTwoBodyModel, forward.y, 0.7 * k.Period(), 0.0, o);
  ASSERT_TRUE(back.ok());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(back.y[i], k.Initial()[i], 1e-10) << i;
}

}  // namespace
}  // namespace lt3b::cr3bp
