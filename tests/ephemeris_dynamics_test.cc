// The ephemeris model's forces, its minimum-time Pontryagin system and STM, and its shooting's
// residuals: the table against ERFA called directly, every derivative against central
// differences, and the model at eps = 0 against the CR3BP seen from the Earth.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "ephemeris/bodies.h"
#include "ephemeris/epoch.h"
#include "ephemeris/forces.h"
#include "ephemeris/min_time_system.h"
#include "indirect/min_time_system.h"
#include "shooting/ephemeris_shooting.h"

namespace lt3b {
namespace {

using ephemeris::EphemerisMinTimeSystem;
using indirect::StateCostate;

const ephemeris::Epoch kEpoch = ephemeris::ParseEpoch("2027-01-15T00:00:00", "epoch");

// The CR3BP extremal the tests start from: 10 N, N_rev 5, without the altitude bound
// (docs/10N/indirect_unconstrained.json).
struct Extremal {
  cr3bp::Case c;
  indirect::Costate lambda0;
  double tf = 0.0;
};

Extremal TenNewtonExtremal() {
  const std::string path =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  Extremal e{cr3bp::BuiltinCase("10N"), indirect::Costate::Zero(), j.at("tf").get<double>()};
  for (int i = 0; i < 7; ++i) e.lambda0[i] = j.at("lambda0").at(i).get<double>();
  return e;
}

// A state-costate of the extremal's image, 0.3 TU into the transfer (between the Earth and the
// Moon, thrusting), at which the local derivatives are checked.
StateCostate SamplePoint(const Extremal& e, const ephemeris::ForceModel& model) {
  const indirect::MinTimeSystem system(e.c.engine(), e.c.mu, 1.0);
  const indirect::MinTimePropagator propagator(
      system, cr3bp::IntegratorOptions::WithTolerance(1e-13), e.c.units.lu_km);
  StateCostate y;
  y << e.c.initial, 1.0, e.lambda0;
  const double t = 0.3;
  const StateCostate synodic = propagator.Propagate(y, 0.0, t).final_state;
  return ephemeris::CircularImage(model.axes0(), e.c.mu).ToInertial(synodic, t);
}

// Relative comparison falling back to absolute near zero (STYLE.md, "Tolerances").
double Scaled(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// The table's error against ERFA is ERFA's own evaluation noise: eraMoon98's positions scatter by
// ~3e-7 km about any smooth curve (measured with the same 8-node Lagrange interpolation at node
// spacings of 900, 1800, 3600 and 7200 s: 3.6e-7, 2.9e-7, 2.9e-7, 3.5e-7 km, where truncation
// would fall as h^8), so the bound is three times that; eraEpv00's scatter at 1.5e8 km is ~7e-6
// km. The velocities are compared with a fourth-order difference of ERFA's positions over 60 s,
// which carries that scatter divided by 60 s times the stencil's weight (~1.5): 8e-9 km/s for
// the Moon and 2e-7 km/s for the Sun, bounded at three times that.
constexpr double kMoonTableKm = 1e-6;
constexpr double kSunTableKm = 3e-5;
constexpr double kMoonTableKms = 2.5e-8;
constexpr double kSunTableKms = 6e-7;

TEST(BodyTableTest, MatchesErfaOverAMonthBetweenItsNodes) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const double month_tu = 30.0 * 86400.0 / c.units.tu_s;
  const ephemeris::BodyTable table(kEpoch, c.units, month_tu);
  double moon_km = 0.0, sun_km = 0.0, moon_kms = 0.0, sun_kms = 0.0;
  // 1.7 h apart: most samples fall between nodes, at every phase of the stencil.
  for (double s = 0.0; s <= 30.0 * 86400.0; s += 6120.0) {
    ephemeris::BodyStates states;
    ASSERT_TRUE(table.At(s / c.units.tu_s, &states));
    const auto position = [&](double ds, bool moon) {
      const ephemeris::Epoch at = kEpoch.Plus(s + ds);
      return (moon ? ephemeris::MoonState(at) : ephemeris::SunState(at)).position_km;
    };
    const auto rate = [&](bool moon) {
      constexpr double h = 60.0;
      return ((8.0 * (position(h, moon) - position(-h, moon)) -
               (position(2 * h, moon) - position(-2 * h, moon))) /
              (12.0 * h))
          .eval();
    };
    const double vu = c.units.lu_km / c.units.tu_s;
    moon_km = std::max(moon_km, (states.moon_r * c.units.lu_km - position(0, true)).norm());
    sun_km = std::max(sun_km, (states.sun_r * c.units.lu_km - position(0, false)).norm());
    moon_kms = std::max(moon_kms, (states.moon_v * vu - rate(true)).norm());
    sun_kms = std::max(sun_kms, (states.sun_v * vu - rate(false)).norm());
  }
  std::printf("table vs ERFA: Moon %.2e km %.2e km/s, Sun %.2e km %.2e km/s\n",
              moon_km,
              moon_kms,
              sun_km,
              sun_kms);
  EXPECT_LT(moon_km, kMoonTableKm);
  EXPECT_LT(sun_km, kSunTableKm);
  EXPECT_LT(moon_kms, kMoonTableKms);
  EXPECT_LT(sun_kms, kSunTableKms);
  ephemeris::BodyStates outside;
  EXPECT_FALSE(table.At(table.last_tu() + 1e-3, &outside));
  EXPECT_FALSE(table.At(table.first_tu() - 1e-3, &outside));
}

TEST(BodyTableTest, RefusesASpanBeyondTheEphemerisValidity) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ephemeris::Epoch late = ephemeris::ParseEpoch("2100-12-30T00:00:00", "--epoch");
  EXPECT_THROW({ const ephemeris::BodyTable table(late, c.units, 3.0, "--epoch"); }, InputError);
}

// Central differences at h: truncation h^2 |f'''| / 6 ~ 1e-12 and round-off 1e-16 / h ~ 1e-10
// of the derivatives' scale; 1e-7 leaves room for the scale of the Sun's terms.
constexpr double kDifferenceStep = 1e-6;
constexpr double kDifferenceTolerance = 1e-7;

class EphemerisSystemTest : public ::testing::Test {
 protected:
  EphemerisSystemTest()
      : e_(TenNewtonExtremal()),
        model_(kEpoch, e_.c.mu, e_.c.units, 3.0),
        system_(e_.c.engine(), model_, 0.7, 1.0),
        y_(SamplePoint(e_, model_)) {}

