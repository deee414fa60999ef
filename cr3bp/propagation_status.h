#ifndef LT3B_CR3BP_PROPAGATION_STATUS_H_
#define LT3B_CR3BP_PROPAGATION_STATUS_H_

#include <string_view>

namespace lt3b::cr3bp {

// How a propagation ended; every stage's propagator reports one of these instead of throwing.
enum class PropagationStatus {
  kReachedEnd,    // integrated to the final time
  kHitPrimary,    // came inside the guard sphere of the Earth or the Moon, where the model breaks
                  // down
  kNonFinite,     // a non-finite state after an accepted step, or a step size that collapsed
  kTooManySteps,  // more accepted steps than the propagator's step guard
  kPropellantExhausted,  // the mass would reach zero before the final time: the thrust
                         // acceleration tmax/m has no meaning there
};
std::string_view ToString(PropagationStatus status);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_PROPAGATION_STATUS_H_
