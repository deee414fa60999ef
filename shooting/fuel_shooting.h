#ifndef LT3B_SHOOTING_FUEL_SHOOTING_H_
#define LT3B_SHOOTING_FUEL_SHOOTING_H_

// Shooting of the minimum-fuel problem (indirect/fuel_system.h) at a fixed tf, and the homotopy
// from a minimum-time extremal to the bang-bang solution (shooting/README.md, "Minimum fuel").
//
// Unknowns: lambda(0) = [lr, lv, lm] (7), cost multiplier 1, the layout of the min-time files.
// Residuals (7): r(tf) - rf, v(tf) - vf, lm(tf) (free final mass; tf fixed: no H condition).
// Jacobian: rows [r, v, lm] of the STM's costate columns, d/dtf = f(y(tf)), d/deps from the
// propagated d y / d eps, all exact (the bang-bang STM across switches by saltation).
//
// The homotopy, as METHOD.md §5 measured it:
//   A. at tf = tf_min and eps = 1 the min-time costates times k >= k* = 2 / min_t (c |lv|/m + lm)
//      are solutions (u = 1 throughout), a ray in the costate scale; the continuation starts
//      on it and follows the scale down (the continuation parameter is the scale k / k*) until
//      a coast opens and tf leaves tf_min;
//   B. arclength continuation on tf at eps = 1 to the asked tf;
//   C. arclength continuation on log10(eps) at that tf down to 1e-2, then a decade at a time
//      down to eps_min;
//   D. Newton on the exact bang-bang problem (eps = 0) from each checkpoint of C until one
//      converges.
// Every continuation is shooting/arclength.h's.

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/integrator.h"
#include "cr3bp/trajectory.h"
#include "indirect/fuel_system.h"
#include "shooting/arclength.h"
#include "shooting/finest_tolerance.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

using FuelVector = Eigen::Matrix<double, 7, 1>;
using FuelJacobian = Eigen::Matrix<double, 7, 7>;

// F(lambda; tf, eps) and its derivatives.
struct FuelEvaluation {
  bool ok = false;
  std::string detail;  // why not ok
  FuelVector residual = FuelVector::Zero();
  FuelJacobian d_lambda = FuelJacobian::Zero();
  FuelVector d_tf = FuelVector::Zero();
  // dF/deps: eps the smoothing here; the forces' homotopy parameter in the ephemeris model's
  // fuel shooting (shooting/ephemeris_shooting.h), whose smoothing is held fixed.
  FuelVector d_eps = FuelVector::Zero();
  int switches = 0;
  double m_final = 0.0;  // m(tf), the mass fraction at the end
};
FuelEvaluation EvaluateFuel(const ShootingProblem& problem,
                            const cr3bp::IntegratorOptions& propagation,
                            const indirect::Costate& lambda,
                            double tf,
                            double eps,
                            bool with_jacobian);

// The re-integration that judges a fuel solution: bang-bang (eps = 0) or smoothed, tighter than
// the solve, multiplier 1.
struct FuelReintegration {
  indirect::PropagationStatus status = indirect::PropagationStatus::kReachedEnd;
  double pos_err = 0.0;       // |r(tf) - rf|, LU
  double vel_err = 0.0;       // |v(tf) - vf|, VU
  double lm_tf = 0.0;         // lm(tf), 0 by transversality
  double max_switch_s = 0.0;  // max |S| at the located switches
  // min |dS/dt| at the located switches (0 without switches): the shallowest crossing.
  double min_switch_rate = 0.0;
  double h_drift = 0.0;           // max |H(t) - H(0)| over the accepted steps
  double m_final = 0.0;           // mass fraction at tf
  cr3bp::Altitudes min_altitude;  // over the located periapses and the end points, km
  int n_rev = 0;
  std::vector<indirect::FuelSwitch> switches;
  std::vector<indirect::FuelSample> samples;  // accepted steps
};
// The end point of a fuel run judged against target, and its switches' margins: the fields both
// models' re-integrations share (FuelReintegration, EphemerisFuelReintegration).
template <class Reintegration>
void JudgeFuelEndPoint(const indirect::FuelPropagation& run,
                       const cr3bp::Vector6& target,
                       Reintegration* out) {
  const indirect::StateCostate& yf = run.final_state;
  out->pos_err = (yf.head<3>() - target.head<3>()).norm();
  out->vel_err = (yf.segment<3>(3) - target.tail<3>()).norm();
  out->lm_tf = yf[indirect::kLm];
  out->m_final = yf[6];
  for (std::size_t k = 0; k < run.switches.size(); ++k) {
    const indirect::FuelSwitch& s = run.switches[k];
    out->max_switch_s = std::max(out->max_switch_s, std::abs(s.s));
    out->min_switch_rate =
        k == 0 ? std::abs(s.rate) : std::min(out->min_switch_rate, std::abs(s.rate));
  }
}

