// The ephemeris model's minimum-fuel Pontryagin system and its shooting: the state and costate
// equations against the Hamiltonian's gradients, the Jacobian, the eps column, the STM across
// switches and across the smoothed throttle's ramp against central differences, the CR3BP fuel
// extremal's image at eps = 0, and the shooting's Jacobian against differences of its residuals.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "ephemeris/epoch.h"
#include "ephemeris/forces.h"
#include "ephemeris/fuel_system.h"
#include "ephemeris/min_time_system.h"
#include "indirect/fuel_system.h"
#include "shooting/ephemeris_shooting.h"

namespace lt3b {
namespace {

using ephemeris::EphemerisFuelPropagator;
using ephemeris::EphemerisFuelSystem;
using indirect::StateCostate;

const ephemeris::Epoch kEpoch = ephemeris::ParseEpoch("2027-01-15T00:00:00", "epoch");

// The CR3BP fuel extremal the tests start from: 10 N, N_rev 5 without the bound, at 1.1 tf_min,
// bang-bang with 12 switches (docs/10N/fuel/fuel.json).
struct FuelExtremal {
  cr3bp::Case c;
  indirect::Costate lambda0;
  double tf = 0.0;
  int switches = 0;
};

FuelExtremal TenNewtonFuel() {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_fuel.json";
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  FuelExtremal e{cr3bp::BuiltinCase("10N"),
                 indirect::Costate::Zero(),
                 j.at("tf").get<double>(),
                 static_cast<int>(j.at("switches").size())};
  for (int i = 0; i < 7; ++i) e.lambda0[i] = j.at("lambda0").at(i).get<double>();
  return e;
}

const cr3bp::IntegratorOptions kPropagation = cr3bp::IntegratorOptions::WithTolerance(1e-13);

// The CR3BP extremal at t synodic, and its image in the circling frame.
StateCostate CircularPoint(const FuelExtremal& e, const ephemeris::ForceModel& model, double t) {
  const indirect::FuelSystem system(e.c.engine(), e.c.mu, 0.0);
  StateCostate synodic;
  synodic << e.c.initial, 1.0, e.lambda0;
  if (t > 0.0) {
    synodic = indirect::FuelPropagator(system, kPropagation, e.c.units.lu_km)
                  .Propagate(synodic, 0.0, t, false)
                  .final_state;
  }
  return ephemeris::CircularImage(model.axes0(), e.c.mu).ToInertial(synodic, t);
}

double Scaled(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// Central differences at h = 1e-6: truncation h^2 |f'''| / 6 ~ 1e-12, round-off 1e-16 / h ~ 1e-10
// of the derivatives' scale (ephemeris_dynamics_test's bound, the same forces).
constexpr double kDifferenceStep = 1e-6;
constexpr double kDifferenceTolerance = 1e-7;
constexpr double kEps = 0.7;

class EphemerisFuelSystemTest : public ::testing::Test {
 protected:
  EphemerisFuelSystemTest()
      : e_(TenNewtonFuel()),
        model_(kEpoch, e_.c.mu, e_.c.units, 3.0),
        y_(CircularPoint(e_, model_, 0.3)) {
    // A smoothing that puts the point on the throttle's ramp, u = 0.25 or 0.75, so that the ramp's
    // gradient is in A.
    const double s = indirect::FuelSystem(e_.c.engine(), e_.c.mu, 0.0).SwitchingFunction(y_);
    ramp_ = 2.0 * std::abs(s);
  }

  EphemerisFuelSystem System(double smoothing, double eps = kEps) const {
    return EphemerisFuelSystem(e_.c.engine(), model_, eps, smoothing);
  }

  FuelExtremal e_;
  ephemeris::ForceModel model_;
  StateCostate y_;
  double ramp_ = 0.0;
  double t_ = 0.9;
};

TEST_F(EphemerisFuelSystemTest, ThePointIsOnTheRampOfTheSmoothedThrottle) {
  const double u = System(ramp_).Throttle(y_);
  EXPECT_GT(ramp_, 1e-3);
  EXPECT_TRUE(std::abs(u - 0.25) < 1e-12 || std::abs(u - 0.75) < 1e-12) << u;
}

TEST_F(EphemerisFuelSystemTest, StateAndCostateEquationsAreTheHamiltoniansGradients) {
  // Bang-bang (u constant away from S = 0) and smoothed (dH/du = 0 on the ramp: the throttle's
  // own variation drops out of H's gradient).
  for (const double smoothing : {0.0, ramp_}) {
    const EphemerisFuelSystem system = System(smoothing);
    const StateCostate f = system.Derivative(t_, y_);
    for (int i = 0; i < indirect::kStateCostateSize; ++i) {
      StateCostate plus = y_, minus = y_;
      plus[i] += kDifferenceStep;
      minus[i] -= kDifferenceStep;
      const double dh =
          (system.Hamiltonian(t_, plus) - system.Hamiltonian(t_, minus)) / (2 * kDifferenceStep);
      const double expected = i < 7 ? -f[i + 7] : f[i - 7];
      EXPECT_LT(Scaled(dh, expected), kDifferenceTolerance)
          << "smoothing " << smoothing << ", component " << i;
    }
  }
}

TEST_F(EphemerisFuelSystemTest, JacobianEpsAndTimeDerivativesMatchDifferences) {
  for (const double smoothing : {0.0, ramp_}) {
    const EphemerisFuelSystem system = System(smoothing);
    const indirect::Matrix14 a = system.Jacobian(t_, y_);
    for (int j = 0; j < indirect::kStateCostateSize; ++j) {
      StateCostate plus = y_, minus = y_;
      plus[j] += kDifferenceStep;
      minus[j] -= kDifferenceStep;
      const StateCostate column =
          (system.Derivative(t_, plus) - system.Derivative(t_, minus)) / (2 * kDifferenceStep);
      for (int i = 0; i < indirect::kStateCostateSize; ++i) {
        EXPECT_LT(Scaled(a(i, j), column[i]), kDifferenceTolerance)
            << "smoothing " << smoothing << ": " << i << ", " << j;
      }
    }
    const StateCostate d_eps = (System(smoothing, kEps + kDifferenceStep).Derivative(t_, y_) -
                                System(smoothing, kEps - kDifferenceStep).Derivative(t_, y_)) /
                               (2 * kDifferenceStep);
    const StateCostate exact = system.EpsDerivative(t_, y_);
    for (int i = 0; i < indirect::kStateCostateSize; ++i) {
      EXPECT_LT(Scaled(exact[i], d_eps[i]), kDifferenceTolerance) << "eps, component " << i;
    }
    const double dh_dt = (system.Hamiltonian(t_ + kDifferenceStep, y_) -
                          system.Hamiltonian(t_ - kDifferenceStep, y_)) /
                         (2 * kDifferenceStep);
    EXPECT_LT(Scaled(system.HamiltonianTimeRate(t_, y_), dh_dt), kDifferenceTolerance);
  }
}

// The STM and psi against central differences of whole propagations at 1e-13 (the min-time
// system's bound, ephemeris_dynamics_test.cc). Bang-bang from the departure over 0.2 TU, across the
// extremal's first three switches (0.025, 0.089, 0.145 TU), where only the saltation matrices join
// the arcs' STMs: from the perigee the end moves at second order in x(0), measured 0.12, 9.6e-3
// and 5.9e-6 of the column at h = 1e-5, 1e-6 and 1e-7 (the truncation's h^2), so h = 1e-8, its
// noise ~1e-13 / 2e-8 = 5e-6 of an entry, against columns of 1e2-1e4. Smoothed from the ramp's
// point over 0.5 TU at a smoothing wide enough that u stays inside (0, 1) along the arc (checked
// at every step): the ramp's du/dy in A, at h = 1e-6 as the min-time test.
constexpr double kSwitchedStmStep = 1e-8;
constexpr double kStmDifferenceStep = 1e-6;
// psi is ~0.05 of the state columns (eps enters weakly): below 3e-5 the difference's noise
// dominates (1.1e-6 of it at 1e-5, 1.8e-6 at 3e-6), so h = 1e-4, truncation h^2 ~ 1e-8.
constexpr double kEpsDifferenceStep = 1e-4;
constexpr double kStmTolerance = 1e-6;

void ExpectStmMatchesDifferences(const FuelExtremal& e,
                                 const ephemeris::ForceModel& model,
                                 double smoothing,
                                 double h,
                                 const StateCostate& y0,
                                 double t0,
                                 double t1,
                                 int min_switches) {
  const auto run = [&](double eps) {
    return EphemerisFuelPropagator(
        EphemerisFuelSystem(e.c.engine(), model, eps, smoothing), kPropagation, e.c.units.lu_km);
  };
  const indirect::FuelPropagation exact = run(kEps).Propagate(y0, t0, t1, true);
  ASSERT_TRUE(exact.ok()) << cr3bp::ToString(exact.status) << ": " << exact.detail;
  EXPECT_GE(static_cast<int>(exact.switches.size()), min_switches);
  const double scale = exact.stm.cwiseAbs().maxCoeff();
  for (int j = 0; j < indirect::kStateCostateSize; ++j) {
    StateCostate plus = y0, minus = y0;
    plus[j] += h;
    minus[j] -= h;
    const indirect::FuelPropagation p = run(kEps).Propagate(plus, t0, t1, false);
    const indirect::FuelPropagation m = run(kEps).Propagate(minus, t0, t1, false);
    ASSERT_TRUE(p.ok() && m.ok());
    ASSERT_EQ(p.switches.size(), exact.switches.size());
    const StateCostate column = (p.final_state - m.final_state) / (2 * h);
    EXPECT_LT((exact.stm.col(j) - column).norm() / scale, kStmTolerance)
        << "smoothing " << smoothing << ", column " << j;
  }
  const StateCostate d_eps =
      (run(kEps + kEpsDifferenceStep).Propagate(y0, t0, t1, false).final_state -
       run(kEps - kEpsDifferenceStep).Propagate(y0, t0, t1, false).final_state) /
      (2 * kEpsDifferenceStep);
  EXPECT_LT((exact.d_eps - d_eps).norm() / std::max(1.0, d_eps.norm()), kStmTolerance)
      << "smoothing " << smoothing;
}

TEST_F(EphemerisFuelSystemTest, BangBangStmAcrossSwitchesMatchesDifferences) {
  ExpectStmMatchesDifferences(
      e_, model_, 0.0, kSwitchedStmStep, CircularPoint(e_, model_, 0.0), 0.0, 0.2, 3);
}

constexpr double kWideRamp = 5.0;

TEST_F(EphemerisFuelSystemTest, SmoothedStmOnTheRampMatchesDifferences) {
  std::vector<indirect::FuelSample> samples;
  const EphemerisFuelPropagator propagator(System(kWideRamp), kPropagation, e_.c.units.lu_km);
  ASSERT_TRUE(propagator.Propagate(y_, t_, t_ + 0.5, false, &samples).ok());
  for (const indirect::FuelSample& s : samples) {
    ASSERT_TRUE(s.u > 0.0 && s.u < 1.0) << "u " << s.u << " at t " << s.t;
  }
  ExpectStmMatchesDifferences(e_, model_, kWideRamp, kStmDifferenceStep, y_, t_, t_ + 0.5, 0);
}

// At eps = 0 the model is the CR3BP seen from the Earth: the image of the fuel extremal ends on
// the image of its CR3BP end and switches at the same instants. Both at RKF78 1e-13 over 1.8 TU;
// the CR3BP re-integrations at 1e-13 and 1e-14 differ by ~1e-10 (shooting/README.md), and a
// switch's time by its S error over |dS/dt| >= 3.4 (the file's min_switch_rate).
constexpr double kSameFlow = 1e-9;

TEST(EphemerisFuelHomotopyTest, AtEpsZeroThePropagationIsTheMappedCr3bpOne) {
  const FuelExtremal e = TenNewtonFuel();
  const ephemeris::ForceModel model(kEpoch, e.c.mu, e.c.units, 2.5);
  const indirect::FuelSystem cr3bp_system(e.c.engine(), e.c.mu, 0.0);
  StateCostate y;
  y << e.c.initial, 1.0, e.lambda0;
  const indirect::FuelPropagation synodic =
      indirect::FuelPropagator(cr3bp_system, kPropagation, e.c.units.lu_km)
          .Propagate(y, 0.0, e.tf, false);
  ASSERT_TRUE(synodic.ok());
  ASSERT_EQ(static_cast<int>(synodic.switches.size()), e.switches);
  const ephemeris::CircularImage image(model.axes0(), e.c.mu);
  const indirect::FuelPropagation run =
      EphemerisFuelPropagator(
          EphemerisFuelSystem(e.c.engine(), model, 0.0, 0.0), kPropagation, e.c.units.lu_km)
          .Propagate(image.ToInertial(y, 0.0), 0.0, e.tf, false);
  ASSERT_TRUE(run.ok()) << run.detail;
  ASSERT_EQ(run.switches.size(), synodic.switches.size());
  for (std::size_t k = 0; k < run.switches.size(); ++k) {
    EXPECT_LT(std::abs(run.switches[k].t - synodic.switches[k].t), kSameFlow) << "switch " << k;
    EXPECT_EQ(run.switches[k].to_on, synodic.switches[k].to_on);
  }
  const StateCostate mapped_end = image.ToInertial(synodic.final_state, e.tf);
  EXPECT_LT((run.final_state.head<3>() - mapped_end.head<3>()).norm(), kSameFlow);
  EXPECT_LT((run.final_state.segment<3>(3) - mapped_end.segment<3>(3)).norm(), kSameFlow);
  EXPECT_LT(std::abs(run.final_state[6] - mapped_end[6]), kSameFlow);
  const double costate_scale = mapped_end.tail<7>().norm();
  EXPECT_LT((run.final_state.tail<7>() - mapped_end.tail<7>()).norm() / costate_scale, kSameFlow);
}

// The fuel shooting's residuals at eps = 0 of the CR3BP extremal's image: the file's own
// re-integration errors (6e-11 LU, 1.7e-10 VU, lm 2e-12), within the fuel rule's 1e-8.
constexpr double kFuelRule = 1e-8;

TEST(EphemerisFuelShootingTest, TheMappedCr3bpExtremalSolvesTheProblemAtEpsZero) {
  const FuelExtremal e = TenNewtonFuel();
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(e.c, kEpoch, 2.5, "epoch");
  const shooting::FuelEvaluation f = shooting::EvaluateEphemerisFuel(
      problem, kPropagation, shooting::MappedCostate(problem, e.lambda0), e.tf, 0.0, 0.0, false);
  ASSERT_TRUE(f.ok) << f.detail;
  EXPECT_EQ(f.switches, e.switches);
  EXPECT_LT(f.residual.cwiseAbs().maxCoeff(), kFuelRule) << f.residual.transpose();
}

// The Jacobian's columns (lambda, tf, eps) against central differences of the residuals,
// bang-bang, on the arc cut at 0.3 TU (four switches; over the whole arc lv(0) moves the end by
// more than a difference resolves, as in ephemeris_dynamics_test's shooting test): noise ~1e-12 /
// 2h with h = 1e-7 in lambda (columns of >= 1), 1e-6 in tf and eps.
constexpr double kCostStepLambda = 1e-7;
constexpr double kCostStep = 1e-6;
constexpr double kCostTolerance = 1e-5;

TEST(EphemerisFuelShootingTest, TheJacobianMatchesDifferencesOfTheResiduals) {
  const FuelExtremal e = TenNewtonFuel();
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(e.c, kEpoch, 2.5, "epoch");
  Eigen::Matrix<double, 9, 1> w;
  w << shooting::MappedCostate(problem, e.lambda0), 0.3, 0.5;
  const auto evaluate = [&](const Eigen::Matrix<double, 9, 1>& x, bool with_jacobian) {
    return shooting::EvaluateEphemerisFuel(
        problem, kPropagation, indirect::Costate(x.head<7>()), x[7], x[8], 0.0, with_jacobian);
  };
  const shooting::FuelEvaluation exact = evaluate(w, true);
  ASSERT_TRUE(exact.ok) << exact.detail;
  EXPECT_GE(exact.switches, 4);
  Eigen::Matrix<double, 7, 9> jacobian;
  jacobian << exact.d_lambda, exact.d_tf, exact.d_eps;
  for (int j = 0; j < 9; ++j) {
    Eigen::Matrix<double, 9, 1> plus = w, minus = w;
    const double h = j < 7 ? kCostStepLambda : kCostStep;
    plus[j] += h;
    minus[j] -= h;
    const shooting::FuelEvaluation p = evaluate(plus, false), m = evaluate(minus, false);
    ASSERT_TRUE(p.ok && m.ok);
    ASSERT_EQ(p.switches, exact.switches);
    const shooting::FuelVector column = (p.residual - m.residual) / (2 * h);
    const double scale = std::max(1.0, column.cwiseAbs().maxCoeff());
    EXPECT_LT((jacobian.col(j) - column).cwiseAbs().maxCoeff() / scale, kCostTolerance)
        << "column " << j << "\nexact " << jacobian.col(j).transpose() << "\ndiff  "
        << column.transpose();
  }
}

}  // namespace
}  // namespace lt3b
