// The approximate method with the insertion phase free on the halo (approx/README.md, "The free
// insertion phase"): the tau column of the terminal errors against central differences, the
// polar angle of X_h(tau) on one branch along the whole orbit, and a polish from the committed
// fixed-point solution whose end point an independent propagation of the halo confirms.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/halo.h"
#include "cr3bp/integrator.h"
#include "cr3bp/json_io.h"
#include "tests/test_util.h"

namespace lt3b::approx {
namespace {

using lt3b::testing::CentralDifference;

struct FreePhaseCase {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  ApproxSolver::Options options;

  FreePhaseCase() {
    options = ApproxSolver::Options::FromCase(c);
    options.arrival = cr3bp::ResolveArrival(c, cr3bp::Arrival::kHalo);
  }
};

// d e / d tau = -d polar(X_h(tau)) / d tau, against fourth-order central differences of the
// terminal errors themselves (each X_h by its own propagation), at phases around the orbit.
TEST(ApproxFreePhaseTest, PhaseColumnMatchesCentralDifferences) {
  const FreePhaseCase fc;
  const ApproxSolver solver(fc.c, fc.options);
  const PolarState final_state = solver.target_polar();  // any state: e is affine in it
  // 1e-3 TU of a 2.75 TU orbit: the O(h^4) truncation is ~1e-12, and X_h's propagation noise
  // (~1e-13) over h leaves ~1e-10.
  constexpr double kStep = 1e-3;
  constexpr double kAgreement = 1e-7;  // relative to the column's largest entry
  const double period = fc.options.arrival->orbit.period();
  for (const double fraction : {0.0, 0.13, 0.37, 0.5, 0.81}) {
    const double tau = fraction * period;
    Eigen::MatrixXd column;
    solver.TerminalError(final_state, 0, tau, &column);
    ASSERT_EQ(column.rows(), 6);
    ASSERT_EQ(column.cols(), 1);
    const Eigen::Matrix<double, 6, 1> numeric = CentralDifference(
        [&](double h) {
          const TerminalVector e = solver.TerminalError(final_state, 0, tau + h);
          return Eigen::Matrix<double, 6, 1>(
              Eigen::Map<const Eigen::Matrix<double, 6, 1>>(e.data()));
        },
        kStep);
    const double scale = numeric.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 1e-2) << "tau " << tau;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(column(i, 0), numeric[i], kAgreement * scale) << "tau " << tau << ", row " << i;
    }
  }
}

// The target's polar angle stays on the fixed target's branch all along the orbit, so that N_rev
// means the same turns at every phase: the theta error moves continuously, by much less than a
// turn, and returns to its start after a period. An angle wrapped into [0, 2 pi) jumps by 2 pi
// wherever the halo crosses below the Earth-L1 line (y < 0).
TEST(ApproxFreePhaseTest, TargetAngleStaysOnOneBranchAroundTheOrbit) {
  const FreePhaseCase fc;
  const ApproxSolver solver(fc.c, fc.options);
  const PolarState final_state = solver.target_polar();
  const double period = fc.options.arrival->orbit.period();
  constexpr int kSamples = 64;
  double previous = solver.TerminalError(final_state, 0, 0.0)[1];
  const double start = previous;
  double widest = 0.0;
  for (int k = 1; k <= kSamples; ++k) {
    const double theta_error = solver.TerminalError(final_state, 0, period * k / kSamples)[1];
    // The halo spans ~+-0.1 rad of polar angle about the Earth; a 64th of it moves ~0.02 rad.
    EXPECT_LT(std::abs(theta_error - previous), 0.05) << "sample " << k;
    widest = std::max(widest, std::abs(theta_error - start));
    previous = theta_error;
  }
  EXPECT_NEAR(previous, start, 1e-9);
  EXPECT_GT(widest, 1e-2);  // the angle does move along the orbit: the test sees the branch
}

// From the committed 10 N fixed-point solution (tests/data/10N_verify_approx.json, N_rev 5), a few
// steps of the polish with tau free: tf can only fall (the fixed point is a feasible start), tau
// leaves the fixed target's phase, and the end point is on the halo at tau by an independent check,
// the law re-integrated at 1e-14 against X_h(tau) propagated by the core's DOPRI5 from the halo's
// initial state.
TEST(ApproxFreePhaseTest, PolishWithTheFreePhaseEndsOnTheHaloAtTau) {
  FreePhaseCase fc;
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_approx.json";
  const ApproxSolution file =
      ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), fc.c, path);
  ASSERT_FALSE(file.tau);
  fc.options.order_delta = file.law.delta.order();
  fc.options.order_phi = file.law.phi.order();
  fc.options.polisher.max_descent_steps = 4;
  const ApproxSolver solver(fc.c, fc.options);
  ApproxSolver::Summary summary;
  const ApproxSolution s = solver.Polish(file.n_rev, file.tf, file.law, std::nullopt, &summary);
  ASSERT_TRUE(solver.IsFeasible(s)) << ToString(summary.polish.stop);
  ASSERT_TRUE(s.tau);
  EXPECT_EQ(s.n_rev, file.n_rev);
  EXPECT_LT(s.tf, file.tf);
  EXPECT_GT(std::abs(*s.tau - fc.options.arrival->target_tau), 1e-3);

  cr3bp::IntegratorOptions dopri = cr3bp::IntegratorOptions::WithTolerance(1e-14);
  dopri.stepper = cr3bp::StepperKind::kDopri5;
  cr3bp::BallisticState y0;
  const cr3bp::Vector6& x0 = fc.options.arrival->orbit.initial();
  std::copy(x0.data(), x0.data() + 6, y0.begin());
  const cr3bp::Model model{cr3bp::Frame::kSynodic, fc.c.mu, fc.c.units.lu_km, 0.0};
  const auto halo =
      cr3bp::Propagate(cr3bp::BallisticSystem{fc.c.mu}, model, y0, 0.0, *s.tau, dopri);
  ASSERT_TRUE(halo.ok()) << halo.Message();
  const cr3bp::Vector6 on_halo = Eigen::Map<const cr3bp::Vector6>(halo.y.data());
  // X_h(tau) of the solution (RKF78 1e-13) and of DOPRI5 at 1e-14 over |tau| < 1.4 TU.
  EXPECT_LT((s.arrival_state - on_halo).cwiseAbs().maxCoeff(), 1e-10);

  ApproxSolver::Options tight = fc.options;
  tight.polish_propagation.abs_tolerance = tight.polish_propagation.rel_tolerance = 1e-14;
  const ApproxSolution check = ApproxSolver(fc.c, tight).Evaluate(s.n_rev, s.tf, s.law, s.tau);
  const cr3bp::Vector6 end = check.trajectory.back().state;
  // The polish meets the terminal equalities to 1e-11 at 1e-13; 1e-13 against 1e-14 over 5
  // revolutions from a GTO perigee differs by ~1e-9 (approx/README.md, "Known limits").
  constexpr double kReintegration = 1e-8;
  EXPECT_LT((end - on_halo).head<3>().norm(), kReintegration);
  EXPECT_LT((end - on_halo).tail<3>().norm(), kReintegration);
}

}  // namespace
}  // namespace lt3b::approx
