#ifndef LT3B_CR3BP_PROPAGATION_STATUS_H_
#define LT3B_CR3BP_PROPAGATION_STATUS_H_

#include <string_view>

namespace lt3b::cr3bp {

// How a propagation of the integration core (cr3bp/integrator.h) ended; every stage reports one
// of these instead of throwing.
enum class PropagationStatus {
  kReachedEnd,      // integrated to the final time
  kStoppedByEvent,  // an event with the stop action was located: the propagation ends there
  kHitPrimary,      // came inside the guard sphere of the Earth or the Moon, where the model breaks
                    // down
  kNonFinite,       // a non-finite state after an accepted step, or a step size that collapsed
  kTooManySteps,    // more accepted steps than IntegratorOptions::max_steps
  kTimedOut,        // longer than IntegratorOptions::max_wall_s of wall-clock time
  kPropellantExhausted,  // the mass would reach zero before the final time: the thrust
                         // acceleration tmax/m has no meaning there
  kInvalidOptions,       // options, events, stop times or the initial time were not valid: nothing
                         // was integrated
};

// One line that says what happened ("reached the final time", "hit a primary", ...).
std::string_view ToString(PropagationStatus status);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_PROPAGATION_STATUS_H_
