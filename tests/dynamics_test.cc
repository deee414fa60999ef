#include "cr3bp/dynamics.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "cr3bp/case.h"
#include "cr3bp/odeint.h"

namespace lt3b::cr3bp {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, kStateSize>;

// A smooth, non-trivial steering law for the comparison of the two frames.
double Delta(double t) { return 0.3 + 0.4 * std::sin(2.0 * t); }
double Phi(double t) { return 1.4 + 0.2 * std::cos(3.0 * t); }

// Integrates a system with RKF78 at 1e-13 from t0 to t1.
template <typename System>
State Integrate(System system, State x, double t1) {
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_fehlberg78<State>()),
      system,
      x,
      0.0,
      t1,
      1e-4);
  return x;
}

State PolarStart(const Case& c) {
  const Vector6 p = SynodicToPolar(c.initial, c.mu);
  return {p[0], p[1], p[2], p[3], p[4], p[5], 1.0};
}

// Eq. 8 and eq. 28 describe the same motion: with the same thrust vector (delta, phi turned into
// synodic axes at the current polar angle), the end states agree once put in one frame.
// RKF78 at 1e-13 over 0.3 TU (about one GTO revolution): both integrations are good to ~1e-11.
TEST(DynamicsTest, SynodicAndPolarEquationsAgreeOnAThrustingArc) {
  constexpr double kFrameAgreement = 1e-9;
  const Case c = BuiltinCase("10N");
  const Engine engine = c.engine();
  const double t_end = 0.3;

  const State polar_end = Integrate(
      [&](const State& x, State& dx, double t) {
        PolarDerivative(x.data(), Delta(t), Phi(t), 1.0, engine, c.mu, dx.data());
      },
      PolarStart(c),
      t_end);

  State synodic_start;
  for (int i = 0; i < 6; ++i) synodic_start[i] = c.initial[i];
  synodic_start[6] = 1.0;
  const State synodic_end = Integrate(
      [&](const State& x, State& dx, double t) {
        const double theta = std::atan2(x[1], x[0] + c.mu);
        const Vector3 alpha = PolarThrustDirection(theta, Delta(t), Phi(t));
        SynodicDerivative(x.data(), alpha.data(), 1.0, engine, c.mu, dx.data());
      },
      synodic_start,
      t_end);

  Vector6 p;
  for (int i = 0; i < 6; ++i) p[i] = polar_end[i];
  const Vector6 from_polar = PolarToSynodic(p, c.mu);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(from_polar[i], synodic_end[i], kFrameAgreement) << "component " << i;
  }
  EXPECT_NEAR(polar_end[6], synodic_end[6], kFrameAgreement);
}

// Conserved quantity of the ballistic CR3BP (heyoka style: the model ships with its invariant).
// RKF78 at 1e-13 over 2 TU from the halo target: C drifts by < 1e-10.
TEST(DynamicsTest, JacobiConstantHoldsOnABallisticArc) {
  constexpr double kJacobiDrift = 1e-10;
  const Case c = BuiltinCase("10N");
  State x0;
  for (int i = 0; i < 6; ++i) x0[i] = c.target[i];
  x0[6] = 1.0;
  const State x1 = Integrate(
      [&](const State& x, State& dx, double) {
        const double zero[3] = {0.0, 0.0, 0.0};
        SynodicDerivative(x.data(), zero, 0.0, c.engine(), c.mu, dx.data());
      },
      x0,
      2.0);
  Vector6 s0, s1;
  for (int i = 0; i < 6; ++i) {
    s0[i] = x0[i];
    s1[i] = x1[i];
  }
  EXPECT_NEAR(JacobiConstant(s1, c.mu), JacobiConstant(s0, c.mu), kJacobiDrift);
}

// Always-on thrust: m(t) = 1 - (tmax / c) t exactly (METHOD.md §2), to the integrator's tolerance.
TEST(DynamicsTest, MassFollowsTheLinearLaw) {
  constexpr double kMassLaw = 1e-12;
  const Case c = BuiltinCase("10N");
  const Engine engine = c.engine();
  const double t_end = 1.5;
  const State x = Integrate(
      [&](const State& s, State& dx, double t) {
        PolarDerivative(s.data(), Delta(t), Phi(t), 1.0, engine, c.mu, dx.data());
      },
      PolarStart(c),
      t_end);
  EXPECT_NEAR(x[6], 1.0 - engine.MassFlow() * t_end, kMassLaw);
}

// JacobiConstant against its closed form at a hand-checked point: at the Moon's distance on the
// y axis, r1 = r2 = 1 would need x = 1/2 - mu; there Omega = x^2/2 + y^2/2 + 1.
TEST(DynamicsTest, JacobiConstantClosedForm) {
  constexpr double kMu = 0.012150582;
  const double x = 0.5 - kMu;
  const double y = std::sqrt(3.0) / 2.0;
  Vector6 s;
  s << x, y, 0.0, 0.1, 0.0, 0.0;
  EXPECT_NEAR(JacobiConstant(s, kMu), x * x + y * y + 2.0 - 0.01, 1e-14);
}

}  // namespace
}  // namespace lt3b::cr3bp
