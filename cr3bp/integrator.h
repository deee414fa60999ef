#ifndef LT3B_CR3BP_INTEGRATOR_H_
#define LT3B_CR3BP_INTEGRATOR_H_

// The one integration core of lt3b. Every propagation of the project (the polar propagation of the
// approximate method with or without its sensitivities, the state and state-costate propagations
// with or without their STM, the adjoint of the costate estimate, the re-integration that judges
// convergence, multiple shooting) runs through Propagate() below.
//
// - A system is an Odeint system functor, sys(y, dydt, t), on a std::array or std::vector state.
// - The stepper is a parameter (IntegratorOptions::stepper): RKF78 under error control by default,
//   Dormand-Prince 5(4) with its continuous extension for independent checks.
// - Observers see the accepted steps and never change them; sample times are served from the
//   step's interpolant; stop times shorten steps so that the state there is exact.
// - Events g(t, y) = 0 are located on the step's interpolant (Illinois) and refined by Newton's
//   method (or the secant) on exact sub-steps from the step's start, to a stated tolerance in time
//   (Event::time_tolerance): from the interpolant's root the first correction is of the
//   interpolation error and the next of its square, so one or two sub-steps suffice.
// - Numerical failure is a PropagationStatus, never an exception.

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/propagation_status.h"
#include "cr3bp/units.h"

namespace lt3b::cr3bp {

enum class StepperKind {
  kRkf78,   // Runge-Kutta-Fehlberg 7(8): about a fifth of DOPRI5's steps here at better accuracy;
            // its interpolant is the cubic Hermite of the step's end values and derivatives
  kDopri5,  // Dormand-Prince 5(4), FSAL, with its own 4th-order continuous extension
};
std::string_view ToString(StepperKind kind);

struct IntegratorOptions {
  // Error control, component by component (Odeint's default error checker): a step of size h is
  // accepted when max_i |err_i| / (atol_i + rel_tolerance (|y_i| + |h| |y_i'|)) <= 1, with
  // atol_i = abs_tolerances[i] when that vector is given (one entry per propagated component)
  // and abs_tolerance otherwise.
  double abs_tolerance = 1e-12;
  double rel_tolerance = 1e-12;
  std::vector<double> abs_tolerances;
  StepperKind stepper = StepperKind::kRkf78;
  // First trial step, in the propagated time variable (TU, or s = t / tf for the polar
  // propagation); the sign follows the direction of the propagation.
  double initial_step = 1e-4;
  // Step guard: more accepted steps than this end with kTooManySteps; more rejected steps than
  // this, or a step size that reaches zero, end with kNonFinite.
  std::int64_t max_steps = 1000000;
  // Wall-clock guard for one propagation, seconds (> 0; infinity for none): kTimedOut.
  double max_wall_s = std::numeric_limits<double>::infinity();
  // The guard sphere of a primary is this fraction of its mean radius (in the case's LU): passing
  // below the surface is a matter for altitude reports, only the near-singular centre stops.
  double guard_radius_fraction = 0.1;

  bool IsValid(std::string* error) const;
  // The defaults with abs_tolerance = rel_tolerance = tolerance.
  static IntegratorOptions WithTolerance(double tolerance);
};

// Where the propagated vector keeps what the core checks between steps.
enum class Frame {
  kNone,        // no position in the vector (an adjoint alone): no guard spheres
  kSynodic,     // y[0..2] = synodic x, y, z (METHOD.md §1)
  kEarthPolar,  // y[0..2] = rE, thE, z, Earth-centred cylindrical (eq. 27)
  // y[0..2] = Earth-centred Cartesian position (the ephemeris model's inertial frame): only the
  // Earth's guard sphere, as the Moon's place depends on an epoch the core does not know
  kEarthCentred,
};

// What the core knows of the model, beyond the right-hand side.
struct Model {
  Frame frame = Frame::kNone;
  double mu = 0.0;
  // The case's length unit: the guard spheres, given in km by the primaries' radii, follow it.
  double lu_km = 0.0;
  // y[6] is the mass fraction, spent at most at this rate per unit of the propagated time (full
  // thrust); 0 when the vector has no mass. An interval over which full thrust would spend more
  // than the mass is refused before the first step (kPropellantExhausted): past the burnout an
  // integration steps through the singular tmax / m and reports the end reached with m < 0.
  double max_mass_rate = 0.0;

