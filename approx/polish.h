#ifndef LT3B_APPROX_POLISH_H_
#define LT3B_APPROX_POLISH_H_

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "approx/fourier_law.h"
#include "approx/polar_propagator.h"

namespace lt3b::approx {

using TerminalVector = std::array<double, 6>;  // in the order of cr3bp::kTerminalNames

// The local polish of an approximate solution, on p = [tf, coefficients in FourierLaw order,
// target parameters] (the target parameters: the arrival phase tau of a free insertion on a halo,
// or none for the paper's fixed target):
//   1. Restore: at fixed tf, minimum-norm Newton steps on the six terminal errors (and on any
//      perigee below the minimum altitude), with continuation on the target when the start is far;
//      if tf is too short for that, the same over [tf, coefficients].
//   2. MinimizeTime: a feasible-path SQP (gradient-restoration, Miele) on min tf subject to the
//      terminal equalities and the perigee altitudes: a trust-region Newton step in the null space
//      of the active constraints on the Lagrangian's reduced Hessian (forward differences of the
//      exact Jacobians), then a minimum-norm restoration onto the constraints; it stops at a KKT
//      point (reduced gradient of tf ~ 0, perigee multipliers >= 0).
// Our own rather than NLopt's SLSQP: measured on 10 N, SLSQP took 1450 propagations to move tf
// from 2.38 to 1.98 without once meeting the equalities to 1e-6 (approx/README.md).
class Polisher {
 public:
  struct Options {
    // Restore succeeds when every terminal error is below this (normalised units) on the
    // evaluation propagator's re-integration.
    double newton_tolerance = 1e-11;
    int newton_max_iterations = 40;
    // Steps of MinimizeTime and their trust radius in the (tf, coefficient) space.
    int max_descent_steps = 400;
    double initial_radius = 0.05;
    double max_radius = 8.0;
    double min_radius = 1e-7;
    // Relative forward-difference step on the exact Jacobians for the Lagrangian's Hessian, each
    // shifted Jacobian on the grid of the one at p: the truncation error of that grid nearly
    // cancels in the difference, which is then good to ~h relative (tests/polar_propagator_test).
    double hessian_step = 1e-5;
    // Accepted steps between Hessian evaluations (also refreshed after a poor prediction).
    // Measured on 10 N: every step gets 3x further per second than every 5th, whose stale
    // curvature keeps the trust region small.
    int hessian_refresh = 1;
    // Between exact Hessians, a damped BFGS update (Powell's) of the Lagrangian's Hessian from
    // each accepted step and the change of the constraints' gradients along it, which the next
    // linearisation gives for free; a poor prediction then shrinks the radius without a refresh.
    // An exact Hessian costs one linearisation per unknown, so with many Fourier terms (order
    // elevation) it is the polish's whole cost (approx/README.md, "Order elevation").
    bool quasi_newton = false;
    // Stop when tf has fallen by less than stall_tolerance (TU) over the last stall_steps
    // accepted steps. Measured on 10 N (seed 1, N_rev 5): after the first 25 steps, 373 more
    // gained 2.7e-4 TU, 0.016 %.
    int stall_steps = 20;
    double stall_tolerance = 5e-5;
    // Stop when the projected gradient of tf is this small: a KKT point.
    double stationarity_tolerance = 1e-9;
    // Perigees within this distance of the minimum (LU, ~40 m) count as active constraints.
    double active_margin = 1e-7;
    bool IsValid(std::string* error) const;
  };

  // Why the polish stopped; every stop leaves p feasible except kRestoreFailed.
  enum class Stop {
    kNotRun,             // MinimizeTime was not called
    kRestoreFailed,      // Restore could not make the start feasible (the caller's report)
    kKktPoint,           // projected gradient below stationarity_tolerance
    kStalled,            // tf fell by less than stall_tolerance over stall_steps
    kStepLimit,          // max_descent_steps taken
    kMinimumRadius,      // no feasible reduction of tf within min_radius
    kPropagationFailed,  // a propagation failed at a feasible point
  };
  struct Report {
    int newton_iterations = 0;
    int descent_steps = 0;
    int linearizations = 0;  // propagations with sensitivities
    double projected_gradient = 0.0;
    Stop stop = Stop::kNotRun;
  };

  // The six terminal errors of a final state against the target that the target parameters
  // (parameters[0..k), k = p.size() - 1 - the law's size) pick, and, when jacobian is not null,
  // their derivative with respect to those parameters (6 x k).
  using TerminalErrorFn = std::function<TerminalVector(
      const PolarState& final_state, const double* parameters, Eigen::MatrixXd* jacobian)>;
  using Progress = std::function<void(const std::string&)>;

