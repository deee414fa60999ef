#ifndef LT3B_SHOOTING_EPHEMERIS_SHOOTING_H_
#define LT3B_SHOOTING_EPHEMERIS_SHOOTING_H_

// Shooting of the minimum-time problem in the ephemeris model (ephemeris/min_time_system.h) and
// its continuation in the homotopy parameter eps from the CR3BP (eps = 0) to the ephemeris
// (eps = 1), on the machinery of the CR3BP's shooting: the unit costate, Ceres with
// ShootingSolver::Options, the one convergence rule and the one arclength continuation.
//
// Unknowns: z = [lambda0, lr(0), lv(0), lm(0)] / |.| (8, inertial) and tf. Residuals (9):
//   r(tf) - r_f(tf) (3), v(tf) - v_f(tf) (3), lm(tf),
//   H(tf) - [lr, lv](tf) . dx_f/dt(tf)    (the transversality of a free final time with a moving
//                                          target: H(tf) + nu . dpsi/dt = 0, nu = [lr, lv](tf)),
//   |z|^2 - 1.
// H is not constant here (the bodies move), so the condition is at tf, not at 0. At eps = 0 it
// is the CR3BP's H = 0: with the target at rest in the circling frame, dx_f/dt is the frame's
// own motion and the term is the difference between the two frames' Hamiltonians.
//
// The boundary points at eps (shooting/README.md, "The ephemeris homotopy"):
//   departure  (1 - eps) CircularImage(x_0, 0) + eps FixedMap(x_0, 0)   (the same position:
//              the fixed map and the circling frame share C0 and the case's LU at t = 0)
//   target     (1 - eps) CircularImage(x_f, t) + eps PulsatingMap(x_f, t)
// so that the CR3BP extremal's image is a solution at eps = 0, and at eps = 1 the departure is
// the GTO at its own size and the target the CR3BP's point where the real Moon puts it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/trajectory.h"
#include "ephemeris/epoch.h"
#include "ephemeris/forces.h"
#include "ephemeris/frame.h"
#include "ephemeris/fuel_system.h"
#include "ephemeris/min_time_system.h"
#include "shooting/arclength.h"
#include "shooting/fuel_shooting.h"
#include "shooting/shooting_solver.h"

namespace lt3b::shooting {

// The target's rates come from fourth-order central differences of the pulsating map over
// this step (TU, ~1 h): the map's velocity carries eraMoon98's differencing noise, ~3e-11 VU,
// so the acceleration is good to ~3e-9 VU/TU and its truncation (h^4 |x^(5)| / 30) ~3e-10.
inline constexpr double kTargetRateStepTu = 1e-2;

// One boundary point and how it moves, inertial and normalised.
struct BoundaryPoint {
  cr3bp::Vector6 x = cr3bp::Vector6::Zero();
  cr3bp::Vector6 rate = cr3bp::Vector6::Zero();   // dx/dt
  cr3bp::Vector6 rate2 = cr3bp::Vector6::Zero();  // d2x/dt2
  cr3bp::Vector6 per_eps = cr3bp::Vector6::Zero();
  cr3bp::Vector6 rate_per_eps = cr3bp::Vector6::Zero();  // d(dx/dt)/deps
};

// The problem at an epoch: the case's departure and target (synodic) and the model.
struct EphemerisProblem {
  double mu = 0.0;
  cr3bp::Units units;
  cr3bp::Engine engine;
  cr3bp::Vector6 departure = cr3bp::Vector6::Zero();  // synodic, the case's initial state
  cr3bp::Vector6 target = cr3bp::Vector6::Zero();     // synodic, the case's target
  ephemeris::ForceModel model;

  // The case at the epoch, the model's table over [0, span_tu] (InputError naming field when
  // that leaves the ephemeris's validity).
  static EphemerisProblem FromCase(const cr3bp::Case& c,
                                   const ephemeris::Epoch& epoch,
                                   double span_tu,
                                   const std::string& field);

