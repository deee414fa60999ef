// The touch points of the altitude bound (indirect/altitude_bound.h) in the multi-arc shooting
// and its continuation on the bound (shooting/altitude_continuation.h).
//
// A constructed problem whose touch solution is known: the committed 10 N extremal
// (tests/data/10N_verify_indirect_unconstrained.json) is propagated to its lowest perigee t_p, at
// radius r_p; there its lr jumps by 2 nu d (nu chosen, d = r - r_E), and the propagation goes on to
// tf. lm(0) is then shifted so that lm(tf) = 0 (lm enters no other equation, so the path does not
// move) and the whole costate, nu with it, scaled so that H(0) = 0 with the cost multiplier 1 (the
// path does not move either). With the bound's radius R = r_p and the end point as the target,
// (lambda(0), tf, t_p, nu) meets every condition exactly: a perigee (dS/dt = 0) at R before the
// jump, the jump along dS/dr, lm(tf) = 0, H(0) = 0 and H continuous across t_p (dS/dt = 0 there).

#include "indirect/altitude_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/events.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/altitude_continuation.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"
#include "tests/test_util.h"

namespace lt3b {
namespace {

using indirect::kLm;
using indirect::kLr;
using indirect::StateCostate;
using shooting::Touch;

cr3bp::Case Case10N() { return cr3bp::BuiltinCase("10N"); }

// A committed indirect file, by its path in the repository.
shooting::RecordedExtremal ReadCommitted(const cr3bp::Case& c, const std::string& file) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/" + file;
  return shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
}

shooting::RecordedExtremal Committed10N(const cr3bp::Case& c) {
  return ReadCommitted(c, "tests/data/10N_verify_indirect_unconstrained.json");
}

struct Constructed {
  cr3bp::Case c;
  shooting::ShootingProblem problem;
  indirect::Costate lambda = indirect::Costate::Zero();  // multiplier 1
  double tf = 0.0;
  Touch touch;  // nu with the multiplier 1
};

// The jump relative to |lr(t_p)|: large enough to move the end point by far more than the
// tolerances, small enough that the scaled costate stays that of a minimum-time extremal.
Constructed Construct(double relative_jump) {
  Constructed out;
  out.c = Case10N();
  const shooting::RecordedExtremal file = Committed10N(out.c);
  const indirect::MinTimeSystem system(out.c.engine(), out.c.mu, 1.0);
  const indirect::MinTimePropagator propagator(
      system, cr3bp::IntegratorOptions::WithTolerance(1e-14), out.c.units.lu_km);
  StateCostate y0;
  y0 << out.c.initial, 1.0, file.solution.lambda0;
  const std::vector<cr3bp::Event> events = {
      cr3bp::ApsisEvent(cr3bp::Primary::kEarth, cr3bp::Apsis::kPeriapsis, out.c.mu)};
  cr3bp::Watch<indirect::StateCostateArray> watch;
  watch.events = events;
  const auto run = propagator.Run(y0, 0.0, file.solution.tf, watch);
  EXPECT_FALSE(run.events.empty());
  const auto lowest = std::min_element(run.events.begin(), run.events.end(), [&](auto& a, auto& b) {
    return cr3bp::EarthDistance({a.y[0], a.y[1], a.y[2]}, out.c.mu) <
           cr3bp::EarthDistance({b.y[0], b.y[1], b.y[2]}, out.c.mu);
  });
  // The event's root is within 1e-12 TU, where the radial speed is still ~1e-9 (r'' ~ 6e3 here):
  // Newton on d.v / |d| to round-off.
  double t_p = lowest->t;
  StateCostate y_p;
  for (int it = 0; it < 4; ++it) {
    y_p = propagator.Propagate(y0, 0.0, t_p).final_state;
    const indirect::AltitudeBound any(out.c.mu, 1.0);
    t_p -= any.RadialSpeed(y_p) / any.RadialSpeedGradient(y_p).dot(system.Derivative(y_p));
  }
  y_p = propagator.Propagate(y0, 0.0, t_p).final_state;
  const double r_p = cr3bp::EarthDistance(y_p.head<3>(), out.c.mu);
  const indirect::AltitudeBound bound(out.c.mu, r_p);
  double nu = relative_jump * y_p.segment<3>(kLr).norm() / (2.0 * r_p);
  StateCostate yf = propagator.Propagate(bound.Apply(y_p, nu), t_p, file.solution.tf).final_state;
  indirect::Costate lambda = file.solution.lambda0;
  lambda[6] -= yf[kLm];
  StateCostate y_shifted;
  y_shifted << out.c.initial, 1.0, lambda;
  const double scale = -1.0 / (system.Hamiltonian(y_shifted) - 1.0);
  EXPECT_GT(scale, 0.0);
  lambda *= scale;
  nu *= scale;
  // The end point of the scaled extremal (the same path): the target.
  y0.tail<7>() = lambda;
  const StateCostate y_minus = propagator.Propagate(y0, 0.0, t_p).final_state;
  yf = propagator.Propagate(bound.Apply(y_minus, nu), t_p, file.solution.tf).final_state;
  out.c.target = yf.head<6>();
  out.c.approx.min_altitude_km = r_p * out.c.units.lu_km - cr3bp::kEarthRadiusKm;
  out.problem = shooting::ShootingProblem::FromCase(out.c);
  out.lambda = lambda;
  out.tf = file.solution.tf;
  out.touch = {t_p, nu};
  std::printf("constructed: touch at t = %.9f TU, altitude %.6f km, nu = %.6e, lm(tf) %.1e\n",
              t_p,
              *out.c.approx.min_altitude_km,
              nu,
              yf[kLm]);
  return out;
}

// The unknowns of ShootingCostFunction with one touch: z (8), tf, [t_1, nu_1] in z's scale.
struct Unknowns {
  shooting::UnitCostate z;
  double tf = 0.0;
  double touch[2] = {0.0, 0.0};
};
Unknowns UnknownsOf(const Constructed& k) {
  Unknowns u;
  u.z = shooting::ToUnitForm(k.lambda);
  u.tf = k.tf;
  u.touch[0] = k.touch.t;
  u.touch[1] = k.touch.nu * u.z[0];
  return u;
}

constexpr int kRows = shooting::kResidualSize + 2;

Eigen::VectorXd Residual(const shooting::ShootingCostFunction& cost, const Unknowns& u) {
  Eigen::VectorXd r(kRows);
  const double* parameters[] = {u.z.data(), &u.tf, u.touch};
  EXPECT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
  return r;
}

TEST(AltitudeBoundTest, JumpIsAlongTheGradientAndKeepsHContinuousAtAPerigee) {
  const Constructed k = Construct(1e-2);
  const indirect::MinTimeSystem system(k.c.engine(), k.c.mu, 1.0);
  const indirect::MinTimePropagator propagator(
      system, cr3bp::IntegratorOptions::WithTolerance(1e-14), k.c.units.lu_km);
  StateCostate y0;
  y0 << k.c.initial, 1.0, k.lambda;
  const StateCostate y = propagator.Propagate(y0, 0.0, k.touch.t).final_state;
  const indirect::AltitudeBound bound = k.problem.Bound();
  const StateCostate y_plus = bound.Apply(y, k.touch.nu);
  // S = |d|^2 - R^2: its gradient in r by central differences is the jump's direction over nu.
  auto s_of = [&](const cr3bp::Vector3& r) {
    return (r - cr3bp::Vector3(-k.c.mu, 0.0, 0.0)).squaredNorm() - bound.radius() * bound.radius();
  };
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6;
    cr3bp::Vector3 a = y.head<3>(), b = y.head<3>();
    a[i] += h;
    b[i] -= h;
    const double gradient = (s_of(a) - s_of(b)) / (2.0 * h);
    EXPECT_NEAR(
        (y_plus[kLr + i] - y[kLr + i]) / k.touch.nu, gradient, 1e-8 * std::abs(gradient) + 1e-12);
  }
  // H(t+) - H(t-) = nu dS/dt = 2 nu d.v, zero at the perigee (to the round-off of H's terms).
  // The two propagations to t_p take different steps: ~1e-12 VU apart.
  EXPECT_LT(std::abs(bound.RadialSpeed(y)), 1e-11);
  EXPECT_LT(std::abs(system.Hamiltonian(y_plus) - system.Hamiltonian(y)), 1e-11);
}

