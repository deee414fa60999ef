#ifndef LT3B_SHOOTING_SHOOTING_SOLVER_H_
#define LT3B_SHOOTING_SHOOTING_SOLVER_H_

// Single shooting of the minimum-time problem (METHOD.md §2) with Ceres, and the re-integration
// that decides whether a solve converged (shooting/README.md explains the formulation).
//
// Unknowns: the unit costate z = [lambda0, lr(0), lv(0), lm(0)] / |.| (8, lambda0 the cost
// multiplier) and tf. Residuals (9): r(tf) - rf (3), v(tf) - vf (3), lm(tf), H(0), |z|^2 - 1.
// With an altitude bound and K active touch points (indirect/altitude_bound.h), a multi-arc
// problem: 2K more unknowns (t_k, nu_k) and 2K more residuals at each t_k-: the altitude's gap
// to the bound, |d| - R in units of kTouchGapUnitKm, and the radial speed d.v / |d| (VU).
// With a free insertion phase on a halo (ShootingProblem::arrival), the end point is compared
// with X_h(tau), tau is one more unknown and the transversality lambda(tf) . dX_h/dtau one more
// residual (shooting/README.md, "The free insertion phase").

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <chrono>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/halo.h"
#include "cr3bp/trajectory.h"
#include "cr3bp/units.h"
#include "indirect/altitude_bound.h"
#include "indirect/min_time_system.h"

namespace lt3b::shooting {

inline constexpr int kUnitCostateSize = 8;
inline constexpr int kResidualSize = 9;
// The physical residuals, without the norm: the "residual" of a solution file.
inline constexpr int kPhysicalResidualSize = 8;
// The unit of a touch's gap row: 1000 km weighs that row ~384 times an LU row, so that the one
// residual tolerance (1e-10) holds a touch to 1e-7 km, ten times inside the 1e-6 km the touches
// are judged by, as it holds the end point ten times inside its 1e-9 LU. (In km the rows would
// differ by 4e5 and the solve stalls on the end point at ~1e-9; in LU a touch ends ~1.5e-6 km
// off, measured on the 10 N N_rev 5 touch.)
inline constexpr double kTouchGapUnitKm = 1000.0;

using UnitCostate = Eigen::Matrix<double, kUnitCostateSize, 1>;
using Residuals = Eigen::Matrix<double, kResidualSize, 1>;
using JacobianZ = Eigen::Matrix<double, kResidualSize, kUnitCostateSize, Eigen::RowMajor>;
using JacobianTf = Eigen::Matrix<double, kResidualSize, 1>;

// Arrival anywhere on a halo orbit: x(tf) = X_h(tau) with the phase tau free.
using HaloArrival = cr3bp::HaloArrival;

// The boundary-value problem: from initial (at m = 1) to target, both synodic.
struct ShootingProblem {
  double mu = 0.0;
  cr3bp::Engine engine;
  cr3bp::Vector6 initial = cr3bp::Vector6::Zero();
  cr3bp::Vector6 target = cr3bp::Vector6::Zero();
  double lu_km = cr3bp::Units{}.lu_km;  // for altitudes and the guard spheres
  // The minimum altitude over the Earth, km; none is the paper's unconstrained problem. Only
  // the touches a solve is given make it part of that solve's conditions.
  std::optional<double> min_altitude_km;
  // Set: the free insertion phase, the end point on this halo at the unknown phase tau, and
  // target is only the fixed point the phase is freed from. Single shooting (ShootingSolver and
  // its cost function) solves it; the continuations and multiple shooting solve the fixed point.
  std::optional<HaloArrival> arrival;

