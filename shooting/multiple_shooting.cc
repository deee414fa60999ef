#include "shooting/multiple_shooting.h"

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "cr3bp/dynamics.h"
#include "shooting/solve_support.h"

namespace lt3b::shooting {
namespace {

using indirect::kLm;
using indirect::kLr;
using indirect::kLv;
using indirect::kStateCostateSize;
using indirect::StateCostate;

constexpr int kTargetResidualSize = 7;  // r - rf, v - vf, lm
// The rows of y(end) that the target residuals take.
constexpr std::array<int, kTargetResidualSize> kTargetRows = {0, 1, 2, 3, 4, 5, kLm};

using internal::ResidualCallback;
using internal::Seconds;

// The guide's synodic state and mass at time t, clamped to its span: cubic Hermite between the
// two samples around t, of the position with the velocity, and of the velocity with the
// acceleration of the samples' own thrust.
indirect::State GuideState(const cr3bp::Trajectory& guide,
                           double t,
                           const cr3bp::Engine& engine,
                           double mu) {
  const auto& samples = guide.samples;
  t = std::clamp(t, samples.front().t, samples.back().t);
  const auto after =
      std::upper_bound(samples.begin() + 1,
                       samples.end() - 1,
                       t,
                       [](double value, const cr3bp::TrajectorySample& s) { return value < s.t; });
  const cr3bp::TrajectorySample& a = *(after - 1);
  const cr3bp::TrajectorySample& b = *after;
  auto derivative = [&](const cr3bp::TrajectorySample& s) {
    indirect::State x;
    x << s.state, s.mass;
    indirect::State dx;
    cr3bp::SynodicDerivative(x.data(), s.thrust.data(), 1.0, engine, mu, dx.data());
    return dx;
  };
  const indirect::State da = derivative(a);
  const indirect::State db = derivative(b);
  const double h = b.t - a.t;
  const double s = h > 0.0 ? (t - a.t) / h : 0.0;
  const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
  const double h10 = s * (1.0 - s) * (1.0 - s);
  const double h01 = s * s * (3.0 - 2.0 * s);
  const double h11 = s * s * (s - 1.0);
  indirect::State x;
  // Position and velocity: the state's derivative is [v, a], its first six entries.
  x.head<6>() = h00 * a.state + h10 * h * da.head<6>() + h01 * b.state + h11 * h * db.head<6>();
  x[6] = a.mass + s * (b.mass - a.mass);  // m is linear in t at full thrust
  return x;
}

}  // namespace

SegmentCostFunction::SegmentCostFunction(const ShootingProblem& problem,
                                         const cr3bp::IntegratorOptions& propagation,
                                         Start start,
                                         End end,
                                         double fraction,
                                         Clock::time_point deadline)
    : problem_(problem),
      propagator_(
          indirect::MinTimeSystem(problem.engine, problem.mu, 0.0), propagation, problem.lu_km),
      start_(start),
      end_(end),
      fraction_(fraction),
      deadline_(deadline) {
  set_num_residuals(end == End::kNode ? kStateCostateSize : kTargetResidualSize);
  std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
  sizes->push_back(start == Start::kInitialState ? kUnitCostateSize : kStateCostateSize);
  sizes->push_back(1);
  if (end == End::kNode) sizes->push_back(kStateCostateSize);
}

bool SegmentCostFunction::Evaluate(double const* const* parameters,
                                   double* residuals,
                                   double** jacobians) const {
  const double tf = parameters[1][0];
  StateCostate y0;
  if (start_ == Start::kInitialState) {
    y0 << problem_.initial, 1.0, Eigen::Map<const UnitCostate>(parameters[0]).tail<7>();
  } else {
    y0 = Eigen::Map<const StateCostate>(parameters[0]);
  }
  if (!(tf > 0.0) || !y0.allFinite() || y0.segment<3>(kLv).norm() == 0.0) return false;
  const bool want_stm = jacobians != nullptr;
  const double duration = fraction_ * tf;
  cr3bp::IntegratorOptions options = propagator_.options();
  if (!internal::WithinDeadline(deadline_, &options)) return false;
  const indirect::MinTimePropagator propagator(propagator_.system(), options, problem_.lu_km);
  const indirect::Propagation run = want_stm ? propagator.PropagateWithStm(y0, 0.0, duration)
                                             : propagator.Propagate(y0, 0.0, duration);
  if (run.status != indirect::PropagationStatus::kReachedEnd) return false;
  const StateCostate& yf = run.final_state;

  const int n = num_residuals();
  // Row i of the residuals is row row(i) of y(end).
  auto row = [&](int i) { return end_ == End::kNode ? i : kTargetRows[i]; };
  if (end_ == End::kNode) {
    Eigen::Map<StateCostate> r(residuals);
    r = yf - Eigen::Map<const StateCostate>(parameters[2]);
  } else {
    Eigen::Map<Eigen::Matrix<double, kTargetResidualSize, 1>> r(residuals);
    r.head<6>() = yf.head<6>() - problem_.target;
    r[6] = yf[kLm];
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(residuals[i])) return false;
  }
  if (jacobians == nullptr) return true;

