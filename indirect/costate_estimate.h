#ifndef LT3B_INDIRECT_COSTATE_ESTIMATE_H_
#define LT3B_INDIRECT_COSTATE_ESTIMATE_H_

// Initial costates of the minimum-time problem from a thrust-direction history, the bridge from
// the approximate solution to the shooting (indirect/README.md explains the method).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/trajectory.h"
#include "cr3bp/units.h"
#include "indirect/min_time_system.h"

namespace lt3b::indirect {

enum class EstimateStatus {
  kNotRun,             // EstimateCostates was not called (a guess read from a file is kSuccess)
  kSuccess,            // lambda0 and tf are set, with H(0) = 0 and lm(tf) = 0 on their extremal
  kInvalidTrajectory,  // fewer than 3 samples, times not increasing, non-finite or u != 1
  kRankDeficient,      // the samples do not determine lv(t): the adjoint rows are singular
  kIllConditioned,     // a second costate direction fits the thrust about as well as the best
  kNegativeScale,      // H(0) = 0 needs a scale that is not positive and finite: the history is
                       // not that of a minimum-time extremal
  kExtremalFailed,     // the extremal from the fitted direction did not reach tf
};
std::string_view ToString(EstimateStatus status);

struct EstimateOptions {
  // RKF78 error control of the 6x6 adjoint transition matrix along the interpolated path.
  double adjoint_tolerance = 1e-12;
  // The extremal: fit statistics, lm(0), and the refinement.
  cr3bp::IntegratorOptions propagation;
  // |thrust| of every sample must be 1 within this: the minimum-time control is always on.
  double thrust_norm_tolerance = 1e-9;
  // Largest condition number of the stacked adjoint rows sqrt(w_k) B_k, lv(t_k) = B_k p(0), with
  // columns scaled to unit norm (the square root of the Gramian's), before the fit is called
  // rank-deficient.
  double max_condition = 1e12;
  // The fit minimises a weighted mean of sin^2(angle) (a number in [0, 1]); the second-best
  // direction must be worse by at least this, or the direction is not determined.
  double min_eigenvalue_gap = 1e-10;
  // The fit is refined by Gauss-Newton (Ceres Levenberg-Marquardt on the unit sphere) against the
  // thrust angles, first along the given path (always), then, if refine, against the propagated
  // extremal's thrust (indirect/README.md). Each refinement is kept only where it lowers its
  // weighted squared mismatch by at least min_refinement_gain (relative).
  bool refine = true;
  int max_refinement_iterations = 30;
  double min_refinement_gain = 1e-2;

  bool IsValid(std::string* error) const;
};

// "Most of the arc" in fit statistics: this fraction of the time.
inline constexpr double kMostOfArc = 0.9;

// Per-sample angles summarised with the samples' time weights, degrees.
struct AngleFit {
  double rms_deg = 0.0;
  double max_deg = 0.0;
  // The angle that the samples stay within for kMostOfArc of the time (a time-weighted quantile).
  double most_deg = 0.0;
};

struct CostateGuess {
  EstimateStatus status = EstimateStatus::kNotRun;
  std::string message = "EstimateCostates was not called";
  // [lr, lv, lm] at the first sample in the synodic frame, cost multiplier 1.
  Costate lambda0 = Costate::Zero();
  double tf = 0.0;  // duration of the trajectory, TU
  // -lv of the adjoint along the given path against the given thrust, at every sample.
  AngleFit path_fit;
  // The thrust of the extremal propagated from (x0, lambda0) against the given thrust, at every
  // sample: what a shooting solver starts from. Per sample in extremal_angle_deg.
  AngleFit extremal_fit;
  std::vector<double> extremal_angle_deg;
  // The smallest two generalised eigenvalues of the fit (weighted mean sin^2 of the angle).
  double fit_eigenvalue = 0.0;
  double second_eigenvalue = 0.0;
  bool refined = false;  // the refinement was kept
  int refinement_iterations = 0;
  double extremal_cost_before_refinement = 0.0;  // sum_k w_k |alpha_k - a_k|^2
  double extremal_cost = 0.0;

  // [lambda0, lr, lv, lm] / |[lambda0, lr, lv, lm]| with lambda0 = 1: the normalised form.
  Eigen::Matrix<double, 8, 1> UnitForm() const;
};

// Costates that make the minimum-time extremal from trajectory.front() follow the trajectory's
// thrust direction. The samples must be dense and accurate, as the accepted steps of an RKF78
// propagation are: positions between them are quintic Hermite interpolants. lu_km is the case's
// length unit, for the guard spheres of the extremal's propagation.
CostateGuess EstimateCostates(const cr3bp::Trajectory& trajectory,
                              const cr3bp::Engine& engine,
                              double mu,
                              double lu_km,
                              const EstimateOptions& options = {});

// The weights of the samples as nodes of the trapezoidal rule in time.
std::vector<double> TimeWeights(const cr3bp::Trajectory& trajectory);

// AngleFit of per-sample angles, one per sample of trajectory.
AngleFit AngleStatistics(const cr3bp::Trajectory& trajectory, const std::vector<double>& angle_deg);

}  // namespace lt3b::indirect

#endif  // LT3B_INDIRECT_COSTATE_ESTIMATE_H_
