#include "indirect/min_time_system.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/odeint.h"
#include "tests/test_util.h"

namespace lt3b::indirect {
namespace {

using lt3b::testing::CentralDifference;
using lt3b::testing::NearRelative;

struct Fixture {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  MinTimeSystem system{c.engine(), c.mu};

  MinTimePropagator Propagator(double tolerance) const {
    cr3bp::IntegratorOptions o;
    o.abs_tolerance = o.rel_tolerance = tolerance;
    return MinTimePropagator(system, o, c.units.lu_km);
  }
  // The case's initial state (GTO perigee) or target (halo), with mass fraction m.
  static State WithMass(const cr3bp::Vector6& synodic, double m) {
    State x;
    x << synodic, m;
    return x;
  }
};

// A costate direction drawn from a fixed-seed engine, lm > 0 as on a minimum-time arc.
Costate RandomDirection(std::mt19937_64& engine) {
  std::normal_distribution<double> normal;
  Costate l;
  for (double& v : l) v = normal(engine);
  l[6] = std::abs(l[6]);
  return l.normalized();
}

// x with the costate direction scaled by s > 0 so that H = 0 (multiplier 1); false when the scale
// that H = 0 needs is not positive.
bool ScaleToZeroHamiltonian(const MinTimeSystem& system,
                            const State& x,
                            const Costate& direction,
                            StateCostate* y) {
  *y << x, direction;
  const double k = system.Hamiltonian(*y) - system.lambda0();  // H = s k + lambda0
  if (!(k < 0.0)) return false;
  y->tail<7>() *= -system.lambda0() / k;
  return true;
}

// The perigee state with the first direction from engine whose H = 0 scale is positive.
StateCostate DrawPerigeeExtremalStart(const MinTimeSystem& system,
                                      const cr3bp::Case& c,
                                      std::mt19937_64& engine) {
  StateCostate y;
  while (!ScaleToZeroHamiltonian(
      system, Fixture::WithMass(c.initial, 1.0), RandomDirection(engine), &y)) {
  }
  return y;
}

// test_util's CentralDifference returns whatever its arithmetic yields; on Eigen vectors that is
// an expression template referring to temporaries that die inside it, so vector-valued functions
// are differentiated through this eagerly evaluated wrapper.
struct Eager {
  StateCostate v;
};
Eager operator-(const Eager& a, const Eager& b) { return {a.v - b.v}; }
Eager operator*(double s, const Eager& a) { return {s * a.v}; }
Eager operator/(const Eager& a, double s) { return {a.v / s}; }

// Test points: the perigee (the stiffest place on the transfer) and the halo target.
std::vector<StateCostate> TestPoints(const Fixture& f) {
  std::mt19937_64 engine(20240613);
  std::vector<StateCostate> points;
  for (const State& x :
       {Fixture::WithMass(f.c.initial, 1.0), Fixture::WithMass(f.c.target, 0.85)}) {
    StateCostate y;
    y << x, RandomDirection(engine);
    points.push_back(y);
  }
  return points;
}

// Steps for central differences of component i of y, 1e-4 of the size of its block: positions
// relative to the distance from the Earth (0.018 LU at perigee), velocity, mass, lr, lv and lm
// relative to their norms, so that a zero component (z = 0 on the planar GTO) gets a real step.
double DifferenceStep(const StateCostate& y, int i, double mu) {
  constexpr double kRelativeStep = 1e-4;
  if (i < 3) return kRelativeStep * cr3bp::EarthDistance(y.head<3>(), mu);
  const int block_start = i < 6 ? 3 : i == 6 ? 6 : i < kLv ? kLr : i < kLm ? kLv : kLm;
  const int block_size = (i == 6 || i == kLm) ? 1 : 3;
  return kRelativeStep * y.segment(block_start, block_size).norm();
}

TEST(MinTimeSystemTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(cr3bp::IntegratorOptions{}.IsValid(&error)) << error;
  cr3bp::IntegratorOptions bad;
  bad.rel_tolerance = -1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "IntegratorOptions::rel_tolerance must be finite and >= 0, got -1");
  bad = cr3bp::IntegratorOptions{};
  bad.max_steps = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "IntegratorOptions::max_steps must be >= 1, got 0");
}