  if (jacobians[0] != nullptr) {
    if (start_ == Start::kInitialState) {
      // Column 0 is the cost multiplier, which the flow does not see; columns 1..7 the costates.
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kUnitCostateSize, Eigen::RowMajor>> j(
          jacobians[0], n, kUnitCostateSize);
      for (int i = 0; i < n; ++i) {
        j(i, 0) = 0.0;
        j.block<1, 7>(i, 1) = run.stm.block<1, 7>(row(i), kLr);
      }
    } else {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kStateCostateSize, Eigen::RowMajor>> j(
          jacobians[0], n, kStateCostateSize);
      for (int i = 0; i < n; ++i) j.row(i) = run.stm.row(row(i));
    }
  }
  if (jacobians[1] != nullptr) {
    const StateCostate f = propagator_.system().Derivative(yf);
    for (int i = 0; i < n; ++i) jacobians[1][i] = fraction_ * f[row(i)];
  }
  if (end_ == End::kNode && jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kStateCostateSize, kStateCostateSize, Eigen::RowMajor>> j(
        jacobians[2]);
    j = -indirect::Matrix14::Identity();
  }
  return true;
}

StartConditionsCostFunction::StartConditionsCostFunction(const ShootingProblem& problem)
    : problem_(problem), system_(problem.engine, problem.mu, 0.0) {}

bool StartConditionsCostFunction::Evaluate(double const* const* parameters,
                                           double* residuals,
                                           double** jacobians) const {
  const Eigen::Map<const UnitCostate> z(parameters[0]);
  if (!z.allFinite() || z.segment<3>(4).norm() == 0.0) return false;
  StateCostate y0;
  y0 << problem_.initial, 1.0, z.tail<7>();
  // The multiplier-0 system's H is H without lambda0; H is linear in lambda0.
  residuals[0] = system_.Hamiltonian(y0) + z[0];
  residuals[1] = z.squaredNorm() - 1.0;
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  Eigen::Map<Eigen::Matrix<double, 2, kUnitCostateSize, Eigen::RowMajor>> j(jacobians[0]);
  // dH/dlambda = dx/dt at the optimal control (the envelope theorem: alpha minimises H).
  j(0, 0) = 1.0;
  j.block<1, 7>(0, 1) = system_.Derivative(y0).head<7>().transpose();
  j.row(1) = 2.0 * z.transpose();
  return true;
}