  static ShootingProblem FromCase(const cr3bp::Case& c);
  // The problem to the fixed target: this one without arrival.
  ShootingProblem FixedPoint() const;
  // The bound's S(x) >= 0 for min_altitude_km (which must be set).
  indirect::AltitudeBound Bound() const;
};

// An active touch of the altitude bound: its time and multiplier (the costate's scale: unit form
// inside the solve, cost multiplier 1 in a solution).
struct Touch {
  double t = 0.0;
  double nu = 0.0;
};

// The unwrapped ECRF angle at the end of a trajectory, from atan2 of its first sample
// (METHOD.md §3.3).
double UnwrappedFinalAngle(const cr3bp::Trajectory& trajectory, double mu);

// [1, lambda] / |[1, lambda]| and back; ToMultiplierOne needs z[0] > 0.
UnitCostate ToUnitForm(const indirect::Costate& lambda);
indirect::Costate ToMultiplierOne(const UnitCostate& z);

// The residuals of (z, tf[, touches]) and their exact Jacobian: the STM for d y(tf) / d z and
// the flow d y(tf) / d tf = f(y(tf)); H(0) is linear in z with gradient [1, x'(0)] (dH/dlambda =
// x' at the optimal control) and the norm row is 2 z^T. With touches (the third parameter block,
// [t_1, nu_1, ..., t_K, nu_K], t_k increasing in (0, tf), nu_k in z's scale), the arcs between
// them chain their STMs through each jump's Jacobian J = d y+ / d y-, and a touch time enters the
// next arc as d y(t) / d t_k = Phi(t, t_k) (J f(y-) - f(y+)) (shooting/README.md). Evaluate
// returns false, as Ceres expects of an infeasible point, when tf <= 0, |lv(0)| = 0, the touch
// times are out of order, a propagation does not reach its end or the deadline has passed (each
// propagation is cut off at the deadline, so one evaluation cannot outlast it).
// With problem.arrival, a last parameter block [tau] and a last residual, the transversality
// lambda(tf) . f(X_h(tau)) / z[0] (the multiplier-1 value, -dtf/dtau): the end rows are taken
// against X_h(tau), their tau column is -f(X_h(tau)), and the transversality row's is
// lambda(tf) . A(X_h) f(X_h) / z[0], A the ballistic Jacobian (d f(X_h(tau)) / d tau = A f).
class ShootingCostFunction : public ceres::CostFunction {
 public:
  using Clock = std::chrono::steady_clock;
  // touches > 0 needs problem.min_altitude_km.
  ShootingCostFunction(const ShootingProblem& problem,
                       const cr3bp::IntegratorOptions& propagation,
                       Clock::time_point deadline = Clock::time_point::max(),
                       int touches = 0);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;
  // Evaluate, and d_ln_tmax (rows() values): the residuals' derivative with respect to ln tmax at
  // fixed parameters and exhaust velocity. It needs no parameter of its own, as the engine enters
  // the flow through tmax / m and m' = -tmax / c alone: the flow at tmax (1 + e) from m(0) = 1 and
  // lm(0) is the flow at tmax from m(0) = 1 / (1 + e) and lm(0) (1 + e), with m scaled by
  // (1 + e) and lm by 1 / (1 + e) along it (r, v, lr, lv unchanged). So the derivative is the
  // STM applied to [dm(0), dlm(0)] = [-1, lm(0)], lm(tf)'s own -lm(tf) on top, and H(0)'s
  // explicit tmax dH/dtmax, the switching function.
  bool EvaluateWithThrustDerivative(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians,
                                    double* d_ln_tmax) const;

  int touches() const { return touches_; }
  bool free_phase() const { return problem_.arrival.has_value(); }
  int rows() const { return kResidualSize + 2 * touches_ + (free_phase() ? 1 : 0); }

 private:
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians,
                double* d_ln_tmax) const;

  ShootingProblem problem_;
  indirect::MinTimePropagator propagator_;  // multiplier 0: H is completed by z[0]
  Clock::time_point deadline_;
  int touches_;
};

// After the solve: the extremal from the solution integrated again, at a tighter tolerance, all
// numbers with the cost multiplier 1.
struct Reintegration {
  indirect::PropagationStatus status = indirect::PropagationStatus::kReachedEnd;
  // Where the end point must be: the target, or X_h(tau) for a free phase.
  cr3bp::Vector6 arrival = cr3bp::Vector6::Zero();
  double pos_err = 0.0;  // |r(tf) - rf|, LU
  double vel_err = 0.0;  // |v(tf) - vf|, VU
  // A free phase's lambda(tf) . f(X_h(tau)) (the [lr, lv] part, cost multiplier 1): 0 by
  // transversality, and -dtf/dtau away from it. 0 for a fixed point.
  double transversality = 0.0;
  double lm_tf = 0.0;    // lm(tf), 0 by transversality
  double h0 = 0.0;       // H(0), 0 by transversality
  double h_drift = 0.0;  // max |H(t) - H(0)| over the accepted steps, integration error only
  // Over the located perigees and perilunes (and the end points), km.
  cr3bp::Altitudes min_altitude;
  int n_rev = 0;  // METHOD.md §3.3
  // The located perigees (times and altitudes, km), the touches' own among them.
  std::vector<double> perigee_t;
  std::vector<double> perigee_km;
  // At each touch t_k-: the altitude (km), dS/dt = 2 d.v (LU^2/TU), and H(t_k+) - H(t_k-).
  struct TouchCheck {
    double altitude_km = 0.0;
    double ds_dt = 0.0;
    double h_jump = 0.0;
    cr3bp::Vector3 jump = cr3bp::Vector3::Zero();  // the jump of lr applied, 2 nu d
  };
  std::vector<TouchCheck> touches;
};

