#ifndef LT3B_APPROX_POLAR_PROPAGATOR_H_
#define LT3B_APPROX_POLAR_PROPAGATOR_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "approx/fourier_law.h"
#include "cr3bp/integrator.h"
#include "cr3bp/propagation_status.h"
#include "cr3bp/trajectory.h"
#include "cr3bp/units.h"

namespace lt3b::approx {

// ECRF state with mass: [rE, thE, z, rE', thE', z', m] (eq. 28), thE unwrapped.
using PolarState = Eigen::Matrix<double, 7, 1>;

using cr3bp::PropagationStatus;
using cr3bp::ToString;

// The options of the polar propagation: the core's, with the first trial step in s = t / tf.
// The defaults of the approximate method take 1e-5 (PolarIntegratorOptions).
cr3bp::IntegratorOptions PolarIntegratorOptions(double tolerance);

// A local minimum of the distance from the Earth's centre along the path (not counting t = 0),
// located by the integration core's perigee event on the step's cubic Hermite interpolant: at a
// minimum the distance is second-order in the time error, so the interpolant's root is as good as
// the step's interpolated position (O(h^4)).
struct Perigee {
  double t = 0.0;
  double distance = 0.0;        // LU
  Eigen::RowVectorXd gradient;  // d distance / d [tf, coefficients]; empty without sensitivities
};

struct PolarPropagation {
  // kPropellantExhausted is found before the first step, from m0 - (tmax/c) tf <= 0: then t_end
  // is 0 and final_state the initial state.
  PropagationStatus status = PropagationStatus::kReachedEnd;
  double t_end = 0.0;  // time reached, tf unless stopped early
  PolarState final_state = PolarState::Zero();
  // d final_state / d [tf, coefficients in FourierLaw order], 7 x (1 + law.size()); empty without.
  Eigen::MatrixXd sensitivity;
  double min_earth_distance = 0.0;  // LU, over accepted steps and located perigees
  double min_moon_distance = 0.0;   // LU, over accepted steps (the Moon stays ~60000 km away)
  std::vector<Perigee> perigees;
  // The end of every accepted step in s, ending at 1 when the propagation finished: the grid
  // PropagateOnGrid takes.
  std::vector<double> grid;
  std::int64_t steps = 0;
  std::int64_t rejected_steps = 0;
};

// Integrates eq. 28 under a FourierLaw with always-on thrust, in the normalised time s = t / tf so
// that tf is a parameter like the coefficients; with sensitivities it also integrates the
// variational equations d/ds (dx/dp) = tf (A dx/dp + B du/dp) + f e_tf.
class PolarPropagator {
 public:
  PolarPropagator(const cr3bp::Engine& engine,
                  double mu,
                  double lu_km,
                  const cr3bp::IntegratorOptions& options);

  // samples, when given, receives the synodic state and thrust direction at every accepted step.
  PolarPropagation Propagate(const FourierLaw& law,
                             double tf,
                             const PolarState& initial,
                             bool with_sensitivity,
                             cr3bp::Trajectory* samples = nullptr) const;

  // The same on the steps of grid (increasing step ends in (0, 1], the last 1) without error
  // control: a finite difference between two nearby laws on one grid carries none of the step
  // controller's noise, so its quotient is smooth in the law even on a coarse grid. Any other
  // grid is kInvalidOptions.
  PolarPropagation PropagateOnGrid(const FourierLaw& law,
                                   double tf,
                                   const PolarState& initial,
                                   bool with_sensitivity,
                                   const std::vector<double>& grid) const;

  // The swarm's propagation: RKF78's eighth-order formula at fixed steps of 2 pi /
  // steps_per_revolution in a regularised time tau, dtau/dt = sqrt(1 - mu) / rE^(3/2) +
  // sqrt(mu) / rM^(3/2) (rE, rM the distances from the Earth's and the Moon's centres: the mean
  // motions of circular orbits about each, added). A circular orbit about the Earth away from the
  // Moon is 2 pi of tau, so every revolution gets about the same number of steps whatever its
  // size, and an eccentric one's steps shorten at perigee (in angle they are sqrt(1 + e) times the
  // mean there); near the Moon its own term shortens them. The last step is taken in t to land on
  // tf. No error control, no sensitivities, no events: the perigees come from each step's cubic
  // Hermite interpolant of rE in tau, min_earth_distance from them and the step ends.
  // approx/README.md, "The swarm's propagation", has the ranking it keeps.
  PolarPropagation PropagateRegularized(const FourierLaw& law,
                                        double tf,
                                        const PolarState& initial,
                                        int steps_per_revolution) const;

 private:
  PolarPropagation Run(const FourierLaw& law,
                       double tf,
                       const PolarState& initial,
                       bool with_sensitivity,
                       const std::vector<double>* grid,
                       cr3bp::Trajectory* samples) const;

  cr3bp::Engine engine_;
  double mu_;
  double lu_km_;
  cr3bp::IntegratorOptions options_;
};

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_POLAR_PROPAGATOR_H_
