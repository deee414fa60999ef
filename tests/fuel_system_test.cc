// The minimum-fuel system (indirect/fuel_system.h): the eps-throttle against its closed form and
// against a brute-force minimisation of H's u terms, the switching function's gradient and rate,
// the Jacobian, the STM (smooth) and the STM across a bang-bang switch (saltation) against
// central differences, and the minimum-time extremal as the fuel solution at tf = tf_min.

#include "indirect/fuel_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"

namespace lt3b::indirect {
namespace {

constexpr int kN = kStateCostateSize;

cr3bp::Case TenN() { return cr3bp::BuiltinCase("10N"); }

// A state-costate at the GTO perigee of the 10 N case (or, away, at 0.3 LU from the Earth where
// the costates vary slowly), with lm set so that S = s_value.
StateCostate PointWithSwitching(const FuelSystem& system,
                                const cr3bp::Case& c,
                                double s_value,
                                bool away = false) {
  StateCostate y;
  y << c.initial, 0.9, 0.31, -0.12, 0.05, 0.022, 0.017, -0.004, 0.0;
  if (away) y.head<6>() << 0.3, 0.1, 0.02, 0.1, 0.8, 0.05;
  const double s0 = system.SwitchingFunction(y);  // at lm = 0
  y[kLm] = s0 - s_value;                          // S = s0 - lm
  return y;
}

TEST(FuelSystemTest, SmoothThrottleIsTheClosedFormAndMinimisesH) {
  const cr3bp::Case c = TenN();
  // Brute force over a grid of u: the minimiser of u S + lambda0 eps u (u - 1), the u terms of H
  // (divided by tmax/c), must be within a grid cell of the closed form.
  constexpr int kGrid = 20000;
  for (double lambda0 : {1.0, 0.37}) {
    const FuelSystem system(c.engine(), c.mu, 0.5, lambda0);
    for (double eps : {1.0, 0.3, 1e-3}) {
      for (double s : {-2.0, -1.0, -0.4, -1e-4, 0.0, 2e-4, 0.25, 0.9, 3.0}) {
        const double closed = std::clamp((lambda0 * eps - s) / (2.0 * lambda0 * eps), 0.0, 1.0);
        EXPECT_DOUBLE_EQ(system.SmoothThrottle(s, eps), closed) << s << " " << eps;
        double best_u = 0.0, best = 0.0;
        for (int k = 0; k <= kGrid; ++k) {
          const double u = static_cast<double>(k) / kGrid;
          const double h = u * s + lambda0 * eps * u * (u - 1.0);
          if (k == 0 || h < best) best = h, best_u = u;
        }
        EXPECT_NEAR(system.SmoothThrottle(s, eps), best_u, 1.0 / kGrid) << s << " " << eps;
      }
    }
  }
  // eps = 0: the sign rule.
  const FuelSystem bang(c.engine(), c.mu, 0.0);
  EXPECT_EQ(bang.Throttle(PointWithSwitching(bang, c, -1e-9)), 1.0);
  EXPECT_EQ(bang.Throttle(PointWithSwitching(bang, c, 1e-9)), 0.0);
}

TEST(FuelSystemTest, SwitchingGradientAndRateMatchCentralDifferences) {
  const cr3bp::Case c = TenN();
  const FuelSystem system(c.engine(), c.mu, 0.0);
  const StateCostate y = PointWithSwitching(system, c, 0.1);
  const StateCostate grad = system.SwitchingGradient(y);
  // Fourth-order central differences at h = 1e-4 |y_i|: truncation ~h^4, round-off ~1e-16 / h.
  for (int i = 0; i < kN; ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(y[i]));
    auto s_at = [&](double d) {
      StateCostate yy = y;
      yy[i] += d;
      return system.SwitchingFunction(yy);
    };
    const double fd = (-s_at(2 * h) + 8 * s_at(h) - 8 * s_at(-h) + s_at(-2 * h)) / (12 * h);
    EXPECT_NEAR(grad[i], fd, 1e-9 * std::max(1.0, std::abs(fd))) << "component " << i;
  }
  // dS/dt along the flow: the same under u = 0 and u = 1 (the u terms of m' and lm' cancel), and
  // equal to a central difference of S along a propagation.
  StateCostate f0, f1;
  system.DerivativeAt(y.data(), 0.0, f0.data());
  system.DerivativeAt(y.data(), 1.0, f1.data());
  EXPECT_NEAR(grad.dot(f0), grad.dot(f1), 1e-12 * std::abs(grad.dot(f0)));
  const FuelPropagator propagator(FuelSystem(c.engine(), c.mu, 0.0),
                                  cr3bp::IntegratorOptions::WithTolerance(1e-14),
                                  c.units.lu_km);
  // S'' is ~3e5 here (lr' ~ 1e4 at the perigee): a one-sided second-order difference at
  // dt = 1e-7 has truncation ~dt^2 S''' / 3 ~ 1e-5 and round-off ~1e-16 / dt ~ 1e-9.
  const double dt = 1e-7;
  // S(y) = 0.1 > 0: a coast over [0, 2 dt].
  const FuelPropagation fwd = propagator.Propagate(y, 0.0, dt, false);
  ASSERT_TRUE(fwd.ok());
  const FuelPropagation fwd2 = propagator.Propagate(y, 0.0, 2 * dt, false);
  ASSERT_TRUE(fwd2.ok());
  // One-sided second-order difference: (-3 S0 + 4 S1 - S2) / (2 dt), error ~dt^2 S'''.
  const double fd_rate =
      (-3.0 * system.SwitchingFunction(y) + 4.0 * system.SwitchingFunction(fwd.final_state) -
       system.SwitchingFunction(fwd2.final_state)) /
      (2.0 * dt);
  EXPECT_NEAR(system.SwitchingRate(y), fd_rate, 1e-4 * std::abs(fd_rate));
}

// [A | df/deps] against fourth-order central differences of the right-hand side.
void ExpectJacobianMatchesDifferences(const FuelSystem& system, const StateCostate& y) {
  const Matrix14x15 j = system.SmoothJacobian(y);
  auto f_at = [&](int i, double d) {
    StateCostate yy = y;
    double eps = system.eps();
    if (i < kN) {
      yy[i] += d;
    } else {
      eps += d;
    }
    StateCostate f;
    system.SmoothDerivative(yy.data(), eps, f.data());
    return f;
  };
  for (int i = 0; i <= kN; ++i) {
    const double base = i < kN ? y[i] : system.eps();
    // Round-off ~1e-16 |f| / h with |f| ~ 3e3 at the perigee; truncation ~(h / |r|)^4 |f|.
    const double h = 1e-5 * std::max(1.0, std::abs(base));
    const StateCostate fd =
        (-f_at(i, 2 * h) + 8 * f_at(i, h) - 8 * f_at(i, -h) + f_at(i, -2 * h)) / (12 * h);
    for (int r = 0; r < kN; ++r) {
      EXPECT_NEAR(j(r, i), fd[r], 1e-6 * std::max(1.0, std::abs(fd[r])))
          << "row " << r << " column " << i;
    }
  }
}

TEST(FuelSystemTest, SmoothJacobianMatchesCentralDifferences) {
  const cr3bp::Case c = TenN();
  const FuelSystem system(c.engine(), c.mu, 0.4);
  // u strictly inside (0, 1): S = 0.1, u = (0.4 - 0.1) / 0.8.
  const StateCostate inside = PointWithSwitching(system, c, 0.1);
  ASSERT_GT(system.Throttle(inside), 0.0);
  ASSERT_LT(system.Throttle(inside), 1.0);
  ExpectJacobianMatchesDifferences(system, inside);
  // Full thrust (S = -1) and coast (S = 1): the throttle's derivative is zero there.
  const StateCostate on = PointWithSwitching(system, c, -1.0);
  ASSERT_EQ(system.Throttle(on), 1.0);
  ExpectJacobianMatchesDifferences(system, on);
  const StateCostate off = PointWithSwitching(system, c, 1.0);
  ASSERT_EQ(system.Throttle(off), 0.0);
  ExpectJacobianMatchesDifferences(system, off);
  // At a fixed throttle the Jacobian is the smoothed one without the throttle's derivative: at
  // u = 1 inside the saturated region they agree.
  EXPECT_LT((system.JacobianAt(on, 1.0) - system.SmoothJacobian(on).leftCols<kN>()).norm(),
            1e-13 * system.JacobianAt(on, 1.0).norm());
}

// Central differences of the end point of a propagation against its STM (and d/deps).
struct StmCheck {
  double worst = 0.0;      // max over columns of |STM col - FD col| / max(1, |FD col|)
  double worst_eps = 0.0;  // the same for d y / d eps
};
StmCheck CheckStm(
    const cr3bp::Case& c, double eps, const StateCostate& y0, double tf, int* switches) {
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-14);
  const FuelPropagator propagator(FuelSystem(c.engine(), c.mu, eps), o, c.units.lu_km);
  const FuelPropagation run = propagator.Propagate(y0, 0.0, tf, true);
  EXPECT_TRUE(run.ok()) << run.detail;
  if (switches != nullptr) *switches = static_cast<int>(run.switches.size());
  StmCheck out;
  for (int i = 0; i < kN; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(y0[i]));
    auto end = [&](double d) {
      StateCostate y = y0;
      y[i] += d;
      const FuelPropagation p = propagator.Propagate(y, 0.0, tf, false);
      EXPECT_TRUE(p.ok()) << p.detail;
      return p.final_state;
    };
    const StateCostate fd = (end(h) - end(-h)) / (2 * h);
    const double err = (run.stm.col(i) - fd).norm() / std::max(1.0, fd.norm());
    out.worst = std::max(out.worst, err);
  }
  if (eps > 0.0) {
    const double h = 1e-6 * eps;
    auto end = [&](double d) {
      const FuelPropagator p(FuelSystem(c.engine(), c.mu, eps + d), o, c.units.lu_km);
      return p.Propagate(y0, 0.0, tf, false).final_state;
    };
    const StateCostate fd = (end(h) - end(-h)) / (2 * h);
    out.worst_eps = (run.d_eps - fd).norm() / std::max(1.0, fd.norm());
  }
  return out;
}