  BoundaryPoint Departure(double eps) const;
  BoundaryPoint Target(double t, double eps) const;
  ephemeris::CircularImage Circular() const;
  // km, km/s <-> LU, LU/TU.
  cr3bp::Vector6 Normalised(const cr3bp::Vector6& km) const;
  cr3bp::Vector6 InKm(const cr3bp::Vector6& normalised) const;
};

// The residuals above at eps and their exact Jacobian: the STM for d y(tf)/dz, the flow for
// tf, the closed forms of the transversality row (dH/dy(tf) = [-dlambda/dt, dx/dt]) and, for
// the continuation, the eps column (psi of the STM propagation, the departure's and the
// target's motion in eps). false when a propagation fails or the deadline passed.
class EphemerisCostFunction : public ceres::SizedCostFunction<kResidualSize, kUnitCostateSize, 1> {
 public:
  using Clock = std::chrono::steady_clock;
  EphemerisCostFunction(const EphemerisProblem& problem,
                        const cr3bp::IntegratorOptions& propagation,
                        double eps,
                        Clock::time_point deadline = Clock::time_point::max());

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;
  // The same with d_eps (9 values): dF/deps at fixed (z, tf).
  bool EvaluateWithEpsDerivative(double const* const* parameters,
                                 double* residuals,
                                 double** jacobians,
                                 double* d_eps) const;

