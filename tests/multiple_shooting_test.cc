#include "shooting/multiple_shooting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cr3bp/case.h"
#include "tests/random_extremal.h"
#include "tests/test_util.h"

namespace lt3b::shooting {
namespace {

using indirect::Costate;
using indirect::kLm;
using indirect::kLr;
using indirect::kLv;
using indirect::kStateCostateSize;
using indirect::MinTimePropagator;
using indirect::MinTimeSystem;
using indirect::Propagation;
using indirect::StateCostate;
using lt3b::testing::CentralDifference;
using lt3b::testing::NearRelative;

// The synthetic extremal of shooting_test.cc (a random costate direction from the 10 N perigee,
// fixed seed, lm(tf) = 0 and H(0) = 0 with the multiplier 1), with its samples as the guide and
// its state-costate at the nodes t_k = k tf / K in the unit scale of z.
struct Extremal {
  ShootingProblem problem;
  Costate lambda = Costate::Zero();
  double tf = 0.0;
  cr3bp::Trajectory path;
  std::vector<StateCostate> nodes;  // unit scale
};

Extremal DrawExtremal(std::uint64_t seed, double tf, int segments) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const MinTimeSystem system(c.engine(), c.mu);
  const MinTimePropagator propagator(
      system, cr3bp::IntegratorOptions::WithTolerance(1e-13), c.units.lu_km);
  const lt3b::testing::RandomExtremalStart start = lt3b::testing::DrawExtremalStart(
      seed, tf, /*want_positive=*/true, c.initial, system, propagator);
  Extremal e;
  std::vector<double> stops;
  for (int k = 1; k < segments; ++k) stops.push_back(tf * k / segments);
  stops.push_back(tf);
  const double unit_scale = ToUnitForm(start.y0.tail<7>())[0];
  // The guide is sampled without the stops, so that its samples miss the nodes as an
  // approximate solution's do.
  propagator.Propagate(start.y0, 0.0, tf, &e.path);
  const Propagation run =
      propagator.Propagate(start.y0,
                           0.0,
                           tf,
                           nullptr,
                           stops,
                           [&](int i, const StateCostate& y, const indirect::Matrix14*) {
                             if (i + 1 == segments) return;
                             StateCostate node = y;
                             node.tail<7>() *= unit_scale;
                             e.nodes.push_back(node);
                           });
  e.problem = ShootingProblem::FromCase(c);
  e.problem.target = run.final_state.head<6>();
  e.lambda = start.y0.tail<7>();
  e.tf = tf;
  return e;
}

constexpr std::uint64_t kSeed = 2024;
// As shooting_test.cc: about three revolutions of the GTO, the STM far from the identity.
constexpr double kTf = 1.0;
constexpr int kSegments = 4;

TEST(MultipleShootingSolverTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(MultipleShootingSolver::Options{}.IsValid(&error)) << error;
  MultipleShootingSolver::Options bad;
  bad.segments = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "MultipleShootingSolver::Options::segments must be >= 1, got 0");
  bad = MultipleShootingSolver::Options{};
  bad.linear_solver_type = ceres::ITERATIVE_SCHUR;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error,
            "MultipleShootingSolver::Options::linear_solver_type must be SPARSE_NORMAL_CHOLESKY "
            "or DENSE_QR");
  bad = MultipleShootingSolver::Options{};
  bad.shooting.max_iterations = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error,
            "MultipleShootingSolver::Options::shooting: ShootingSolver::Options::max_iterations "
            "must be >= 1, got 0");
  MultipleShootingSolver::Summary summary;
  EXPECT_EQ(summary.message, "Solve was not called");
  bad = MultipleShootingSolver::Options{};
  bad.num_threads = 0;
  MultipleShootingSolver(ShootingProblem::FromCase(cr3bp::BuiltinCase("10N")), bad)
      .Solve(ToUnitForm(Costate::Ones()), 1.0, {}, &summary);
  EXPECT_EQ(summary.status, ShootingStatus::kInvalidOptions);
  EXPECT_EQ(summary.message, "MultipleShootingSolver::Options::num_threads must be >= 1, got 0");
}

TEST(MultipleShootingSolverTest, WrongNodeCountIsAnInvalidGuess) {
  const Extremal e = DrawExtremal(kSeed, kTf, kSegments);
  MultipleShootingSolver::Options options;
  options.segments = kSegments;
  MultipleShootingSolver::Summary summary;
  MultipleShootingSolver(e.problem, options)
      .Solve(ToUnitForm(e.lambda), e.tf, std::vector<StateCostate>(2), &summary);
  EXPECT_EQ(summary.status, ShootingStatus::kInvalidGuess);
  EXPECT_EQ(summary.message, "expected 3 interior nodes, got 2");
}

