#ifndef LT3B_CR3BP_EVENTS_H_
#define LT3B_CR3BP_EVENTS_H_

// The events the stages use, for the integration core (cr3bp/integrator.h). Their rates are
// written with dy/d(propagated time) as the core passes it, so they hold in TU and in the polar
// propagation's s = t / tf alike.

#include "cr3bp/integrator.h"

namespace lt3b::cr3bp {

enum class Primary { kEarth, kMoon };
enum class Apsis { kPeriapsis, kApoapsis };

// A periapsis or apoapsis over a primary, synodic layout [r, v, ...]:
//   g = (r - r_P) . v = |r - r_P| d|r - r_P|/dt,
// rising at a periapsis and falling at an apoapsis; dg/dt = r' . v + (r - r_P) . v'.
Event ApsisEvent(Primary primary, Apsis apsis, double mu, double time_tolerance = 1e-12);

// The same over the Earth in the Earth-centred polar layout [rE, thE, z, rE', thE', z', ...]
// (eq. 27): g = rE rE' + z z', the Earth distance being sqrt(rE^2 + z^2).
Event PolarEarthApsisEvent(Apsis apsis, double time_tolerance = 1e-12);

// A crossing of the plane y[axis] = value (axis 0, 1, 2 for x, y, z) in a layout with the
// velocity at y[axis + 3]: g = y[axis] - value, dg/dt = y[axis]'.
Event PlaneCrossingEvent(int axis,
                         double value,
                         EventDirection direction,
                         EventAction action = EventAction::kRecord,
                         double time_tolerance = 1e-12);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_EVENTS_H_