TEST(AltitudeBoundTest, ConstructedSolutionMeetsTheConditions) {
  const Constructed k = Construct(1e-2);
  const shooting::ShootingCostFunction cost(
      k.problem,
      cr3bp::IntegratorOptions::WithTolerance(1e-14),
      shooting::ShootingCostFunction::Clock::time_point::max(),
      1);
  const Eigen::VectorXd r = Residual(cost, UnknownsOf(k));
  // The construction's own integration error over 5 revolutions at 1e-14 (its steps differ from
  // the cost function's: the costate is scaled after the perigee is found), and round-off; the
  // gap row's unit is 1000 km, where 1e-14 LU is 4e-12.
  EXPECT_LT(r.head<shooting::kResidualSize>().lpNorm<Eigen::Infinity>(), 1e-10) << r.transpose();
  EXPECT_LT(std::abs(r[shooting::kResidualSize]), 1e-11);
  EXPECT_LT(std::abs(r[shooting::kResidualSize + 1]), 1e-11);
  // Without the jump the same costates miss the target: the touch is doing real work.
  Unknowns no_jump = UnknownsOf(k);
  no_jump.touch[1] = 0.0;
  EXPECT_GT(Residual(cost, no_jump).head<6>().norm(), 1e-4);
}

// The multi-arc Jacobian (the arcs' STMs chained through the jump's Jacobian, the touch time's
// column J f(y-) - f(y+), the touch rows) against fourth-order central differences.
TEST(AltitudeBoundTest, MultiArcJacobianMatchesCentralDifferences) {
  constexpr double kAgreement = 1e-5;  // relative to the largest entry of each row
  const Constructed k = Construct(1e-2);
  const shooting::ShootingCostFunction cost(
      k.problem,
      cr3bp::IntegratorOptions::WithTolerance(1e-13),
      shooting::ShootingCostFunction::Clock::time_point::max(),
      1);
  const Unknowns u = UnknownsOf(k);
  Eigen::VectorXd r(kRows);
  Eigen::Matrix<double, kRows, 8, Eigen::RowMajor> jz;
  Eigen::Matrix<double, kRows, 1> jt;
  Eigen::Matrix<double, kRows, 2, Eigen::RowMajor> jk;
  const double* parameters[] = {u.z.data(), &u.tf, u.touch};
  double* jacobians[] = {jz.data(), jt.data(), jk.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
  Eigen::Matrix<double, kRows, 11> analytic;
  analytic << jz, jt, jk;
  // Steps relative to the size of each block of unknowns: here |lv| is ~4e-3 of |lr| in the unit
  // form, and the thrust direction -lv/|lv| turns by ~h/|lv| (shooting_test.cc); the touch time by
  // 1e-6 TU keeps the perigee's neighbourhood, where S is quadratic in t.
  // Measured: 1e-5, 1e-6 and 1e-7 all agree to kAgreement; 1e-4 does not (the five revolutions
  // after the touch amplify the second-order terms).
  constexpr double kRelativeStep = 1e-6;
  const double lr_scale = u.z.segment<3>(1).norm();
  const double lv_scale = u.z.segment<3>(4).norm();
  Eigen::Matrix<double, kRows, 11> numeric;
  for (int j = 0; j < 11; ++j) {
    const double size = j == 0 || j == 7 ? std::abs(u.z[j])
                        : j < 4          ? lr_scale
                        : j < 7          ? lv_scale
                        : j == 8         ? u.tf
                        : j == 9         ? 1e-2
                                         : std::abs(u.touch[1]);
    const double step = kRelativeStep * size;
    numeric.col(j) = testing::CentralDifference(
        [&](double h) {
          Unknowns v = u;
          if (j < 8) v.z[j] += h;
          if (j == 8) v.tf += h;
          if (j >= 9) v.touch[j - 9] += h;
          return Residual(cost, v);
        },
        step);
  }
  for (int i = 0; i < kRows; ++i) {
    const double row_scale = analytic.row(i).cwiseAbs().maxCoeff();
    for (int j = 0; j < 11; ++j) {
      EXPECT_TRUE(testing::NearRelative(analytic(i, j), numeric(i, j), kAgreement, row_scale))
          << "d r" << i << " / d p" << j << ": " << analytic(i, j) << " vs " << numeric(i, j);
    }
  }
}

// From a guess 1e-4 off in every unknown the solver lands on the constructed touch solution and
// its re-integration, jumps applied, says converged.
TEST(AltitudeBoundTest, SolverRecoversTheConstructedTouch) {
  const Constructed k = Construct(1e-2);
  const shooting::ShootingSolver solver(k.problem, {});
  indirect::Costate guess = k.lambda * (1.0 + 1e-4);
  guess[0] *= 1.0 - 2e-4;
  const std::vector<Touch> touches = {{k.touch.t * (1.0 + 1e-4), k.touch.nu * (1.0 - 1e-4)}};
  shooting::ShootingSolver::Summary summary;
  const shooting::IndirectSolution s = solver.Solve(guess, k.tf * (1.0 + 1e-4), &summary, touches);
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(s.converged) << summary.BriefReport();
  ASSERT_EQ(s.touches.size(), 1u);
  EXPECT_NEAR(s.tf, k.tf, 1e-9);
  EXPECT_NEAR(s.touches[0].t, k.touch.t, 1e-8);
  EXPECT_TRUE(testing::NearRelative(s.touches[0].nu, k.touch.nu, 1e-6));
  EXPECT_LT((s.lambda0 - k.lambda).norm(), 1e-6 * k.lambda.norm());
  ASSERT_EQ(s.reintegration.touches.size(), 1u);
  EXPECT_LT(std::abs(s.reintegration.touches[0].altitude_km - *k.problem.min_altitude_km), 1e-6);
  EXPECT_LT(std::abs(s.reintegration.touches[0].h_jump), 1e-10);
}

// The sign of nu: with the cost multiplier 1, nu is the time the bound costs per unit of R^2,
// d tf / d(R^2) at a fixed target (the multiplier's sensitivity). A positive nu means raising the
// bound lengthens the transfer, as a constraint that binds must; the wrong sign in the jump would
// give the derivative the opposite sign.
TEST(AltitudeBoundTest, MultiplierIsTheSensitivityOfTfToTheBound) {
  const Constructed k = Construct(1e-2);
  ASSERT_GT(k.touch.nu, 0.0);
  constexpr double kDeltaKm = 0.5;
  double tf_at[2] = {0.0, 0.0};
  double r2_at[2] = {0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    shooting::ShootingProblem p = k.problem;
    p.min_altitude_km = *k.problem.min_altitude_km + (side == 0 ? -kDeltaKm : kDeltaKm);
    shooting::ShootingSolver::Summary summary;
    const shooting::IndirectSolution s = shooting::ShootingSolver(p, {}).Solve(
        k.lambda, k.tf, &summary, std::vector<Touch>{k.touch});
    ASSERT_TRUE(s.converged) << summary.BriefReport();
    tf_at[side] = s.tf;
    r2_at[side] = std::pow(p.Bound().radius(), 2);
  }
  const double slope = (tf_at[1] - tf_at[0]) / (r2_at[1] - r2_at[0]);
  std::printf("d tf / d R^2: %.9e by differences, nu %.9e\n", slope, k.touch.nu);
  // The central difference's O(delta^2) error over a 1 km interval and the solves' 1e-10
  // residuals (measured 8e-8 relative).
  EXPECT_TRUE(testing::NearRelative(slope, k.touch.nu, 1e-6));
}

// The committed 10 N N_rev 5 extremal passes 30 km below the surface; the continuation on the
// bound from its lowest perigee to the case's 200 km ends on a converged extremal whose every
// perigee is at or above the bound, with the touches' multipliers positive and tf longer than the
// unconstrained one's (a binding constraint costs time).
TEST(AltitudeContinuationTest, RaisesThe10NExtremalToTheBound) {
  const cr3bp::Case c = Case10N();
  const shooting::RecordedExtremal file = Committed10N(c);
  const shooting::ShootingProblem problem = shooting::ShootingProblem::FromCase(c);
  const shooting::ShootingSolver::Options options;
  shooting::ShootingSolver::Summary free_summary;
  const shooting::IndirectSolution free =
      shooting::ShootingSolver(problem, options)
          .Solve(file.solution.lambda0, file.solution.tf, &free_summary);
  ASSERT_TRUE(free.converged) << free_summary.BriefReport();
  ASSERT_LT(free.reintegration.min_altitude.earth_km, 0.0);
  shooting::AltitudeContinuationSummary summary;
  const shooting::IndirectSolution s = shooting::SolveWithAltitudeBound(
      problem, options, {}, {}, free, &summary, [](const std::string& line) {
        std::printf("%s\n", line.c_str());
      });
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  ASSERT_TRUE(s.converged);
  EXPECT_GT(s.tf, free.tf);
  ASSERT_FALSE(s.touches.empty());
  for (const Touch& t : s.touches) EXPECT_GT(t.nu, 0.0);
  for (double km : s.reintegration.perigee_km) EXPECT_GT(km, *c.approx.min_altitude_km - 1e-6);
  for (const auto& t : s.reintegration.touches) {
    EXPECT_LT(std::abs(t.altitude_km - *c.approx.min_altitude_km), 1e-6);
    EXPECT_LT(std::abs(t.ds_dt), 1e-9);
    EXPECT_LT(std::abs(t.h_jump), 1e-10);
  }
  EXPECT_LT(s.reintegration.h_drift, 1e-10);
}

// The N_rev 7 family (the published extremal's, tests/data/10N_nrev7_indirect.json, unconstrained):
// its lowest perigee (t = 0.18, 781 km below the surface) touches first, and on the way up the
// first perigee (t = 0.09) falls below the bound and is added as a second touch (shooting/
// README.md's table). With no active-set change allowed the same continuation stalls where the
// second perigee meets the bound, and says so: not converged, the last bound below 200 km.
TEST(AltitudeContinuationTest, AddsATouchOnTheWayAndStallsWithoutTheChange) {
  const cr3bp::Case c = Case10N();
  const shooting::RecordedExtremal file = ReadCommitted(c, "tests/data/10N_nrev7_indirect.json");
  const shooting::ShootingProblem problem = shooting::ShootingProblem::FromCase(c);
  const shooting::ShootingSolver::Options options;
  shooting::ShootingSolver::Summary free_summary;
  const shooting::IndirectSolution free =
      shooting::ShootingSolver(problem, options)
          .Solve(file.solution.lambda0, file.solution.tf, &free_summary);
  ASSERT_TRUE(free.converged) << free_summary.BriefReport();

  shooting::AltitudeContinuationSummary summary;
  const shooting::IndirectSolution s =
      shooting::SolveWithAltitudeBound(problem, options, {}, {}, free, &summary);
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  ASSERT_EQ(summary.changes.size(), 1u);
  EXPECT_EQ(summary.changes[0].rfind("added a touch", 0), 0u) << summary.changes[0];
  ASSERT_EQ(s.touches.size(), 2u);
  EXPECT_LT(s.touches[0].t, 0.1);   // the first perigee, added
  EXPECT_GT(s.touches[1].t, 0.17);  // the lowest, where the continuation started
  for (const Touch& t : s.touches) EXPECT_GT(t.nu, 0.0);
  for (double km : s.reintegration.perigee_km) EXPECT_GT(km, *c.approx.min_altitude_km - 1e-6);

  shooting::AltitudeContinuationOptions no_change;
  no_change.max_changes = 0;
  shooting::AltitudeContinuationSummary stalled;
  const shooting::IndirectSolution last =
      shooting::SolveWithAltitudeBound(problem, options, {}, no_change, free, &stalled);
  EXPECT_EQ(stalled.termination, shooting::AltitudeContinuationTermination::kStalled);
  EXPECT_FALSE(stalled.IsSolutionUsable());
  EXPECT_FALSE(last.converged);
  EXPECT_LT(stalled.reached_bound_km, *c.approx.min_altitude_km);
  EXPECT_GT(stalled.reached_bound_km, summary.start_bound_km);
}

}  // namespace
}  // namespace lt3b