enum class ShootingStatus {
  kNotRun,          // Solve was not called: every Summary starts so
  kConverged,       // the re-integration meets the target within the tolerances
  kNotConverged,    // Ceres stopped, but the re-integration misses the target
  kInvalidGuess,    // the guess is not finite, has tf <= 0, |lv(0)| = 0, or fails to propagate
  kBadMultiplier,   // the solve ended with a cost multiplier <= 0: not a minimum-time extremal
  kInvalidOptions,  // Options::IsValid failed; the message says which field
  kTimedOut,        // Options::max_wall_s ran out before the re-integration met the target
};
std::string_view ToString(ShootingStatus status);
// The status ToString names text; none for any other text.
std::optional<ShootingStatus> ShootingStatusFromString(std::string_view text);

// What a solve produced; lambda0 with the cost multiplier 1.
struct IndirectSolution {
  indirect::Costate lambda0 = indirect::Costate::Zero();
  UnitCostate unit = UnitCostate::Zero();
  double tf = 0.0;
  double m_p = 0.0;  // consumed mass fraction, (tmax / c) tf
  // The physical residuals of the final Ceres point in the solver's unit form:
  // [r(tf) - rf, v(tf) - vf, lm(tf), H(0)].
  Eigen::Matrix<double, kPhysicalResidualSize, 1> residual =
      Eigen::Matrix<double, kPhysicalResidualSize, 1>::Zero();
  Reintegration reintegration;
  cr3bp::Trajectory trajectory;  // of the re-integration, its accepted steps
  // The active touches of the altitude bound (nu with the cost multiplier 1), in time order;
  // empty for the unconstrained problem.
  std::vector<Touch> touches;
  // The arrival phase of a free-phase solve (TU from problem.arrival's initial state along the
  // ballistic flow); none for a fixed point.
  std::optional<double> tau;
  bool converged = false;
};

// The numbers a solve ran and was judged with (its ShootingSolver::Options'), kept in its summary
// and written to the solution file, so that another tool can re-check with the same ones.
struct SolveTolerances {
  // RKF78 tolerances of the propagations inside the solve and of the re-integration that judges.
  double solve_abs = 0.0;
  double solve_rel = 0.0;
  double check_abs = 0.0;
  double check_rel = 0.0;
  // The convergence rule's thresholds (CheckConvergence): |r(tf) - rf| (LU), |v(tf) - vf| and a
  // touch's radial speed (VU), a touch's |altitude - bound| (km), a free phase's transversality.
  double position = 0.0;
  double velocity = 0.0;
  double touch_altitude_km = 0.0;
  double transversality = 0.0;
  // Ceres stops at |residual| <= this: lm(tf) and H(0), which the rule does not re-check, are
  // two of the residuals.
  double residual = 0.0;
};

// What a multiple-shooting solve (shooting/multiple_shooting.h) adds to its summary.
struct MultipleShootingDetails {
  int segments = 0;
  std::string linear_solver;  // as used (a sparse type falls back to DENSE_QR if unavailable)
  // Ceres iterations of the multiple-shooting solve alone; the summary's count adds the finish's.
  int iterations = 0;
  int successful_iterations = 0;
  // |y_k(t_{k+1}) - Y_{k+1}| of each interior node at the final Ceres point (K - 1 entries).
  std::vector<double> node_defects;
  // Largest singular value of d[r, v](tf) / dz through the product of the segment STMs at the
  // final point: how far the single re-integration's end moves per unit change of z.
  double terminal_sensitivity = 0.0;
  // The multiple-shooting solution's own single re-integration, before any finish.
  double pos_err = 0.0;
  double vel_err = 0.0;
  // The single-shooting finish from the multiple-shooting point, when it ran.
  bool finished_with_single_shooting = false;
  ShootingStatus finish_status = ShootingStatus::kNotRun;
  int finish_iterations = 0;
};