 private:
  const EphemerisProblem* problem_;
  cr3bp::IntegratorOptions propagation_;
  double eps_;
  Clock::time_point deadline_;
};

// The extremal in the model at eps, costates with the cost multiplier 1 (inertial).
struct EphemerisSolution {
  double eps = 0.0;
  indirect::Costate lambda0 = indirect::Costate::Zero();
  UnitCostate unit = UnitCostate::Zero();
  double tf = 0.0;
  double m_p = 0.0;
  Residuals residual = Residuals::Zero();  // at the final Ceres point
  // The re-integration at the reintegration options: arrival the target at tf, pos_err (LU),
  // vel_err (VU), lm_tf, h0 = H(0); transversality 0 (no free phase).
  Reintegration reintegration;
  double terminal_condition = 0.0;  // H(tf) - [lr, lv](tf) . dx_f/dt on the re-integration
  cr3bp::Trajectory trajectory;     // inertial samples of the re-integration
  bool converged = false;
};

// The Ceres solve at fixed eps from z (unit form) and tf, judged by CheckConvergence on its
// re-integration as ShootingSolver's; summary as ShootingSolver's.
EphemerisSolution SolveEphemeris(const EphemerisProblem& problem,
                                 const ShootingSolver::Options& options,
                                 const UnitCostate& z,
                                 double tf,
                                 double eps,
                                 ShootingSummary* summary);

// The extremal from lambda (multiplier 1) integrated at options, and its errors.
Reintegration ReintegrateEphemeris(const EphemerisProblem& problem,
                                   const cr3bp::IntegratorOptions& options,
                                   const indirect::Costate& lambda,
                                   double tf,
                                   double eps,
                                   cr3bp::Trajectory* samples,
                                   double* terminal_condition);

// From the CR3BP extremal (its costates with multiplier 1, synodic, and tf): its image at
// eps = 0, followed by Continue in w = [z, tf, eps] to eps = 1, then solved there once more.
struct EphemerisContinuation {
  ArclengthSummary curve;
  EphemerisSolution solution;  // at eps = 1, or the last point reached
  ShootingSummary summary;     // the final solve's
  double wall_s = 0.0;
  bool IsSolutionUsable() const { return solution.converged && solution.eps == 1.0; }
};

// The CR3BP extremal's image at eps = 0 in unit form (the departure is the circling frame's).
UnitCostate MappedUnitCostate(const EphemerisProblem& problem, const indirect::Costate& synodic);

EphemerisContinuation ContinueToEphemeris(const EphemerisProblem& problem,
                                          const ShootingSolver::Options& options,
                                          const ArclengthOptions& arclength,
                                          const indirect::Costate& synodic_lambda,
                                          double tf);

// The minimum-fuel problem in the model (ephemeris/fuel_system.h) at a fixed tf, as
// shooting/fuel_shooting.h's in the CR3BP: unknowns lambda(0) = [lr, lv, lm] (7, inertial, cost
// multiplier 1), residuals (7) r(tf) - r_f(tf), v(tf) - v_f(tf), lm(tf), departure and target
// at eps as above (the target at the fixed tf: no H condition). d_lambda from the STM's costate
// columns (across switches by saltation), d_tf = f(y(tf)) - dx_f/dt, d_eps = psi + Phi dx_0/deps -
// dx_f/deps at the given smoothing.
FuelEvaluation EvaluateEphemerisFuel(const EphemerisProblem& problem,
                                     const cr3bp::IntegratorOptions& propagation,
                                     const indirect::Costate& lambda,
                                     double tf,
                                     double eps,
                                     double smoothing,
                                     bool with_jacobian);

// The fuel extremal from lambda integrated again at options, judged as the CR3BP's
// (FuelReintegration's end-point errors; no synodic angle, no located periapses here).
struct EphemerisFuelReintegration {
  indirect::PropagationStatus status = indirect::PropagationStatus::kReachedEnd;
  cr3bp::Vector6 arrival = cr3bp::Vector6::Zero();  // the target at tf
  double pos_err = 0.0;                             // LU
  double vel_err = 0.0;                             // VU
  double lm_tf = 0.0;
  double m_final = 0.0;
  double max_switch_s = 0.0;     // max |S| at the located switches
  double min_switch_rate = 0.0;  // min |dS/dt| there (0 without switches)
  std::vector<indirect::FuelSwitch> switches;
  std::vector<indirect::FuelSample> samples;  // accepted steps, inertial
};
EphemerisFuelReintegration ReintegrateEphemerisFuel(const EphemerisProblem& problem,
                                                    const cr3bp::IntegratorOptions& options,
                                                    const indirect::Costate& lambda,
                                                    double tf,
                                                    double eps,
                                                    double smoothing);

// The CR3BP fuel extremal's costates (synodic, multiplier 1) mapped onto the circling frame at
// t = 0: lambda = M^-T lambda_s (CircularImage), the multiplier unchanged.
indirect::Costate MappedCostate(const EphemerisProblem& problem, const indirect::Costate& synodic);

// From a CR3BP fuel extremal at smoothing s (its costates, synodic, and its tf): its image at
// eps = 0, followed by Continue in w = [lambda / |lambda_image|, eps] to eps = 1 at s and the
// same tf, then NewtonOnFuel at eps = 1 (bang-bang for s = 0, the rule `lt3b fuel`'s final
// solution is converged with), judged by the re-integration at options.reintegration within
// options' position, velocity and lm tolerances.
struct EphemerisFuelSolution {
  indirect::Costate lambda0 = indirect::Costate::Zero();  // inertial, multiplier 1
  double tf = 0.0;
  double eps = 0.0;
  double smoothing = 0.0;
  double m_p = 0.0;  // 1 - m(tf) of the re-integration
  EphemerisFuelReintegration reintegration;
  bool converged = false;
};
struct EphemerisFuelContinuation {
  ArclengthSummary curve;
  FuelStage newton;
  EphemerisFuelSolution solution;  // at eps = 1, or the last point reached
  double wall_s = 0.0;
  bool IsSolutionUsable() const { return solution.converged && solution.eps == 1.0; }
};
EphemerisFuelContinuation ContinueFuelToEphemeris(const EphemerisProblem& problem,
                                                  const FuelOptions& options,
                                                  const ArclengthOptions& arclength,
                                                  const indirect::Costate& synodic_lambda,
                                                  double tf,
                                                  double smoothing);

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_EPHEMERIS_SHOOTING_H_