bool InitialNodes(const ShootingProblem& problem,
                  const cr3bp::IntegratorOptions& propagation,
                  const UnitCostate& z,
                  double tf,
                  const cr3bp::Trajectory& guide,
                  int segments,
                  std::vector<StateCostate>* nodes) {
  nodes->clear();
  if (guide.size() < 2 || segments < 1 || !(tf > 0.0)) return false;
  const indirect::MinTimePropagator propagator(
      indirect::MinTimeSystem(problem.engine, problem.mu, 0.0), propagation, problem.lu_km);
  const double t0 = guide.front().t;
  const double span = guide.back().t - t0;
  StateCostate y;
  y << problem.initial, 1.0, z.tail<7>();
  for (int k = 1; k < segments; ++k) {
    const indirect::Propagation run = propagator.Propagate(y, 0.0, tf / segments);
    if (run.status != indirect::PropagationStatus::kReachedEnd) return false;
    y << GuideState(guide, t0 + span * k / segments, problem.engine, problem.mu),
        run.final_state.tail<7>();
    nodes->push_back(y);
  }
  return true;
}

bool MultipleShootingSolver::Options::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "MultipleShootingSolver::Options::" + message;
    return false;
  };
  std::string inner;
  if (!shooting.IsValid(&inner)) return fail("shooting: " + inner);
  if (segments < 1) return fail("segments must be >= 1, got " + std::to_string(segments));
  if (linear_solver_type != ceres::SPARSE_NORMAL_CHOLESKY &&
      linear_solver_type != ceres::DENSE_QR) {
    return fail("linear_solver_type must be SPARSE_NORMAL_CHOLESKY or DENSE_QR");
  }
  if (num_threads < 1) return fail("num_threads must be >= 1, got " + std::to_string(num_threads));
  return true;
}

MultipleShootingSolver::MultipleShootingSolver(const ShootingProblem& problem,
                                               const Options& options)
    : problem_(problem), options_(options) {}

IndirectSolution MultipleShootingSolver::Solve(const indirect::Costate& lambda,
                                               double tf_guess,
                                               const cr3bp::Trajectory& guide,
                                               Summary* summary) const {
  *summary = Summary{};
  summary->multiple.emplace().segments = options_.segments;
  std::string error;
  if (!options_.IsValid(&error)) {
    summary->status = ShootingStatus::kInvalidOptions;
    summary->message = error;
    return {};
  }
  const UnitCostate z = ToUnitForm(lambda);
  std::vector<StateCostate> nodes;
  if (!InitialNodes(
          problem_, options_.shooting.propagation, z, tf_guess, guide, options_.segments, &nodes)) {
    summary->status = ShootingStatus::kInvalidGuess;
    summary->message =
        "the initial nodes: a segment of the guess does not propagate, tf <= 0 or the guide has "
        "fewer than 2 samples";
    return {};
  }
  return Solve(z, tf_guess, nodes, summary);
}