// Central differences at h = 1e-6 of an RKF78 1e-14 propagation: truncation ~1e-12 relative,
// integration noise ~1e-14 / 1e-6 = 1e-8; 1e-6 leaves a margin for the stiff perigee pass.
constexpr double kStmTolerance = 1e-6;

TEST(FuelSystemTest, SmoothStmMatchesCentralDifferences) {
  const cr3bp::Case c = TenN();
  const FuelSystem system(c.engine(), c.mu, 0.5);
  // S(0) = 0.2: the throttle is partial at the start and its level changes along the arc;
  // over 0.3 TU it crosses the edges of the clamp.
  const StateCostate y0 = PointWithSwitching(system, c, 0.2, true);
  const StmCheck check = CheckStm(c, 0.5, y0, 0.3, nullptr);
  std::printf("smooth STM: worst column %.2e, eps column %.2e\n", check.worst, check.worst_eps);
  EXPECT_LT(check.worst, kStmTolerance);
  EXPECT_LT(check.worst_eps, kStmTolerance);
}

TEST(FuelSystemTest, BangBangStmAcrossASwitchMatchesCentralDifferences) {
  const cr3bp::Case c = TenN();
  const FuelSystem system(c.engine(), c.mu, 0.0);
  // S(0) = -0.02 S'(0): S reaches 0 at t ~ 0.02 (a burn ends or a coast does).
  StateCostate y0 = PointWithSwitching(system, c, 0.0, true);
  y0 = PointWithSwitching(system, c, -0.02 * system.SwitchingRate(y0), true);
  int switches = 0;
  const StmCheck check = CheckStm(c, 0.0, y0, 0.3, &switches);
  std::printf("bang-bang STM across %d switch(es): worst column %.2e\n", switches, check.worst);
  ASSERT_GE(switches, 1);
  // Each difference relocates the switches, to 1e-13 in time, where the thrust acceleration
  // jumps by tmax/m ~ 2.7: ~3e-13 in each end point, 3e-7 once divided by 2h.
  constexpr double kSwitchedStmTolerance = 1e-5;
  EXPECT_LT(check.worst, kSwitchedStmTolerance);

  // The test has teeth: without the saltation (the plain product of the arcs' STMs) the
  // columns are off by far more than the tolerance.
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-14);
  const FuelPropagator propagator(system, o, c.units.lu_km);
  const FuelPropagation run = propagator.Propagate(y0, 0.0, 0.3, true);
  ASSERT_TRUE(run.ok());
  const double ts = run.switches.front().t;
  const FuelPropagation first = propagator.Propagate(y0, 0.0, ts, true);
  const double u0 = system.Throttle(y0);
  const Matrix14 salt = system.Saltation(first.final_state, u0, 1.0 - u0);
  EXPECT_GT((salt - Matrix14::Identity()).norm(), 1e-3);
}