// What a single- or multiple-shooting solve did (Ceres' Solver::Summary is the model): why it
// stopped, the Ceres iterations, the residual norms and the timings.
struct ShootingSummary {
  ShootingStatus status = ShootingStatus::kNotRun;
  std::string message = "Solve was not called";
  std::string ceres_report;  // Ceres' BriefReport (of the multiple-shooting solve, for one)
  // Ceres iterations, successful and not, of every solve it made (a single-shooting finish and
  // the solves of SolveTighter included).
  int iterations = 0;
  int successful_iterations = 0;
  // Euclidean norms of the residuals at the guess and at the final Ceres point (multiple
  // shooting: of all its residuals, defects included).
  double initial_residual_norm = 0.0;
  double final_residual_norm = 0.0;
  double solve_wall_s = 0.0;  // the (multiple-shooting) Ceres solve
  double reintegration_wall_s = 0.0;
  double wall_s = 0.0;  // everything, re-integrations and a finish included
  // Those of the solve that produced the result (SolveTighter's last); none until its options
  // are found valid.
  std::optional<SolveTolerances> tolerances;
  // Set by multiple shooting.
  std::optional<MultipleShootingDetails> multiple;

  bool IsSolutionUsable() const { return status == ShootingStatus::kConverged; }
  // One line.
  std::string BriefReport() const;
  // One line per item, Ceres' report last.
  std::string FullReport() const;
};

class ShootingSolver {
 public:
  struct Options {
    // The propagation inside the solve (residuals and STM). RKF78 at 1e-13: on the 10 N guesses
    // (6 revolutions, 1.9 TU) 1e-12 leaves the end point ~1e-8 LU from a 1e-13 integration,
    // more than the 1e-9 that converged demands.
    cr3bp::IntegratorOptions propagation = cr3bp::IntegratorOptions::WithTolerance(1e-13);
    // The re-integration that judges the result: tighter than the solve, so that the check does
    // not share the solve's integration error.
    cr3bp::IntegratorOptions reintegration = cr3bp::IntegratorOptions::WithTolerance(1e-14);
    // Converged: |r(tf) - rf| < position_tolerance (LU) and |v(tf) - vf| < velocity_tolerance
    // (VU) on the re-integration.
    double position_tolerance = 1e-9;
    double velocity_tolerance = 1e-9;
    // ... and, at each touch of the altitude bound, |altitude - bound| < this (km; 1e-6 km is
    // 2.6e-12 LU, below the end point's tolerance: the bound is a hard line) and the radial speed
    // below velocity_tolerance.
    double touch_altitude_tolerance_km = 1e-6;
    // ... and, for a free phase, |lambda(tf) . f(X_h(tau))| (multiplier 1, TU per TU of tau)
    // below this: the phase is the optimum only where tf no longer moves with it.
    double transversality_tolerance = 1e-9;
    // Ceres stops successfully once |residual| = sqrt(2 cost) <= residual_tolerance: a margin
    // of 10 below position_tolerance for the difference between the two integrations, and above
    // the residuals' own integration noise on multi-revolution arcs (~1e-11).
    double residual_tolerance = 1e-10;
    // Levenberg-Marquardt (shooting/README.md says why); dogleg is available for comparison.
    ceres::TrustRegionStrategyType trust_region_strategy = ceres::LEVENBERG_MARQUARDT;
    int max_iterations = 50;
    // Wall-clock guard, seconds (> 0, infinite for none): the guess and the Ceres solve stop
    // when it runs out (status kTimedOut unless the last point converged), and the
    // re-integration that judges the result has the same allowance again. A converging 10 N
    // solve takes ~2 s (shooting/README.md); a wild guess can make every propagation crawl
    // along a near-collision or a spiralling costate.
    double max_wall_s = 120.0;
    // Ceres' default (1e4) damps the weak directions of this badly scaled Jacobian (condition
    // ~5e6 on the tests' extremal) for many iterations; a large radius starts from Newton's step
    // and lets the trust region shrink only where the model fails.
    double initial_trust_region_radius = 1e12;
    // Ceres' own stopping rules, set below what residual_tolerance needs so that they only stop
    // a solve that has stalled.
    double function_tolerance = 1e-16;
    double gradient_tolerance = 1e-20;
    double parameter_tolerance = 1e-14;