IndirectSolution MultipleShootingSolver::Solve(const UnitCostate& z_guess,
                                               double tf_guess,
                                               const std::vector<StateCostate>& nodes_guess,
                                               Summary* summary) const {
  const auto start = std::chrono::steady_clock::now();
  *summary = Summary{};
  MultipleShootingDetails& details = summary->multiple.emplace();
  details.segments = options_.segments;
  IndirectSolution solution;
  std::string error;
  if (!options_.IsValid(&error)) {
    summary->status = ShootingStatus::kInvalidOptions;
    summary->message = error;
    return solution;
  }
  summary->tolerances = TolerancesOf(options_.shooting);
  const int k_segments = options_.segments;
  if (static_cast<int>(nodes_guess.size()) != k_segments - 1) {
    summary->status = ShootingStatus::kInvalidGuess;
    summary->message = "expected " + std::to_string(k_segments - 1) + " interior nodes, got " +
                       std::to_string(nodes_guess.size());
    return solution;
  }
  const ShootingSolver::Options& o = options_.shooting;
  const internal::WallGuard guard(start, o.max_wall_s);

  // The unknowns, at addresses that stay put while Ceres works on them.
  UnitCostate z = z_guess.normalized();
  double tf = tf_guess;
  std::vector<StateCostate> nodes = nodes_guess;

  // The blocks: start conditions, then segment k from (z or Y_k) to (Y_{k+1} or the target), their
  // propagations cut off at deadline.
  struct Block {
    std::unique_ptr<ceres::CostFunction> cost;
    std::vector<double*> parameters;
  };
  const auto make_blocks = [&](std::chrono::steady_clock::time_point deadline) {
    std::vector<Block> blocks;
    blocks.push_back({std::make_unique<StartConditionsCostFunction>(problem_), {z.data()}});
    const double fraction = 1.0 / k_segments;
    for (int k = 0; k < k_segments; ++k) {
      using Segment = SegmentCostFunction;
      const Segment::Start from = k == 0 ? Segment::Start::kInitialState : Segment::Start::kNode;
      const Segment::End to = k == k_segments - 1 ? Segment::End::kTarget : Segment::End::kNode;
      Block b{std::make_unique<Segment>(problem_, o.propagation, from, to, fraction, deadline),
              {k == 0 ? z.data() : nodes[k - 1].data(), &tf}};
      if (to == Segment::End::kNode) b.parameters.push_back(nodes[k].data());
      blocks.push_back(std::move(b));
    }
    return blocks;
  };
  const std::vector<Block> blocks = make_blocks(guard.deadline());
  // Residuals (and, when asked, the Jacobian blocks) of every block at the current unknowns.
  struct Evaluation {
    std::vector<Eigen::VectorXd> residuals;
    // jacobians[b][p]: block b's residuals by its parameter p, row-major.
    std::vector<std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>>
        jacobians;
    int failed_block = -1;
    double norm = 0.0;
  };
  auto evaluate = [](const std::vector<Block>& at, bool with_jacobians) {
    Evaluation e;
    e.residuals.resize(at.size());
    e.jacobians.resize(at.size());
    double squared = 0.0;
    for (std::size_t b = 0; b < at.size(); ++b) {
      const ceres::CostFunction& cost = *at[b].cost;
      e.residuals[b].resize(cost.num_residuals());
      std::vector<double*> jacobian_pointers;
      if (with_jacobians) {
        for (int32_t size : cost.parameter_block_sizes()) {
          e.jacobians[b].emplace_back(cost.num_residuals(), size);
          jacobian_pointers.push_back(e.jacobians[b].back().data());
        }
      }
      if (!cost.Evaluate(at[b].parameters.data(),
                         e.residuals[b].data(),
                         with_jacobians ? jacobian_pointers.data() : nullptr)) {
        if (e.failed_block < 0) e.failed_block = static_cast<int>(b);
        continue;
      }
      squared += e.residuals[b].squaredNorm();
    }
    e.norm = std::sqrt(squared);
    return e;
  };

  const Evaluation initial = evaluate(blocks, false);
  if (initial.failed_block >= 0) {
    summary->status = guard.TimedOut() ? ShootingStatus::kTimedOut : ShootingStatus::kInvalidGuess;
    summary->message =
        guard.TimedOut() ? guard.Message() + " in the guess's first propagation"
        : initial.failed_block == 0
            ? std::string("the guess has |lv(0)| = 0 or is not finite")
            : "segment " + std::to_string(initial.failed_block - 1) +
                  " of the guess does not propagate: tf <= 0, |lv| = 0, non-finite or a primary "
                  "hit";
    summary->wall_s = Seconds(start);
    return solution;
  }
  summary->initial_residual_norm = initial.norm;

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const Block& b : blocks) problem.AddResidualBlock(b.cost.get(), nullptr, b.parameters);

  ResidualCallback callback(o.residual_tolerance);
  ceres::Solver::Options ceres_options = internal::CeresOptions(o, guard, &callback);
  ceres_options.linear_solver_type = options_.linear_solver_type;
  if (options_.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      ceres_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      ceres_options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    } else {
      ceres_options.linear_solver_type = ceres::DENSE_QR;
    }
  }
  details.linear_solver = ceres::LinearSolverTypeToString(ceres_options.linear_solver_type);
  if (ceres_options.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY) {
    details.linear_solver += std::string(" (") +
                             ceres::SparseLinearAlgebraLibraryTypeToString(
                                 ceres_options.sparse_linear_algebra_library_type) +
                             ")";
  }
  ceres_options.num_threads = options_.num_threads;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(ceres_options, &problem, &ceres_summary);
  internal::RecordCeres(ceres_summary, start, summary);
  details.iterations = summary->iterations;
  details.successful_iterations = summary->successful_iterations;
  const bool solve_timed_out = guard.TimedOut();

  // With the STMs, as Ceres evaluated its iterates (see ShootingSolver::Solve), and a fresh
  // allowance: past the solve's deadline the segments would refuse to propagate.
  const Evaluation final_point =
      evaluate(make_blocks(guard.DeadlineFrom(std::chrono::steady_clock::now())), true);
  summary->final_residual_norm = final_point.norm;
  if (final_point.failed_block < 0) {
    for (int k = 1; k < k_segments; ++k) {
      details.node_defects.push_back(final_point.residuals[k].norm());  // segment k - 1's end
    }
    // d y(end of segment k) / dz along the chain: segment 0's z block, then each STM.
    Eigen::MatrixXd chain = final_point.jacobians[1][0];
    for (int k = 1; k < k_segments; ++k) chain = final_point.jacobians[k + 1][0] * chain;
    details.terminal_sensitivity =
        Eigen::JacobiSVD<Eigen::MatrixXd>(chain.topRows(6)).singularValues()[0];
    const Eigen::VectorXd& terminal = final_point.residuals.back();
    solution.residual << terminal, final_point.residuals[0][0];
  }
  solution.unit = z.normalized();
  solution.tf = tf;
  solution.m_p = problem_.engine.MassFlow() * tf;
  if (internal::EndsAtBadMultiplier(z[0], ceres_summary, start, summary)) return solution;
  solution.lambda0 = ToMultiplierOne(solution.unit);

  const ShootingSolver single(problem_, o);
  const auto check_start = std::chrono::steady_clock::now();
  solution.reintegration = single.Reintegrate(solution.lambda0, tf, &solution.trajectory);
  summary->reintegration_wall_s = Seconds(check_start);
  const Reintegration& check = solution.reintegration;
  details.pos_err = check.pos_err;
  details.vel_err = check.vel_err;
  const ConvergenceCheck judged = CheckConvergence(problem_, o, check);
  solution.converged = judged.converged;
  summary->message = "multiple shooting's single " + judged.message + "; " +
                     (solve_timed_out && !solution.converged ? guard.Message() + "; " : "") +
                     "Ceres: " + ceres_summary.message;

  if (!solution.converged && !solve_timed_out && options_.finish_with_single_shooting) {
    details.finished_with_single_shooting = true;
    ShootingSolver::Summary finish;
    IndirectSolution finished = single.Solve(solution.unit, tf, &finish);
    details.finish_status = finish.status;
    details.finish_iterations = finish.iterations;
    summary->iterations += finish.iterations;
    summary->successful_iterations += finish.successful_iterations;
    const bool better = finished.converged ||
                        (finish.status == ShootingStatus::kNotConverged &&
                         std::max(finished.reintegration.pos_err, finished.reintegration.vel_err) <
                             std::max(check.pos_err, check.vel_err));
    summary->message += "; single-shooting finish: " + finish.message +
                        (better ? " (kept)" : " (discarded: no better)");
    if (better) solution = std::move(finished);
  }
  summary->status = solution.converged ? ShootingStatus::kConverged
                    : solve_timed_out  ? ShootingStatus::kTimedOut
                                       : ShootingStatus::kNotConverged;
  summary->wall_s = Seconds(start);
  return solution;
}

}  // namespace lt3b::shooting