// Pontryagin's canonical equations: x' = dH/dlambda and lambda' = -dH/dx, where H is minimised
// over alpha (so its partials with alpha held fixed equal the total ones). Fourth-order central
// differences of H with steps of 1e-4 of each scale: truncation ~1e-16, rounding ~1e-12 of the
// largest term of H over the step.
TEST(MinTimeSystemTest, CanonicalEquationsAreTheGradientsOfH) {
  constexpr double kAgreement = 1e-8;
  const Fixture f;
  for (const StateCostate& y : TestPoints(f)) {
    const StateCostate dy = f.system.Derivative(y);
    const double scale = dy.cwiseAbs().maxCoeff();
    for (int i = 0; i < kStateCostateSize; ++i) {
      const double dh = CentralDifference(
          [&](double h) {
            StateCostate shifted = y;
            shifted[i] += h;
            return f.system.Hamiltonian(shifted);
          },
          DifferenceStep(y, i, f.c.mu));
      // i < 7: dH/dx_i = -lambda_i'; i >= 7: dH/dlambda_{i-7} = x_{i-7}'.
      const double expected = i < 7 ? -dy[i + 7] : dy[i - 7];
      EXPECT_TRUE(NearRelative(dh, expected, kAgreement, scale))
          << "component " << i << ": dH " << dh << " vs " << expected;
    }
  }
}

// The Jet Jacobian against fourth-order central differences of the right-hand side, same steps.
TEST(MinTimeSystemTest, JacobianMatchesCentralDifferences) {
  constexpr double kAgreement = 1e-8;
  const Fixture f;
  for (const StateCostate& y : TestPoints(f)) {
    const Matrix14 jacobian = f.system.Jacobian(y);
    for (int j = 0; j < kStateCostateSize; ++j) {
      const StateCostate fd = CentralDifference(
                                  [&](double h) {
                                    StateCostate shifted = y;
                                    shifted[j] += h;
                                    return Eager{f.system.Derivative(shifted)};
                                  },
                                  DifferenceStep(y, j, f.c.mu))
                                  .v;
      const double scale = std::max(fd.cwiseAbs().maxCoeff(), 1e-12);
      for (int i = 0; i < kStateCostateSize; ++i) {
        EXPECT_TRUE(NearRelative(jacobian(i, j), fd[i], kAgreement, scale))
            << "d f" << i << " / d y" << j << ": " << jacobian(i, j) << " vs " << fd[i];
      }
    }
  }
}