TEST(FuelSystemTest, HamiltonianIsConstantAlongASmoothExtremal) {
  const cr3bp::Case c = TenN();
  const FuelSystem system(c.engine(), c.mu, 0.3);
  const StateCostate y0 = PointWithSwitching(system, c, 0.1, true);
  const FuelPropagator propagator(
      system, cr3bp::IntegratorOptions::WithTolerance(1e-13), c.units.lu_km);
  std::vector<FuelSample> samples;
  const FuelPropagation run = propagator.Propagate(y0, 0.0, 0.5, false, &samples);
  ASSERT_TRUE(run.ok()) << run.detail;
  const double h0 = system.Hamiltonian(y0);
  double drift = 0.0;
  for (const FuelSample& s : samples)
    drift = std::max(drift, std::abs(system.Hamiltonian(s.y) - h0));
  std::printf("H drift over %zu samples: %.2e (H = %.6g)\n", samples.size(), drift, h0);
  // RKF78 1e-13 over 0.5 TU: the state's error ~1e-12 relative; H is O(1e2) here.
  EXPECT_LT(drift, 1e-9 * std::max(1.0, std::abs(h0)));
}

// At tf = tf_min the minimum-time extremal, with its costates scaled by k >= k* = 2 / min_t (c
// |lv| / m + lm), is a fuel-optimal extremal at eps = 1 (u = 1 throughout) and at eps = 0 (no
// switch): the fuel propagation reaches the min-time end point.
TEST(FuelSystemTest, AtTheMinimumTimeTheFuelExtremalIsTheMinimumTimeOne) {
  const cr3bp::Case c = TenN();
  const std::string path =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";
  const shooting::RecordedExtremal file =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  StateCostate y0;
  y0 << c.initial, 1.0, file.solution.lambda0;
  // q = c |lv| / m + lm along the min-time extremal, on its accepted steps.
  const MinTimeSystem min_time(c.engine(), c.mu, 1.0);
  const MinTimePropagator mt(min_time, o, c.units.lu_km);
  double q_min = std::numeric_limits<double>::infinity();
  const Propagation mt_run =
      mt.Propagate(y0, 0.0, file.solution.tf, nullptr, std::span<const double>(), StopVisitor());
  ASSERT_EQ(mt_run.status, PropagationStatus::kReachedEnd);
  {
    const FuelSystem probe(c.engine(), c.mu, 1.0);
    std::vector<FuelSample> samples;
    // At a scale large enough for u = 1 everywhere the fuel flow is the min-time flow: sample
    // q on it.
    StateCostate big = y0;
    big.tail<7>() *= 1e6;
    const FuelPropagator p(probe, o, c.units.lu_km);
    const FuelPropagation run = p.Propagate(big, 0.0, file.solution.tf, false, &samples);
    ASSERT_TRUE(run.ok());
    for (const FuelSample& s : samples) {
      q_min = std::min(q_min, c.engine().c * s.y.segment<3>(kLv).norm() / s.y[6] + s.y[kLm]);
    }
    q_min /= 1e6;
  }
  const double k_star = 2.0 / q_min;
  std::printf("q_min %.6g, k* %.6g\n", q_min, k_star);
  ASSERT_GT(q_min, 0.0);
  StateCostate yk = y0;
  yk.tail<7>() *= 1.02 * k_star;  // 2 % above: the sampled minimum may miss the true one
  for (double eps : {1.0, 0.0}) {
    const FuelPropagator p(FuelSystem(c.engine(), c.mu, eps), o, c.units.lu_km);
    std::vector<FuelSample> samples;
    const FuelPropagation run = p.Propagate(yk, 0.0, file.solution.tf, false, &samples);
    ASSERT_TRUE(run.ok()) << run.detail;
    EXPECT_TRUE(run.switches.empty());
    double u_min = 1.0;
    for (const FuelSample& s : samples) u_min = std::min(u_min, s.u);
    EXPECT_EQ(u_min, 1.0) << "eps " << eps;
    // The min-time flow: the same end state to the integration error (the steps differ, as
    // the scaled costates are error-controlled too).
    EXPECT_LT((run.final_state.head<7>() - mt_run.final_state.head<7>()).norm(), 1e-9);
    EXPECT_LT((run.final_state.head<3>() - c.target.head<3>()).norm(), 1e-9);
    EXPECT_LT((run.final_state.segment<3>(3) - c.target.tail<3>()).norm(), 1e-9);
    EXPECT_LT(std::abs(run.final_state[kLm]), 1e-9 * k_star);
  }
}

}  // namespace
}  // namespace lt3b::indirect