  double EarthGuardLu(const IntegratorOptions& o) const {
    return o.guard_radius_fraction * kEarthRadiusKm / lu_km;
  }
  double MoonGuardLu(const IntegratorOptions& o) const {
    return o.guard_radius_fraction * kMoonRadiusKm / lu_km;
  }
};

enum class EventDirection {
  kRising,   // g goes from negative to non-negative
  kFalling,  // g goes from positive to non-positive
  kBoth,
};
enum class EventAction {
  kRecord,  // the root is reported, the propagation goes on with the same steps
  kStop,    // the propagation ends at the root: final time and state are the event's
};

// An event function g(t, y) = 0 of the propagated time and vector (its first
// Watch::event_components components are all it may read).
struct Event {
  std::string name;
  std::function<double(double t, const double* y)> value;
  // dg/dt along the flow, given dy/dt at (t, y); optional. With it the root is refined by
  // Newton's method, without it by the secant method.
  std::function<double(double t, const double* y, const double* dydt)> rate;
  EventDirection direction = EventDirection::kBoth;
  EventAction action = EventAction::kRecord;
  // The root is refined on exact sub-steps from the step's start until the next correction is at
  // most this, in the propagated time (> 0). Infinity locates it on the step's interpolant only
  // (to round-off on the interpolant, whose state error is of the step's interpolation order).
  // A root within this of the initial time is the start's own and is not reported.
  double time_tolerance = 1e-12;
  // The step is cut into this many equal parts and g is evaluated on the interpolant at their
  // ends (>= 1): roots closer than a part's length may pair up unseen.
  int scan_parts = 4;

  bool IsValid(std::string* error) const;
};

template <class Y>
struct EventHit {
  int event = -1;  // index into Watch::events
  double t = 0.0;
  Y y{};  // the whole vector at t (exact sub-step, or interpolated for an infinite tolerance)
  bool rising = false;
};

// What a propagation watches besides its end point. Every member is optional.
template <class Y>
struct Watch {
  std::span<const Event> events;
  // Leading components the event functions read (0: all): only those are interpolated while
  // scanning a step, the whole vector at a root.
  int event_components = 0;
  // Times where the caller needs the exact state, strictly monotone from t0 toward t1: steps are
  // shortened to land on them; one at t0 is visited with y0. Times behind t0 or beyond t1 are
  // never visited.
  std::span<const double> stop_times;
  std::function<void(int index, const Y& y)> at_stop;
  // Times served from the step's interpolant (monotone from t0 toward t1): the steps are not
  // changed by them.
  std::span<const double> sample_times;
  std::function<void(int index, const Y& y)> at_sample;
  // Called at t0, at the end of every accepted step and at a stop event's root.
  std::function<void(double t, const Y& y)> observer;
  // Fixed steps without error control (step ends, strictly monotone from t0 to t1, the last t1):
  // a finite difference between two nearby inputs on one grid carries none of the controller's
  // noise. Stop times are ignored with a grid.
  std::span<const double> grid;
};

template <class Y>
struct PropagationResult {
  PropagationStatus status = PropagationStatus::kReachedEnd;
  std::string detail;  // what went wrong, with the time; empty when the end or a stop was reached
  double t_end = 0.0;  // t1, a stop event's root, or where the propagation failed
  Y y{};               // the vector at t_end
  std::vector<EventHit<Y>> events;  // in time order; a stop event's root last
  std::int64_t steps = 0;
  std::int64_t rejected_steps = 0;

  bool ok() const {
    return status == PropagationStatus::kReachedEnd || status == PropagationStatus::kStoppedByEvent;
  }
  // One line: the status, then the detail.
  std::string Message() const {
    return detail.empty() ? std::string(ToString(status))
                          : std::string(ToString(status)) + ": " + detail;
  }
};

// Propagates y0 from t0 to t1 (either direction) under sys with the stepper of the options,
// watching what watch asks for. Invalid options, events or times are kInvalidOptions; numerical
// failure is a status; neither throws.
template <class System, class Y>
PropagationResult<Y> Propagate(const System& sys,
                               const Model& model,
                               const Y& y0,
                               double t0,
                               double t1,
                               const IntegratorOptions& options,
                               const Watch<Y>& watch = {});

}  // namespace lt3b::cr3bp

// The steppers, the event locator and the loop behind Propagate: templates, so in a header, but
// not the API.
#include "cr3bp/detail/integrator_impl.h"

#endif  // LT3B_CR3BP_INTEGRATOR_H_