// The STM of a 0.5 TU arc from the perigee (several perigee passes) at RKF78 1e-13 against
// fourth-order central differences of the final state-costate. The differences replay the base
// run's accepted steps (stops at its sample times, a tolerance loose enough to accept them all),
// so that they difference one smooth map and step selection adds no noise. What remains is
// rounding amplified by the STM (~1e-12 absolute) against truncation, and the columns differ
// widely in size (lr_z moves the planar GTO ~500 times less than lv_z), so each column takes the
// step from a ladder (1 to 1000 times DifferenceStep) where halving the step changes the
// estimate least (lr_z ends up at a tenth of its size, where it is still linear).
TEST(MinTimeSystemTest, StmMatchesCentralDifferences) {
  constexpr double kTolerance = 1e-13;
  constexpr double kArc = 0.5;
  constexpr double kAgreement = 1e-6;
  constexpr double kStepLadder[] = {1.0, 10.0, 100.0, 1000.0};
  const Fixture f;
  std::mt19937_64 engine(7);
  const StateCostate y0 = DrawPerigeeExtremalStart(f.system, f.c, engine);
  cr3bp::Trajectory samples;
  const Propagation base = f.Propagator(kTolerance).PropagateWithStm(y0, 0.0, kArc, &samples);
  ASSERT_EQ(base.status, PropagationStatus::kReachedEnd) << ToString(base.status);
  std::vector<double> step_times;
  for (const cr3bp::TrajectorySample& s : samples.samples) step_times.push_back(s.t);
  cr3bp::IntegratorOptions replay_options;
  replay_options.abs_tolerance = replay_options.rel_tolerance = 1.0;
  replay_options.initial_step = kArc;
  const MinTimePropagator replay(f.system, replay_options, f.c.units.lu_km);
  double worst = 0.0;
  for (int j = 0; j < kStateCostateSize; ++j) {
    auto difference = [&](double step) {
      return CentralDifference(
                 [&](double h) {
                   StateCostate shifted = y0;
                   shifted[j] += h;
                   const Propagation r = replay.Propagate(shifted, 0.0, kArc, nullptr, step_times);
                   EXPECT_EQ(r.steps, base.steps);
                   return Eager{r.final_state};
                 },
                 step)
          .v;
    };
    StateCostate fd;
    double best_change = INFINITY;
    for (double factor : kStepLadder) {
      const double step = factor * DifferenceStep(y0, j, f.c.mu);
      const StateCostate fine = difference(step / 2);
      const double change = (difference(step) - fine).cwiseAbs().maxCoeff();
      if (change < best_change) {
        best_change = change;
        fd = fine;
      }
    }
    const double scale = std::max(fd.cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < kStateCostateSize; ++i) {
      worst = std::max(worst, std::abs(base.stm(i, j) - fd[i]) / scale);
      EXPECT_TRUE(NearRelative(base.stm(i, j), fd[i], kAgreement, scale))
          << "Phi(" << i << ", " << j << "): " << base.stm(i, j) << " vs " << fd[i];
    }
  }
  std::printf("worst STM column-relative difference %.2e over %lld steps\n",
              worst,
              static_cast<long long>(base.steps));
  // The state-costate part of the STM propagation is the plain propagation, up to the different
  // step sequences (the STM entries take part in the error control): ~1e-11 over this arc.
  constexpr double kSameState = 1e-9;
  const Propagation plain = f.Propagator(kTolerance).Propagate(y0, 0.0, kArc);
  EXPECT_LT((plain.final_state - base.final_state).cwiseAbs().maxCoeff(),
            kSameState * base.final_state.cwiseAbs().maxCoeff());
}

// H is constant along extremals (an autonomous Hamiltonian system): three random costate
// directions (fixed seed), scaled to H = 0, over 1 TU (about ten GTO revolutions) at RKF78 1e-13.
TEST(MinTimeSystemTest, HamiltonianIsConstantAlongExtremals) {
  constexpr double kTolerance = 1e-13;
  constexpr double kArc = 1.0;
  constexpr double kHamiltonianDrift = 1e-10;
  constexpr int kExtremals = 3;
  const Fixture f;
  const MinTimePropagator propagator = f.Propagator(kTolerance);
  std::mt19937_64 engine(42);
  int tested = 0;
  for (int draw = 0; draw < 50 && tested < kExtremals; ++draw) {
    StateCostate y0;
    if (!ScaleToZeroHamiltonian(
            f.system, Fixture::WithMass(f.c.initial, 1.0), RandomDirection(engine), &y0)) {
      continue;
    }
    double worst = 0.0;
    const Propagation run = propagator.Propagate(y0, 0.0, kArc);
    if (run.status != PropagationStatus::kReachedEnd) continue;  // a dive into the Earth
    ++tested;
    // The samples carry only the state: re-run with stops at every hundredth of the arc.
    std::vector<double> stops;
    for (int k = 1; k <= 100; ++k) stops.push_back(kArc * k / 100);
    propagator.Propagate(y0, 0.0, kArc, nullptr, stops, [&](int, const StateCostate& y, auto) {
      worst = std::max(worst, std::abs(f.system.Hamiltonian(y)));
    });
    std::printf("draw %d: |lambda| = %.3g, max |H| = %.2e over %lld steps\n",
                draw,
                y0.tail<7>().norm(),
                worst,
                static_cast<long long>(run.steps));
    EXPECT_LT(worst, kHamiltonianDrift) << "draw " << draw;
  }
  EXPECT_EQ(tested, kExtremals);
}

