#include "cr3bp/events.h"

#include <stdexcept>

namespace lt3b::cr3bp {

Event ApsisEvent(Primary primary, Apsis apsis, double mu, double time_tolerance) {
  const double xp = primary == Primary::kEarth ? -mu : 1.0 - mu;
  Event e;
  e.name = std::string(primary == Primary::kEarth ? "earth " : "moon ") +
           (apsis == Apsis::kPeriapsis ? "periapsis" : "apoapsis");
  e.value = [xp](double, const double* y) {
    return (y[0] - xp) * y[3] + y[1] * y[4] + y[2] * y[5];
  };
  e.rate = [xp](double, const double* y, const double* f) {
    return f[0] * y[3] + f[1] * y[4] + f[2] * y[5] + (y[0] - xp) * f[3] + y[1] * f[4] + y[2] * f[5];
  };
  e.direction = apsis == Apsis::kPeriapsis ? EventDirection::kRising : EventDirection::kFalling;
  e.time_tolerance = time_tolerance;
  return e;
}

Event PolarEarthApsisEvent(Apsis apsis, double time_tolerance) {
  Event e;
  e.name = apsis == Apsis::kPeriapsis ? "earth periapsis" : "earth apoapsis";
  e.value = [](double, const double* y) { return y[0] * y[3] + y[2] * y[5]; };
  e.rate = [](double, const double* y, const double* f) {
    return f[0] * y[3] + y[0] * f[3] + f[2] * y[5] + y[2] * f[5];
  };
  e.direction = apsis == Apsis::kPeriapsis ? EventDirection::kRising : EventDirection::kFalling;
  e.time_tolerance = time_tolerance;
  return e;
}

Event PlaneCrossingEvent(
    int axis, double value, EventDirection direction, EventAction action, double time_tolerance) {
  if (axis < 0 || axis > 2) {
    throw std::invalid_argument(Format("PlaneCrossingEvent: axis must be 0, 1 or 2, got %d", axis));
  }
  Event e;
  e.name = Format("%c = %g", "xyz"[axis], value);
  e.value = [axis, value](double, const double* y) { return y[axis] - value; };
  e.rate = [axis](double, const double*, const double* f) { return f[axis]; };
  e.direction = direction;
  e.action = action;
  e.time_tolerance = time_tolerance;
  return e;
}

}  // namespace lt3b::cr3bp