    bool IsValid(std::string* error) const;
  };

  using Summary = ShootingSummary;

  ShootingSolver(const ShootingProblem& problem, const Options& options);

  // Solves from lambda (cost multiplier 1) and tf_guess, with the given touches of the altitude
  // bound active (their nu with the cost multiplier 1; none: the unconstrained problem; some:
  // the problem must have a bound). Failure is a status in summary. Converged needs the touch
  // conditions too: at each touch |altitude - bound| and |d.v| / |d| within the tolerances.
  // A problem with a free phase starts at tau_guess (default: its arrival's target_tau); one
  // without refuses a tau_guess (kInvalidOptions).
  IndirectSolution Solve(const indirect::Costate& lambda,
                         double tf_guess,
                         Summary* summary,
                         std::span<const Touch> touches = {},
                         std::optional<double> tau_guess = std::nullopt) const;
  IndirectSolution Solve(const UnitCostate& z,
                         double tf_guess,
                         Summary* summary,
                         std::span<const Touch> touches = {},
                         std::optional<double> tau_guess = std::nullopt) const;

  // The re-integration check of the extremal from lambda (multiplier 1) over [0, tf], the
  // touches' jumps applied at their times, against X_h(tau) when the problem has a free phase
  // (tau must then be set) and the target otherwise.
  Reintegration Reintegrate(const indirect::Costate& lambda,
                            double tf,
                            cr3bp::Trajectory* samples,
                            std::span<const Touch> touches = {},
                            std::optional<double> tau = std::nullopt) const;

 private:
  ShootingProblem problem_;
  Options options_;
};

SolveTolerances TolerancesOf(const ShootingSolver::Options& options);
// The inverse: options with the numbers of t (a file's recorded tolerances) in place of theirs.
ShootingSolver::Options WithTolerances(ShootingSolver::Options options, const SolveTolerances& t);

// The one rule that decides converged, for single and multiple shooting alike, from the
// re-integration against the Options' tolerances: it reached tf, |r(tf) - arrival| <
// position_tolerance and |v(tf) - arrival| < velocity_tolerance, at each touch |altitude - bound|
// < touch_altitude_tolerance_km and |d.v| / |d| < velocity_tolerance, and for a free phase
// |lambda(tf) . dX_h/dtau| < transversality_tolerance.
struct ConvergenceCheck {
  bool converged = false;
  // Over the touches: the largest |altitude - bound| (km) and radial speed d.v / |d| (VU).
  double touch_gap_km = 0.0;
  double touch_speed = 0.0;
  // The figures against the tolerances, one line ("re-integration: ...").
  std::string message;
};
// touches: how many the solve had (the message counts them); tau: the free phase's, set exactly
// when problem.arrival is.
ConvergenceCheck CheckConvergence(const ShootingProblem& problem,
                                  const ShootingSolver::Options& options,
                                  const Reintegration& check,
                                  int touches = 0,
                                  std::optional<double> tau = std::nullopt);

// A solve that ends within `below` (LU and VU, on its re-integration) of the target without
// meeting it is solved again from its end with the solve's integration 10 times tighter and the
// check 10 times tighter still, down to tightest_solve_tolerance: over 10 revolutions (5 N) the
// integrations at 1e-13 and 1e-14 differ by ~1e-9 at the end, the convergence threshold itself.
struct Tightening {
  double below = 1e-6;
  double tightest_solve_tolerance = 1e-14;
};

// Applies tightening to solution, the result of a solve with options that ended as *summary says
// (a kNotConverged status; others are returned as they are). *summary becomes the last solve's,
// with the iterations, wall time and initial residual of all of them; report, if set, gets one
// line per solve again.
IndirectSolution SolveTighter(const ShootingProblem& problem,
                              const ShootingSolver::Options& options,
                              const Tightening& tightening,
                              IndirectSolution solution,
                              ShootingSolver::Summary* summary,
                              const std::function<void(const std::string&)>& report = {});

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_SHOOTING_SOLVER_H_