// With lm(tf) = 0 (eq. 23), lm' = -tmax |lv| / m^2 < 0 keeps lm > 0 before tf, so the switching
// function is negative and u = 1 optimal all along: lm(0) is set from a first run with lm(0) = 0.
TEST(MinTimeSystemTest, SwitchingFunctionIsNegativeWhenLmEndsAtZero) {
  constexpr double kArc = 0.8;
  const Fixture f;
  const MinTimePropagator propagator = f.Propagator(1e-12);
  std::mt19937_64 engine(3);
  StateCostate y0;
  y0 << Fixture::WithMass(f.c.initial, 1.0), RandomDirection(engine);
  y0[kLm] = 0.0;
  const Propagation first = propagator.Propagate(y0, 0.0, kArc);
  ASSERT_EQ(first.status, PropagationStatus::kReachedEnd) << ToString(first.status);
  y0[kLm] = -first.final_state[kLm];
  std::vector<double> stops;
  for (int k = 0; k < 100; ++k) stops.push_back(kArc * k / 100);
  int visited = 0;
  propagator.Propagate(y0, 0.0, kArc, nullptr, stops, [&](int, const StateCostate& y, auto) {
    ++visited;
    EXPECT_GT(y[kLm], 0.0);
    EXPECT_LT(f.system.SwitchingFunction(y), 0.0);
  });
  EXPECT_EQ(visited, 100);
}

// RKF78 is of order 8: fixed steps of h and h/2 over a 0.5 TU arc near the halo (smooth, so the
// error is in the asymptotic regime) must shrink the error by ~2^8. The reference is the
// propagator at 1e-14; its own error (~1e-13) is far below the errors compared (> 1e-10).
TEST(MinTimeSystemTest, Rkf78ReachesItsOrder) {
  constexpr double kArc = 0.5;
  constexpr int kCoarseSteps = 80;
  // 8 in theory; 7.7 observed here, and the next halving would reach the reference's own error.
  constexpr double kMinimumOrder = 7.0;
  const Fixture f;
  std::mt19937_64 engine(11);
  StateCostate y0;
  y0 << Fixture::WithMass(f.c.target, 0.85), RandomDirection(engine);
  const StateCostate reference = f.Propagator(1e-14).Propagate(y0, 0.0, kArc).final_state;
  using Array = std::array<double, kStateCostateSize>;
  auto fixed_step_error = [&](int steps) {
    Array y;
    Eigen::Map<StateCostate>(y.data()) = y0;
    boost::numeric::odeint::integrate_n_steps(
        boost::numeric::odeint::runge_kutta_fehlberg78<Array>(),
        [&](const Array& in, Array& out, double) { f.system.Derivative(in.data(), out.data()); },
        y,
        0.0,
        kArc / steps,
        steps);
    return (Eigen::Map<const StateCostate>(y.data()) - reference).cwiseAbs().maxCoeff();
  };
  const double coarse = fixed_step_error(kCoarseSteps);
  const double fine = fixed_step_error(2 * kCoarseSteps);
  const double order = std::log2(coarse / fine);
  std::printf("fixed-step errors %.3e (h) and %.3e (h/2): order %.2f\n", coarse, fine, order);
  constexpr double kReferenceError = 1e-11;  // an upper bound of the 1e-14 run's own error
  EXPECT_GT(fine, kReferenceError);
  EXPECT_GT(order, kMinimumOrder);
}

// The controlled propagation converges to the reference as its tolerance tightens: 1e-12 is
// within 1e-9 (relative to the largest component) of a 1e-14 run over 1 TU from the perigee.
TEST(MinTimeSystemTest, TighterToleranceConvergesToTheReference) {
  constexpr double kArc = 1.0;
  const Fixture f;
  std::mt19937_64 engine(5);
  const StateCostate y0 = DrawPerigeeExtremalStart(f.system, f.c, engine);
  const Propagation reference = f.Propagator(1e-14).Propagate(y0, 0.0, kArc);
  ASSERT_EQ(reference.status, PropagationStatus::kReachedEnd);
  const double size = reference.final_state.cwiseAbs().maxCoeff();
  auto error = [&](double tolerance) {
    return (f.Propagator(tolerance).Propagate(y0, 0.0, kArc).final_state - reference.final_state)
               .cwiseAbs()
               .maxCoeff() /
           size;
  };
  constexpr double kTightAgreement = 1e-9;
  constexpr double kMinimumGain = 1e2;  // four decades of tolerance buy at least two of error
  const double loose = error(1e-8);
  const double tight = error(1e-12);
  EXPECT_LT(tight, kTightAgreement);
  EXPECT_LT(kMinimumGain * tight, loose);
}