  Extremal e_;
  ephemeris::ForceModel model_;
  EphemerisMinTimeSystem system_;
  StateCostate y_;
  double t_ = 0.9;
};

TEST_F(EphemerisSystemTest, StateAndCostateEquationsAreTheHamiltoniansGradients) {
  const StateCostate f = system_.Derivative(t_, y_);
  for (int i = 0; i < indirect::kStateCostateSize; ++i) {
    StateCostate plus = y_, minus = y_;
    plus[i] += kDifferenceStep;
    minus[i] -= kDifferenceStep;
    const double dh =
        (system_.Hamiltonian(t_, plus) - system_.Hamiltonian(t_, minus)) / (2 * kDifferenceStep);
    // x' = dH/dlambda, lambda' = -dH/dx.
    const double expected = i < 7 ? -f[i + 7] : f[i - 7];
    EXPECT_LT(Scaled(dh, expected), kDifferenceTolerance) << "component " << i;
  }
}

TEST_F(EphemerisSystemTest, JacobianEpsAndTimeDerivativesMatchDifferences) {
  const indirect::Matrix14 a = system_.Jacobian(t_, y_);
  for (int j = 0; j < indirect::kStateCostateSize; ++j) {
    StateCostate plus = y_, minus = y_;
    plus[j] += kDifferenceStep;
    minus[j] -= kDifferenceStep;
    const StateCostate column =
        (system_.Derivative(t_, plus) - system_.Derivative(t_, minus)) / (2 * kDifferenceStep);
    for (int i = 0; i < indirect::kStateCostateSize; ++i) {
      EXPECT_LT(Scaled(a(i, j), column[i]), kDifferenceTolerance) << i << ", " << j;
    }
  }
  const EphemerisMinTimeSystem up(e_.c.engine(), model_, 0.7 + kDifferenceStep, 1.0);
  const EphemerisMinTimeSystem down(e_.c.engine(), model_, 0.7 - kDifferenceStep, 1.0);
  const StateCostate d_eps =
      (up.Derivative(t_, y_) - down.Derivative(t_, y_)) / (2 * kDifferenceStep);
  const StateCostate exact = system_.EpsDerivative(t_, y_);
  for (int i = 0; i < indirect::kStateCostateSize; ++i) {
    EXPECT_LT(Scaled(exact[i], d_eps[i]), kDifferenceTolerance) << "eps, component " << i;
  }
  const double dh_dt = (system_.Hamiltonian(t_ + kDifferenceStep, y_) -
                        system_.Hamiltonian(t_ - kDifferenceStep, y_)) /
                       (2 * kDifferenceStep);
  EXPECT_LT(Scaled(system_.HamiltonianTimeRate(t_, y_), dh_dt), kDifferenceTolerance);
}

// The STM and psi against central differences of whole propagations at 1e-13 over 0.5 TU (a
// perigee pass): the state's columns at h = 1e-6 (at 1e-5 the second-order terms of the pass
// show, 6e-5 of the columns' scale), their noise ~1e-13 / 2e-6 = 5e-8; eps enters weakly (psi
// ~0.05) and at h = 1e-6 its noise reached 4e-6 of it, so h = 1e-5 there.
constexpr double kStmDifferenceStep = 1e-6;
constexpr double kEpsDifferenceStep = 1e-5;
constexpr double kStmTolerance = 1e-6;

TEST_F(EphemerisSystemTest, StmAndEpsColumnMatchDifferencesOfPropagations) {
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  const auto run = [&](double eps) {
    const EphemerisMinTimeSystem s(e_.c.engine(), model_, eps, 1.0);
    return ephemeris::EphemerisPropagator(s, o, e_.c.units.lu_km);
  };
  const double t1 = t_ + 0.5;
  const ephemeris::EpsPropagation exact = run(0.7).PropagateWithStm(y_, t_, t1);
  ASSERT_EQ(exact.status, cr3bp::PropagationStatus::kReachedEnd);
  const double scale = exact.stm.cwiseAbs().maxCoeff();
  for (int j = 0; j < indirect::kStateCostateSize; ++j) {
    StateCostate plus = y_, minus = y_;
    plus[j] += kStmDifferenceStep;
    minus[j] -= kStmDifferenceStep;
    const StateCostate column = (run(0.7).Propagate(plus, t_, t1).final_state -
                                 run(0.7).Propagate(minus, t_, t1).final_state) /
                                (2 * kStmDifferenceStep);
    EXPECT_LT((exact.stm.col(j) - column).norm() / scale, kStmTolerance) << "column " << j;
  }
  const StateCostate d_eps = (run(0.7 + kEpsDifferenceStep).Propagate(y_, t_, t1).final_state -
                              run(0.7 - kEpsDifferenceStep).Propagate(y_, t_, t1).final_state) /
                             (2 * kEpsDifferenceStep);
  EXPECT_LT((exact.d_eps - d_eps).norm() / std::max(1.0, d_eps.norm()), kStmTolerance);
}

// Both integrations at RKF78 1e-13 over 1.64 TU and five revolutions: the re-integrations of
// the CR3BP solve at 1e-13 and 1e-14 differ by ~1e-10 LU at the end (shooting/README.md), the
// convergence threshold is 1e-9 LU and VU.
constexpr double kSameFlow = 1e-9;

TEST(EphemerisHomotopyTest, AtEpsZeroThePropagationIsTheMappedCr3bpOne) {
  const Extremal e = TenNewtonExtremal();
  const ephemeris::ForceModel model(kEpoch, e.c.mu, e.c.units, 2.0);
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  const indirect::MinTimeSystem cr3bp_system(e.c.engine(), e.c.mu, 1.0);
  StateCostate y;
  y << e.c.initial, 1.0, e.lambda0;
  const StateCostate synodic_end = indirect::MinTimePropagator(cr3bp_system, o, e.c.units.lu_km)
                                       .Propagate(y, 0.0, e.tf)
                                       .final_state;
  const ephemeris::CircularImage image(model.axes0(), e.c.mu);
  const EphemerisMinTimeSystem system(e.c.engine(), model, 0.0, 1.0);
  const indirect::Propagation run = ephemeris::EphemerisPropagator(system, o, e.c.units.lu_km)
                                        .Propagate(image.ToInertial(y, 0.0), 0.0, e.tf);
  ASSERT_EQ(run.status, cr3bp::PropagationStatus::kReachedEnd);
  const StateCostate mapped_end = image.ToInertial(synodic_end, e.tf);
  EXPECT_LT((run.final_state.head<3>() - mapped_end.head<3>()).norm(), kSameFlow);
  EXPECT_LT((run.final_state.segment<3>(3) - mapped_end.segment<3>(3)).norm(), kSameFlow);
  EXPECT_LT(std::abs(run.final_state[6] - mapped_end[6]), kSameFlow);
  // The costates' scale is |lambda| ~ 60 on this extremal.
  const double costate_scale = mapped_end.tail<7>().norm();
  EXPECT_LT((run.final_state.tail<7>() - mapped_end.tail<7>()).norm() / costate_scale, kSameFlow);
}

// The shooting's residuals at eps = 0 of the CR3BP extremal's image are the CR3BP's own: its
// end point within the convergence threshold (1e-9, unit form scales them by 1/|[1, lambda]|),
// lm(tf) and the transversality at the CR3BP's integration error.
TEST(EphemerisShootingTest, TheMappedCr3bpExtremalSolvesTheProblemAtEpsZero) {
  const Extremal e = TenNewtonExtremal();
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(e.c, kEpoch, 2.0, "epoch");
  const shooting::UnitCostate z = shooting::MappedUnitCostate(problem, e.lambda0);
  const shooting::EphemerisCostFunction cost(
      problem, cr3bp::IntegratorOptions::WithTolerance(1e-13), 0.0);
  const double* const parameters[] = {z.data(), &e.tf};
  shooting::Residuals r;
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
  EXPECT_LT(r.head<8>().cwiseAbs().maxCoeff(), kSameFlow) << r.transpose();
  EXPECT_LT(std::abs(r[8]), 1e-15);
}

// The cost function's Jacobian, eps column included, against central differences of its
// residuals, at the mapped extremal's costates with the arc cut at 0.6 TU (a point of the moving
// target is as good a test of the formulas as its own, and the full arc's end moves by 1e5 LU
// per unit of lv(0), beyond what a difference resolves): the residuals' integration noise
// (~1e-12 at 1e-13) over 2h. The unit costates' columns reach 1e5 (a step of 1e-6 in z moves
// the end by 0.2 VU, well beyond the linear range): h = 1e-8 there, noise ~5e-5 of a column of
// >= 1e2; tf and eps at h = 1e-6, noise ~5e-7 absolute, truncation h^2 |F'''| ~ 1e-12.
constexpr double kCostStepZ = 1e-8;
constexpr double kCostStep = 1e-6;
constexpr double kCostTolerance = 1e-5;

TEST(EphemerisShootingTest, TheJacobianMatchesDifferencesOfTheResiduals) {
  const Extremal e = TenNewtonExtremal();
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(e.c, kEpoch, 2.0, "epoch");
  Eigen::Matrix<double, 10, 1> w;
  w << shooting::MappedUnitCostate(problem, e.lambda0), 0.6, 0.5;
  const cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  const auto residuals = [&](const Eigen::Matrix<double, 10, 1>& x) {
    const double* const parameters[] = {x.data(), x.data() + 8};
    shooting::Residuals r;
    EXPECT_TRUE(
        shooting::EphemerisCostFunction(problem, o, x[9]).Evaluate(parameters, r.data(), nullptr));
    return r;
  };
  shooting::Residuals r, d_eps;
  shooting::JacobianZ jz;
  shooting::JacobianTf jt;
  double* jacobians[] = {jz.data(), jt.data()};
  const double* const parameters[] = {w.data(), w.data() + 8};
  ASSERT_TRUE(shooting::EphemerisCostFunction(problem, o, w[9])
                  .EvaluateWithEpsDerivative(parameters, r.data(), jacobians, d_eps.data()));
  Eigen::Matrix<double, 9, 10> exact;
  exact << jz, jt, d_eps;
  for (int j = 0; j < 10; ++j) {
    Eigen::Matrix<double, 10, 1> plus = w, minus = w;
    const double h = j < 8 ? kCostStepZ : kCostStep;
    plus[j] += h;
    minus[j] -= h;
    const shooting::Residuals column = (residuals(plus) - residuals(minus)) / (2 * h);
    const double scale = std::max(1.0, column.cwiseAbs().maxCoeff());
    EXPECT_LT((exact.col(j) - column).cwiseAbs().maxCoeff() / scale, kCostTolerance)
        << "column " << j << "\nexact " << exact.col(j).transpose() << "\ndiff  "
        << column.transpose();
  }
}

}  // namespace
}  // namespace lt3b