// Every block's Jacobian (the segment STMs, the flow times 1/K for tf, -I for the next node, the
// closed-form H row) against fourth-order central differences of its residuals at the synthetic
// extremal's nodes.
TEST(MultipleShootingSolverTest, BlockJacobiansMatchCentralDifferences) {
  // As in shooting_test.cc, steps 1e-3 of each group's size: r, v, m; lr; lv and lm with |lv|.
  // The thrust direction turns by ~h / |lv|, and at the nodes |lv| is 40 times smaller than |lr|
  // (0.08 against 3.3 at t_1): a step scaled with |[lr, lv]|, as z's, leaves 1e-3 errors there.
  constexpr double kRelativeStep = 1e-3;
  constexpr double kAgreement = 1e-5;  // relative to the largest entry of each row
  const Extremal e = DrawExtremal(kSeed, kTf, kSegments);
  const cr3bp::IntegratorOptions propagation = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  const UnitCostate z = ToUnitForm(e.lambda);
  double tf = e.tf;
  // Step sizes of a block's parameters: z, tf or a node.
  auto z_steps = [&]() {
    Eigen::VectorXd h(kUnitCostateSize);
    h.setConstant(kRelativeStep * z.segment<6>(1).norm());
    h[0] = kRelativeStep;
    return h;
  };
  auto node_steps = [&](const StateCostate& y) {
    Eigen::VectorXd h(kStateCostateSize);
    h.segment<3>(0).setConstant(kRelativeStep * y.head<3>().norm());
    h.segment<3>(3).setConstant(kRelativeStep * y.segment<3>(3).norm());
    h[6] = kRelativeStep;
    h.segment<3>(kLr).setConstant(kRelativeStep * y.segment<3>(kLr).norm());
    h.segment<4>(kLv).setConstant(kRelativeStep * y.segment<3>(kLv).norm());
    return h;
  };
  auto check = [&](const ceres::CostFunction& cost,
                   std::vector<double*> parameters,
                   const std::vector<Eigen::VectorXd>& steps,
                   const std::string& name) {
    const int n = cost.num_residuals();
    Eigen::VectorXd r(n);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> analytic;
    std::vector<double*> jacobians;
    for (int32_t size : cost.parameter_block_sizes()) {
      analytic.emplace_back(n, size);
      jacobians.push_back(analytic.back().data());
    }
    ASSERT_TRUE(cost.Evaluate(parameters.data(), r.data(), jacobians.data())) << name;
    for (std::size_t p = 0; p < parameters.size(); ++p) {
      for (int j = 0; j < cost.parameter_block_sizes()[p]; ++j) {
        const Eigen::VectorXd numeric = CentralDifference(
            [&](double h) {
              const double saved = parameters[p][j];
              parameters[p][j] += h;
              Eigen::VectorXd out(n);
              EXPECT_TRUE(cost.Evaluate(parameters.data(), out.data(), nullptr));
              parameters[p][j] = saved;
              return out;
            },
            steps[p][j]);
        for (int i = 0; i < n; ++i) {
          double row_scale = 0.0;
          for (const auto& block : analytic) {
            row_scale = std::max(row_scale, block.row(i).cwiseAbs().maxCoeff());
          }
          EXPECT_TRUE(NearRelative(analytic[p](i, j), numeric[i], kAgreement, row_scale))
              << name << ": d r" << i << " / d p" << p << "[" << j << "]: " << analytic[p](i, j)
              << " vs " << numeric[i];
        }
      }
    }
  };
  using Segment = SegmentCostFunction;
  constexpr double kFraction = 1.0 / kSegments;
  Eigen::VectorXd tf_step(1);
  tf_step[0] = kRelativeStep;
  UnitCostate zz = z;
  std::vector<StateCostate> y = e.nodes;
  check(Segment(
            e.problem, propagation, Segment::Start::kInitialState, Segment::End::kNode, kFraction),
        {zz.data(), &tf, y[0].data()},
        {z_steps(), tf_step, node_steps(y[0])},
        "first segment");
  check(Segment(e.problem, propagation, Segment::Start::kNode, Segment::End::kNode, kFraction),
        {y[0].data(), &tf, y[1].data()},
        {node_steps(y[0]), tf_step, node_steps(y[1])},
        "interior segment");
  check(Segment(e.problem, propagation, Segment::Start::kNode, Segment::End::kTarget, kFraction),
        {y[2].data(), &tf},
        {node_steps(y[2]), tf_step},
        "last segment");
  check(Segment(e.problem, propagation, Segment::Start::kInitialState, Segment::End::kTarget, 1.0),
        {zz.data(), &tf},
        {z_steps(), tf_step},
        "single segment");
  check(StartConditionsCostFunction(e.problem), {zz.data()}, {z_steps()}, "start conditions");
}