FuelReintegration ReintegrateFuel(const ShootingProblem& problem,
                                  const cr3bp::IntegratorOptions& propagation,
                                  const indirect::Costate& lambda,
                                  double tf,
                                  double eps);

// One accepted step of the homotopy, for progress (FuelOptions::progress): a point of a
// continuation stage (its start on the curve included) or an iteration of the bang-bang Newton
// that the line search accepted.
struct FuelStep {
  std::string stage;   // FuelStage::name: "scale", "tf", "eps" or "bang-bang"
  int index = 0;       // the stage's point (0: its start) or Newton's iteration (from 1)
  double scale = 0.0;  // k / k*, in stage "scale" only (0 elsewhere)
  double tf = 0.0;
  double eps = 0.0;
  double residual = 0.0;         // |F| (2-norm) at the step
  double m_p = 0.0;              // 1 - m(tf) of the step's propagation
  int corrector_iterations = 0;  // a continuation's point: its corrector's Newton iterations
  int line_search_halvings = 0;  // a Newton iteration: its step was 2^-halvings of the full one
  double wall_s = 0.0;           // since the stage began
  std::string ToText() const;    // one line
};

struct FuelOptions {
  // Inside the homotopy's solves (residuals and STM).
  cr3bp::IntegratorOptions propagation = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  // Inside the bang-bang Newton (stage D), and in the re-integration that judges its result.
  // Over the 6-14 revolutions of 8-3 N a bang-bang end point at 1e-14 still shares the solve's
  // truncation error: solved at 1e-13 and judged at 1e-14 within 0.8-7.3e-9 VU, five of the
  // ladder's fuel extremals ended 1.4-2.6e-8 VU from the target at 1e-16, where
  // scripts/check_fuel.py's DOP853 in Sundman's s agreed; solved at 1e-15, all sixteen end
  // within 6.4e-9 at 1e-16 and 1.2e-9 by the script (shooting/README.md, "Minimum fuel: the
  // finish at 1e-15").
  cr3bp::IntegratorOptions newton_propagation = cr3bp::IntegratorOptions::WithTolerance(1e-15);
  cr3bp::IntegratorOptions reintegration =
      cr3bp::IntegratorOptions::WithTolerance(kFinestCheckTolerance);
  // Converged: the bang-bang re-integration within these of the target (LU, VU) and of lm(tf) = 0.
  double position_tolerance = 1e-8;
  double velocity_tolerance = 1e-8;
  double lm_tolerance = 1e-8;
  // Stage A: the start on the ray, k / k* (> 1), and the number of continuation points taken
  // down the scale before the continuation on tf takes over.
  double start_scale = 1.02;
  int scale_points = 4;
  // Stage C: eps from 1 down to 1e-2, then a decade at a time to this (> 0), the bang-bang
  // Newton (stage D) tried at each checkpoint.
  double eps_min = 1e-4;
  // The continuations' settings (their p_target, direction and bounds are set per stage).
  ArclengthOptions arclength;
  // Stage D: Newton iterations with a backtracking line search on |F|.
  int max_newton_iterations = 20;
  double newton_tolerance = 1e-10;
  // Wall clock for the whole homotopy, seconds.
  double max_wall_s = 300.0;
  // Told each accepted step as it is taken (none by default); it changes no step.
  std::function<void(const FuelStep&)> progress;

  bool IsValid(std::string* error) const;
};

enum class FuelTermination {
  kConverged,     // the bang-bang re-integration meets the tolerances
  kNotConverged,  // a stage stalled or the last solve misses the target: see message
  kInvalidInput,  // options, tf below tf_min, a non-finite guess
  kNotRun,
};
std::string_view ToString(FuelTermination termination);

struct FuelStage {
  std::string name;         // "scale", "tf", "eps", "bang-bang"
  std::string termination;  // the continuation's or Newton's
  int points = 0;           // continuation points, or Newton iterations
  int evaluations = 0;
  double wall_s = 0.0;
};