// Forward to stops and back again: stops are landed on exactly, each stop's state equals a
// propagation that ends there, and the backward run returns to y0. At 1e-13 over 0.6 TU the
// round trip is good to ~1e-10 of the state's size.
TEST(MinTimeSystemTest, StopsAreExactAndBackwardPropagationReturns) {
  constexpr double kArc = 0.6;
  constexpr double kAgreement = 1e-9;
  const Fixture f;
  const MinTimePropagator propagator = f.Propagator(1e-13);
  std::mt19937_64 engine(9);
  const StateCostate y0 = DrawPerigeeExtremalStart(f.system, f.c, engine);
  const std::vector<double> stops = {0.0, 0.1234, 0.3, 0.3000001, kArc};
  std::vector<StateCostate> at(stops.size());
  cr3bp::Trajectory samples;
  const Propagation forward = propagator.Propagate(
      y0, 0.0, kArc, &samples, stops, [&](int k, const StateCostate& y, auto) { at[k] = y; });
  ASSERT_EQ(forward.status, PropagationStatus::kReachedEnd);
  EXPECT_EQ(forward.t_end, kArc);
  EXPECT_EQ(at.front(), y0);
  EXPECT_EQ(at.back(), forward.final_state);
  for (std::size_t k = 1; k < stops.size(); ++k) {
    const bool sampled = std::any_of(
        samples.samples.begin(), samples.samples.end(), [&](auto& s) { return s.t == stops[k]; });
    EXPECT_TRUE(sampled) << "stop " << stops[k] << " is not a step boundary";
    const StateCostate direct = propagator.Propagate(y0, 0.0, stops[k]).final_state;
    EXPECT_LT((at[k] - direct).cwiseAbs().maxCoeff(), kAgreement * direct.cwiseAbs().maxCoeff());
  }
  const Propagation backward = propagator.Propagate(forward.final_state, kArc, 0.0);
  ASSERT_EQ(backward.status, PropagationStatus::kReachedEnd);
  EXPECT_EQ(backward.t_end, 0.0);
  EXPECT_LT((backward.final_state - y0).cwiseAbs().maxCoeff(),
            kAgreement * y0.cwiseAbs().maxCoeff());
}

// The state alone under thrust perpendicular to the velocity: the thrust does no work in the
// rotating frame, so the Jacobi constant is conserved (to 1e-10 over 1 TU at 1e-13) and the mass
// falls linearly (METHOD.md §2).
TEST(MinTimeSystemTest, StatePropagationConservesJacobiUnderPerpendicularThrust) {
  constexpr double kArc = 1.0;
  constexpr double kJacobiDrift = 1e-10;
  const Fixture f;
  const MinTimePropagator propagator = f.Propagator(1e-13);
  const ThrustLaw perpendicular = [](double, const State& x) -> cr3bp::Vector3 {
    return x.segment<3>(3).cross(cr3bp::Vector3::UnitZ()).normalized();
  };
  cr3bp::Trajectory samples;
  const State x0 = Fixture::WithMass(f.c.initial, 1.0);
  const StatePropagation run = propagator.PropagateState(x0, 0.0, kArc, perpendicular, &samples);
  ASSERT_EQ(run.status, PropagationStatus::kReachedEnd) << ToString(run.status);
  const double c0 = cr3bp::JacobiConstant(f.c.initial, f.c.mu);
  double worst = 0.0;
  constexpr double kRounding = 1e-14;  // a few ulps of the unit vector and the mass
  for (const cr3bp::TrajectorySample& s : samples.samples) {
    worst = std::max(worst, std::abs(cr3bp::JacobiConstant(s.state, f.c.mu) - c0));
    EXPECT_NEAR(s.thrust.norm(), 1.0, kRounding);
    EXPECT_NEAR(s.thrust.dot(s.state.tail<3>()), 0.0, kRounding * s.state.tail<3>().norm());
  }
  EXPECT_LT(worst, kJacobiDrift);
  EXPECT_NEAR(run.final_state[6], 1.0 - f.c.engine().MassFlow() * kArc, kRounding);
  EXPECT_GT(samples.size(), 10u);
}