  // evaluation: the propagator terminal errors are judged by; sensitivity: the one for Jacobians.
  // required_distance: minimum distance from the Earth's centre at every perigee, LU, if any.
  Polisher(const PolarPropagator* evaluation,
           const PolarPropagator* sensitivity,
           const PolarState& initial,
           int order_delta,
           int order_phi,
           TerminalErrorFn terminal_error,
           std::optional<double> required_distance,
           const Options& options);

  // Makes p feasible, at its own tf if it can, else letting tf move too; false (p unchanged)
  // when neither works.
  bool Restore(Eigen::VectorXd* p, Report* report, const Progress& progress = {}) const;
  // From a feasible p, lowers tf keeping p feasible; p is always feasible on return.
  void MinimizeTime(Eigen::VectorXd* p, Report* report, const Progress& progress = {}) const;

  FourierLaw LawOf(const Eigen::VectorXd& p) const;

 private:
  struct Residual {
    bool ok = false;
    Eigen::VectorXd values;  // terminal errors minus goal, then perigee distances minus required
    double merit = 0.0;      // max |terminal| and max perigee shortfall
  };
  bool RestoreOnce(Eigen::VectorXd* p,
                   bool move_tf,
                   Report* report,
                   const Progress& progress) const;
  Residual Evaluate(const Eigen::VectorXd& p, const TerminalVector& goal) const;
  // Newton on the residuals from p. With chord holding a Jacobian near p (every row of
  // Linearize) the iterations reuse it while each one at least halves the merit (a chord method:
  // one plain propagation an iteration instead of one with sensitivities), then go on with fresh
  // ones, each of which is left in chord for the next call.
  bool Correct(Eigen::VectorXd* p,
               const TerminalVector& goal,
               double tolerance,
               int max_iterations,
               bool move_tf,
               const std::vector<int>& pinned,
               Report* report,
               Eigen::MatrixXd* chord = nullptr) const;
  // grid and jacobian: the linearisation at p.
  Eigen::MatrixXd LagrangianHessian(const Eigen::VectorXd& p,
                                    const std::vector<double>& grid,
                                    const Eigen::MatrixXd& jacobian,
                                    const std::vector<int>& rows,
                                    const Eigen::VectorXd& multipliers,
                                    Report* report) const;
  struct TrustRegionStep {
    Eigen::VectorXd d;
    double reduced_gradient_norm = 0.0;
    bool on_boundary = false;
  };
  // The trust-region step of radius on the model g.d + d.W.d/2 in the null space of a.
  static TrustRegionStep ReducedStep(const Eigen::MatrixXd& a,
                                     const Eigen::VectorXd& gradient,
                                     const Eigen::MatrixXd& w,
                                     double radius);
  static Eigen::MatrixXd Select(const Eigen::MatrixXd& m, const std::vector<int>& rows);
  // Rows: the six terminal errors, then every perigee's distance minus the required one (when
  // there is a requirement); jacobian over p; grid: the propagation's steps.
  bool Linearize(const Eigen::VectorXd& p,
                 Eigen::MatrixXd* jacobian,
                 Eigen::VectorXd* values,
                 std::vector<int>* perigee_rows,
                 Report* report,
                 std::vector<double>* grid = nullptr) const;
  void RowsOf(const PolarPropagation& prop,
              const Eigen::VectorXd& p,
              Eigen::MatrixXd* jacobian,
              Eigen::VectorXd* values,
              std::vector<int>* perigee_rows) const;

  const PolarPropagator* evaluation_;
  const PolarPropagator* sensitivity_;
  PolarState initial_;
  int order_delta_;
  int order_phi_;
  int law_size_;  // the coefficients' count: the target parameters start at p[1 + law_size_]
  TerminalErrorFn terminal_error_;
  std::optional<double> required_distance_;
  Options options_;
};

// Powell's damped BFGS update of the symmetric w from a step s and the change y of the
// Lagrangian's gradient along it (Nocedal and Wright, Procedure 18.2): y is blended with w s until
// s.r >= 0.2 s.w.s, so that w stays positive definite whatever the curvature along s; a w not
// positive along s is left as it is. Polisher's quasi-Newton update, exposed for its tests.
void DampedBfgsUpdate(const Eigen::VectorXd& s, const Eigen::VectorXd& y, Eigen::MatrixXd* w);

// "KKT point: reduced gradient below tolerance", "stalled: ...", ...: the line the reports print.
std::string_view ToString(Polisher::Stop stop);

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_POLISH_H_