struct FuelSummary {
  FuelTermination termination = FuelTermination::kNotRun;
  std::string message = "SolveFuel was not called";
  std::vector<FuelStage> stages;
  double last_tf = 0.0;  // the last tf and eps the homotopy reached
  double last_eps = 1.0;
  double wall_s = 0.0;

  bool IsSolutionUsable() const { return termination == FuelTermination::kConverged; }
  std::string BriefReport() const;
  // BriefReport, then one line per stage.
  std::string FullReport() const;
};

struct FuelSolution {
  indirect::Costate lambda0 = indirect::Costate::Zero();  // multiplier 1
  double tf = 0.0;
  double eps = 0.0;
  double family_tf_min = 0.0;
  // The smoothed solution at tf that the bang-bang Newton converged from (at tf_min, the eps = 1
  // point on the ray): a sweep continues it on tf at this eps to the next tf, so that the next
  // point is the same family's (from eps = 1 the eps continuation at 1.5 tf_min of 10 N N_rev 5
  // ended on an N_rev 8 extremal).
  indirect::Costate lambda_smoothed = indirect::Costate::Zero();
  double eps_smoothed = 1.0;
  FuelReintegration reintegration;
  bool converged = false;
};

// k* of a minimum-time extremal: 2 / min_t (c |lv| / m + lm) over its accepted steps (with
// lambda multiplier 1).
double MinimumTimeScale(const ShootingProblem& problem,
                        const cr3bp::IntegratorOptions& propagation,
                        const indirect::Costate& lambda,
                        double tf_min);

// The homotopy A-D from the minimum-time extremal (lambda multiplier 1, tf_min) to the bang-bang
// solution at tf (>= tf_min).
FuelSolution SolveFuelFromMinimumTime(const ShootingProblem& problem,
                                      const indirect::Costate& lambda_min_time,
                                      double tf_min,
                                      double tf,
                                      const FuelOptions& options,
                                      FuelSummary* summary);

// From a fuel solution at another tf: B at its eps_smoothed from lambda_smoothed to tf, then C
// below that eps and D. For the propellant-versus-tf sweep.
FuelSolution SolveFuelFromFuel(const ShootingProblem& problem,
                               const FuelSolution& previous,
                               double tf,
                               const FuelOptions& options,
                               FuelSummary* summary);

// One point of a propellant-versus-tf curve.
struct FuelSweepPoint {
  FuelSolution solution;
  FuelSummary summary;
  // Converged, but on an extremal of another revolution count than the family's.
  bool other_family = false;
};

// The fuel solutions of one family at each tf of tfs (each >= tf_min, in the order given): the
// first by SolveFuelFromMinimumTime, each next from the one before (SolveFuelFromFuel), so that
// the curve follows the family. Ends after the first point that does not converge or that lands
// on another revolution count than family_n_rev. progress, if set, is told each point as it ends.
std::vector<FuelSweepPoint> SweepFuel(const ShootingProblem& problem,
                                      const indirect::Costate& lambda_min_time,
                                      double tf_min,
                                      int family_n_rev,
                                      const std::vector<double>& tfs,
                                      const FuelOptions& options,
                                      const std::function<void(const FuelSweepPoint&)>& progress);

// Newton with a backtracking line search on |F| (stage D) for a fixed-tf fuel problem on any
// dynamics: evaluate gives F(lambda) and, asked for the Jacobian, dF/dlambda (d_lambda). At most
// options.max_newton_iterations, until |F| <= options.newton_tolerance or the deadline; stage
// records it ("bang-bang"). accepted, if set, is told each iteration the line search accepted
// (its number from 1, the halvings of its step, the evaluation at the new lambda). True when |F|
// reached the tolerance.
using FuelResidualFunction =
    std::function<FuelEvaluation(const indirect::Costate& lambda, bool with_jacobian)>;
using FuelNewtonObserver =
    std::function<void(int iteration, int halvings, const FuelEvaluation& evaluation)>;
bool NewtonOnFuel(const FuelResidualFunction& evaluate,
                  const FuelOptions& options,
                  indirect::Costate* lambda,
                  std::chrono::steady_clock::time_point deadline,
                  FuelStage* stage,
                  const FuelNewtonObserver& accepted = {});

// Newton on the bang-bang problem at tf from lambda (stage D alone).
FuelSolution SolveBangBang(const ShootingProblem& problem,
                           const indirect::Costate& lambda,
                           double tf,
                           const FuelOptions& options,
                           FuelSummary* summary);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_FUEL_SHOOTING_H_