// Numerical failure is a status: a fall into the Earth, a vanishing lv (alpha undefined), and
// the step guard.
TEST(MinTimeSystemTest, FailuresAreStatusesNotCrashes) {
  const Fixture f;
  const MinTimePropagator propagator = f.Propagator(1e-12);
  {
    // At rest 0.05 LU from the Earth in the rotating frame, thrusting toward it.
    StateCostate y = StateCostate::Zero();
    y[0] = -f.c.mu + 0.05;
    y[6] = 1.0;
    y[kLv] = 1.0;  // alpha = -x: toward the Earth
    const Propagation r = propagator.Propagate(y, 0.0, 1.0);
    EXPECT_EQ(r.status, PropagationStatus::kHitPrimary) << ToString(r.status);
    EXPECT_LT(r.t_end, 1.0);
  }
  {
    StateCostate y;
    y << Fixture::WithMass(f.c.initial, 1.0), Costate::Zero();
    const Propagation r = propagator.Propagate(y, 0.0, 1.0);
    EXPECT_EQ(r.status, PropagationStatus::kNonFinite) << ToString(r.status);
  }
  {
    cr3bp::IntegratorOptions o;
    o.max_steps = 10;
    std::mt19937_64 engine(1);
    StateCostate y;
    y << Fixture::WithMass(f.c.initial, 1.0), RandomDirection(engine);
    const Propagation r =
        MinTimePropagator(f.system, o, f.c.units.lu_km).PropagateWithStm(y, 0.0, 1.8);
    EXPECT_EQ(r.status, PropagationStatus::kTooManySteps);
    EXPECT_EQ(r.steps, 10);
  }
  EXPECT_EQ(ToString(PropagationStatus::kHitPrimary), "hit a primary");
}

// Full thrust spends the mass m = m0 - (tmax/c) t down to 0 at m0 c/tmax (11.7468 TU for 10 N,
// METHOD.md §1): an interval past it is refused before the first step, where the state alone
// used to be integrated through m = 0 to a negative mass. Backward in time the mass grows.
TEST(MinTimeSystemTest, IntervalPastThePropellantIsAStatus) {
  const Fixture f;
  const MinTimePropagator propagator = f.Propagator(1e-10);
  const double burnout = 1.0 / f.c.engine().MassFlow();
  const State x0 = Fixture::WithMass(f.c.initial, 1.0);
  const ThrustLaw along_velocity = [](double, const State& x) {
    return cr3bp::Vector3(x.segment<3>(3).normalized());
  };
  const StatePropagation alone = propagator.PropagateState(x0, 0.0, 1.01 * burnout, along_velocity);
  EXPECT_EQ(alone.status, PropagationStatus::kPropellantExhausted) << ToString(alone.status);
  EXPECT_EQ(alone.steps, 0);
  EXPECT_EQ(alone.t_end, 0.0);
  StateCostate y;
  y << Fixture::WithMass(f.c.initial, 0.5), 0.1, 0.1, 0.0, -0.5, 0.3, 0.0, 0.5;
  const Propagation with_costates = propagator.Propagate(y, 2.0, 2.0 + 0.51 * burnout);
  EXPECT_EQ(with_costates.status, PropagationStatus::kPropellantExhausted);
  EXPECT_EQ(with_costates.t_end, 2.0);
  const Propagation backward = propagator.Propagate(y, 0.0, -0.1);
  EXPECT_EQ(backward.status, PropagationStatus::kReachedEnd) << ToString(backward.status);
}

}  // namespace
}  // namespace lt3b::indirect
