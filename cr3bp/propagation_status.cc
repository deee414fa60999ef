#include "cr3bp/propagation_status.h"

namespace lt3b::cr3bp {

std::string_view ToString(PropagationStatus status) {
  switch (status) {
    case PropagationStatus::kReachedEnd:
      return "reached the final time";
    case PropagationStatus::kStoppedByEvent:
      return "stopped by an event";
    case PropagationStatus::kHitPrimary:
      return "hit a primary";
    case PropagationStatus::kNonFinite:
      return "non-finite state";
    case PropagationStatus::kTooManySteps:
      return "too many steps";
    case PropagationStatus::kTimedOut:
      return "timed out";
    case PropagationStatus::kPropellantExhausted:
      return "propellant exhausted";
    case PropagationStatus::kInvalidOptions:
      return "invalid options";
  }
  return "unknown";
}

}  // namespace lt3b::cr3bp