// From the extremal's own costates and its samples as the guide, the first guess is the extremal
// itself up to the guide's interpolation: the cubic Hermite between RKF78 steps.
TEST(MultipleShootingSolverTest, InitialNodesFollowTheGuide) {
  // Measured 1.3e-7 of |[r, v, m]| (O(h^4) in the steps at 1e-13; linear interpolation, O(h^2),
  // would not pass); the costates restarted from those states grow it to 2.8e-6 by t_3.
  constexpr double kStateInterpolation = 1e-6;
  constexpr double kCostateRestart = 1e-5;
  const Extremal e = DrawExtremal(kSeed, kTf, kSegments);
  std::vector<StateCostate> nodes;
  ASSERT_TRUE(InitialNodes(e.problem,
                           cr3bp::IntegratorOptions::WithTolerance(1e-13),
                           ToUnitForm(e.lambda),
                           e.tf,
                           e.path,
                           kSegments,
                           &nodes));
  ASSERT_EQ(nodes.size(), e.nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const StateCostate d = nodes[k] - e.nodes[k];
    std::printf("node %zu: state %.3e, costate %.3e (relative)\n",
                k + 1,
                d.head<7>().norm() / e.nodes[k].head<7>().norm(),
                d.tail<7>().norm() / e.nodes[k].tail<7>().norm());
    EXPECT_LT(d.head<7>().norm(), kStateInterpolation * e.nodes[k].head<7>().norm());
    EXPECT_LT(d.tail<7>().norm(), kCostateRestart * e.nodes[k].tail<7>().norm());
  }
}

// From a guess kPerturbation off (relative, every costate and tf) and the extremal's path
// as the guide, multiple shooting alone (no single-shooting finish) recovers lambda(0) and tf,
// and its single re-integration says converged.
TEST(MultipleShootingSolverTest, RecoversASyntheticExtremal) {
  constexpr double kRecovery = 1e-6;
  constexpr double kPerturbation = 1e-2;
  constexpr int kIterationCap = 20;
  const Extremal e = DrawExtremal(kSeed, kTf, kSegments);
  std::mt19937_64 engine(kSeed + 1);
  std::normal_distribution<double> normal;
  Costate guess = e.lambda;
  for (int i = 0; i < 7; ++i) guess[i] *= 1.0 + kPerturbation * normal(engine);
  const double tf_guess = e.tf * (1.0 + kPerturbation);

  MultipleShootingSolver::Options options;
  options.segments = kSegments;
  options.shooting.max_iterations = kIterationCap;
  options.finish_with_single_shooting = false;
  const MultipleShootingSolver solver(e.problem, options);
  MultipleShootingSolver::Summary summary;
  const IndirectSolution s = solver.Solve(guess, tf_guess, e.path, &summary);
  std::printf("%s\n%s\n", summary.BriefReport().c_str(), summary.ceres_report.c_str());
  ASSERT_EQ(summary.status, ShootingStatus::kConverged) << summary.message;
  EXPECT_TRUE(s.converged);
  ASSERT_TRUE(summary.multiple.has_value());
  EXPECT_FALSE(summary.multiple->finished_with_single_shooting);
  // Without a finish every Ceres iteration is the multiple-shooting solve's.
  EXPECT_EQ(summary.iterations, summary.multiple->iterations);
  EXPECT_EQ(summary.multiple->node_defects.size(), static_cast<std::size_t>(kSegments - 1));
  EXPECT_TRUE(NearRelative(s.tf, e.tf, kRecovery));
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(NearRelative(s.lambda0[i], e.lambda[i], kRecovery, e.lambda.norm()))
        << "lambda" << i << ": " << s.lambda0[i] << " vs " << e.lambda[i];
  }
}

// max_wall_s guards multiple shooting as it does single shooting: a microsecond ends the solve in
// the guess's first propagation with the wall-clock status. Unguarded (measured with the guard
// removed), the same call runs Ceres, the re-integration and the single-shooting finish and ends
// kNotConverged, so kTimedOut can only come from the guard.
TEST(MultipleShootingSolverTest, TheWallClockGuardIsItsOwnStatus) {
  constexpr double kGuardS = 1e-6;
  constexpr double kPromptS = 1.0;  // no Ceres solve, no re-integration, no finish
  const Extremal e = DrawExtremal(kSeed, kTf, kSegments);
  MultipleShootingSolver::Options options;
  options.segments = kSegments;
  options.shooting.max_wall_s = kGuardS;
  MultipleShootingSolver::Summary summary;
  const IndirectSolution s =
      MultipleShootingSolver(e.problem, options).Solve(e.lambda, e.tf, e.path, &summary);
  EXPECT_EQ(summary.status, ShootingStatus::kTimedOut) << summary.BriefReport();
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(summary.message.rfind("wall-clock guard: stopped after ", 0), 0u) << summary.message;
  EXPECT_LT(summary.wall_s, kPromptS);
  ASSERT_TRUE(summary.multiple.has_value());
  EXPECT_FALSE(summary.multiple->finished_with_single_shooting);
}

}  // namespace
}  // namespace lt3b::shooting
