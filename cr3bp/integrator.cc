#include "cr3bp/integrator.h"

namespace lt3b::cr3bp {

std::string_view ToString(StepperKind kind) {
  switch (kind) {
    case StepperKind::kRkf78:
      return "rkf78";
    case StepperKind::kDopri5:
      return "dopri5";
  }
  return "unknown";
}

bool IntegratorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "IntegratorOptions::" + message;
    return false;
  };
  if (!(abs_tolerance > 0.0))
    return fail(Format("abs_tolerance must be > 0, got %g", abs_tolerance));
  if (!(rel_tolerance >= 0.0) || !std::isfinite(rel_tolerance)) {
    return fail(Format("rel_tolerance must be finite and >= 0, got %g", rel_tolerance));
  }
  for (std::size_t i = 0; i < abs_tolerances.size(); ++i) {
    if (!(abs_tolerances[i] > 0.0)) {
      return fail(Format("abs_tolerances[%zu] must be > 0, got %g", i, abs_tolerances[i]));
    }
  }
  if (stepper != StepperKind::kRkf78 && stepper != StepperKind::kDopri5) {
    return fail(Format("stepper must be rkf78 or dopri5, got %d", static_cast<int>(stepper)));
  }
  if (!(initial_step > 0.0) || !std::isfinite(initial_step)) {
    return fail(Format("initial_step must be finite and > 0, got %g", initial_step));
  }
  if (max_steps < 1) {
    return fail(Format("max_steps must be >= 1, got %lld", static_cast<long long>(max_steps)));
  }
  if (!(max_wall_s > 0.0)) return fail(Format("max_wall_s must be > 0, got %g", max_wall_s));
  if (!(guard_radius_fraction >= 0.0 && guard_radius_fraction <= 1.0)) {
    return fail(Format("guard_radius_fraction must be in [0, 1], got %g", guard_radius_fraction));
  }
  return true;
}

IntegratorOptions IntegratorOptions::WithTolerance(double tolerance) {
  IntegratorOptions o;
  o.abs_tolerance = o.rel_tolerance = tolerance;
  return o;
}

bool Event::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "Event '" + name + "': " + message;
    return false;
  };
  if (!value) return fail("value must be set");
  if (direction != EventDirection::kRising && direction != EventDirection::kFalling &&
      direction != EventDirection::kBoth) {
    return fail(
        Format("direction must be rising, falling or both, got %d", static_cast<int>(direction)));
  }
  if (action != EventAction::kRecord && action != EventAction::kStop) {
    return fail(Format("action must be record or stop, got %d", static_cast<int>(action)));
  }
  if (!(time_tolerance > 0.0)) {
    return fail(Format("time_tolerance must be > 0 (infinity: the interpolant's root), got %g",
                       time_tolerance));
  }
  if (scan_parts < 1) return fail(Format("scan_parts must be >= 1, got %d", scan_parts));
  return true;
}

}  // namespace lt3b::cr3bp
