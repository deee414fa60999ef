#ifndef LT3B_CR3BP_DETAIL_INTEGRATOR_IMPL_H_
#define LT3B_CR3BP_DETAIL_INTEGRATOR_IMPL_H_

// The implementation of cr3bp::Propagate (cr3bp/integrator.h, which includes this at its end and
// documents the behaviour): the two steppers under error control, the event locator and the
// integration loop. Not part of the API; include cr3bp/integrator.h.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cr3bp/format.h"
#include "cr3bp/integrator.h"
#include "cr3bp/odeint.h"

namespace lt3b::cr3bp {

namespace integrator_detail {

namespace odeint = boost::numeric::odeint;

// Odeint's default error checker with a tolerance vector: bit-identical to it when every atol_i
// is abs_tolerance (the same operations in the same order).
class ErrorChecker {
 public:
  using value_type = double;
  ErrorChecker(double abs_tolerance, double rel_tolerance, const std::vector<double>* each)
      : abs_(abs_tolerance), rel_(rel_tolerance), each_(each) {}
  static ErrorChecker Of(const IntegratorOptions& o) {
    return ErrorChecker(
        o.abs_tolerance, o.rel_tolerance, o.abs_tolerances.empty() ? nullptr : &o.abs_tolerances);
  }

  template <class Algebra, class State, class Deriv, class Err, class Time>
  double error(Algebra& /*algebra*/, const State& x, const Deriv& dxdt, Err& err, Time dt) const {
    using std::abs;
    const double adt = abs(dt);
    double worst = 0.0;
    const std::size_t n = x.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double atol = each_ != nullptr ? (*each_)[i] : abs_;
      const double q = abs(err[i]) / (atol + rel_ * (abs(x[i]) + adt * abs(dxdt[i])));
      worst = std::max(worst, q);
    }
    return worst;
  }

 private:
  double abs_;
  double rel_;
  const std::vector<double>* each_;
};

// One interface over the two steppers: try a controlled step, take a plain one, interpolate.
template <class Y, StepperKind kKind>
class Stepper;

template <class Y>
class Stepper<Y, StepperKind::kRkf78> {
 public:
  using Plain = odeint::runge_kutta_fehlberg78<Y>;
  explicit Stepper(const IntegratorOptions& o) : controlled_(ErrorChecker::Of(o)) {}

  // On success t is advanced and h is the controller's next suggestion; yb is the new state (fb
  // is filled by Derivative once the caller has fixed the step's end time).
  template <class System>
  bool Try(const System& sys, const Y& ya, const Y& fa, double& t, Y& yb, Y& /*fb*/, double& h) {
    return controlled_.try_step(sys, ya, fa, t, yb, h) == odeint::success;
  }
  template <class System>
  void Derivative(const System& sys, const Y& yb, Y& fb, double t) {
    sys(yb, fb, t);
  }
  // A plain step from ta to tb, with the derivative at tb.
  template <class System>
  void Step(const System& sys, const Y& ya, const Y& fa, double ta, double tb, Y& yb, Y& fb) {
    plain_.do_step(sys, ya, fa, ta, yb, tb - ta);
    sys(yb, fb, tb);
  }
  // Grid steps use the same plain stepper: the interpolant below needs nothing of the stages.
  template <class System>
  void GridStep(const System& sys, const Y& ya, const Y& fa, double ta, double tb, Y& yb, Y& fb) {
    Step(sys, ya, fa, ta, tb, yb, fb);
  }
  // Cubic Hermite on [ta, tb] of the first n components (n <= 0: all).
  void Interpolate(double t,
                   double ta,
                   const Y& ya,
                   const Y& fa,
                   double tb,
                   const Y& yb,
                   const Y& fb,
                   int n,
                   Y& out) const {
    const double h = tb - ta;
    const double u = (t - ta) / h;
    const double v = 1.0 - u;
    const double h00 = (1.0 + 2.0 * u) * v * v;
    const double h10 = u * v * v * h;
    const double h01 = u * u * (3.0 - 2.0 * u);
    const double h11 = -u * u * v * h;
    const std::size_t m = n > 0 ? static_cast<std::size_t>(n) : ya.size();
    for (std::size_t i = 0; i < m; ++i) {
      out[i] = h00 * ya[i] + h10 * fa[i] + h01 * yb[i] + h11 * fb[i];
    }
  }

 private:
  odeint::controlled_runge_kutta<Plain, ErrorChecker> controlled_;
  Plain plain_;
};

template <class Y>
class Stepper<Y, StepperKind::kDopri5> {
 public:
  using Plain = odeint::runge_kutta_dopri5<Y>;
  explicit Stepper(const IntegratorOptions& o) : controlled_(ErrorChecker::Of(o)) {}

  template <class System>
  bool Try(const System& sys, const Y& ya, const Y& fa, double& t, Y& yb, Y& fb, double& h) {
    return controlled_.try_step(sys, ya, fa, t, yb, fb, h) == odeint::success;
  }
  // FSAL: the last stage of the accepted step is the derivative at its end.
  template <class System>
  void Derivative(const System&, const Y&, Y&, double) {}
  template <class System>
  void Step(const System& sys, const Y& ya, const Y& fa, double ta, double tb, Y& yb, Y& fb) {
    plain_.do_step(sys, ya, fa, ta, yb, fb, tb - ta);
  }
  // A grid step keeps its stages in the controlled stepper, where Interpolate reads them.
  template <class System>
  void GridStep(const System& sys, const Y& ya, const Y& fa, double ta, double tb, Y& yb, Y& fb) {
    controlled_.stepper().do_step(sys, ya, fa, ta, yb, fb, tb - ta);
  }
  // The continuous extension of the last accepted (or grid) step; it fills every component.
  void Interpolate(double t,
                   double ta,
                   const Y& ya,
                   const Y& fa,
                   double tb,
                   const Y& yb,
                   const Y& fb,
                   int /*n*/,
                   Y& out) const {
    controlled_.stepper().calc_state(t, out, ya, fa, ta, yb, fb, tb);
  }

 private:
  odeint::controlled_runge_kutta<Plain, ErrorChecker> controlled_;
  Plain plain_;
};

template <class Y>
bool AllFinite(const Y& y) {
  return std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); });
}

// "" or what is wrong with the watch for a vector of n components over [t0, t1].
template <class Y>
std::string WatchError(const Watch<Y>& watch, std::size_t n, double t0, double t1) {
  std::string error;
  for (std::size_t k = 0; k < watch.events.size(); ++k) {
    if (!watch.events[k].IsValid(&error)) return Format("events[%zu]: ", k) + error;
  }
  if (watch.event_components < 0 || static_cast<std::size_t>(watch.event_components) > n) {
    return Format("event_components must be in [0, %zu], got %d", n, watch.event_components);
  }
  const double direction = t1 >= t0 ? 1.0 : -1.0;
  auto monotone = [&](std::span<const double> times) {
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (!std::isfinite(times[k])) return false;
      if (k > 0 && !(direction * (times[k] - times[k - 1]) > 0.0)) return false;
    }
    return true;
  };
  if (!monotone(watch.stop_times)) return "stop_times must be finite and run from t0 toward t1";
  if (!monotone(watch.sample_times)) return "sample_times must be finite and run from t0 toward t1";
  if (!watch.grid.empty()) {
    if (!monotone(watch.grid) || watch.grid.back() != t1 ||
        !(direction * (watch.grid.front() - t0) > 0.0)) {
      return "grid must run strictly from t0 to t1, ending at t1";
    }
  }
  return "";
}

// The events' sign tracking and root location over one accepted step.
template <class Y, class S, class System>
class EventLocator {
 public:
  EventLocator(const Watch<Y>& watch, double t0, const Y& y0, const System& sys, S& stepper)
      : watch_(watch), sys_(sys), stepper_(stepper), t0_(t0) {
    previous_.resize(watch.events.size());
    for (std::size_t k = 0; k < previous_.size(); ++k) {
      previous_[k] = watch.events[k].value(t0, y0.data());
    }
    scratch_ = y0;
  }

  // Every root in (ta, tb], in time order, stopping at the first stop event's.
  void Scan(double ta,
            const Y& ya,
            const Y& fa,
            double tb,
            const Y& yb,
            const Y& fb,
            std::vector<EventHit<Y>>* hits) {
    hits->clear();
    const std::span<const Event> events = watch_.events;
    for (std::size_t k = 0; k < events.size(); ++k) {
      const Event& e = events[k];
      double t_left = ta;
      double g_left = previous_[k];
      for (int j = 1; j <= e.scan_parts; ++j) {
        const double t_right = j == e.scan_parts ? tb : ta + (tb - ta) * j / e.scan_parts;
        double g_right;
        if (j == e.scan_parts) {
          g_right = e.value(tb, yb.data());
        } else {
          stepper_.Interpolate(t_right, ta, ya, fa, tb, yb, fb, watch_.event_components, scratch_);
          g_right = e.value(t_right, scratch_.data());
        }
        const bool rising = g_left < 0.0 && g_right >= 0.0;
        const bool falling = g_left > 0.0 && g_right <= 0.0;
        if ((rising && e.direction != EventDirection::kFalling) ||
            (falling && e.direction != EventDirection::kRising)) {
          EventHit<Y> hit;
          hit.event = static_cast<int>(k);
          hit.rising = rising;
          Locate(e, ta, ya, fa, tb, yb, fb, t_left, g_left, t_right, g_right, &hit);
          if (std::abs(hit.t - t0_) > StartZone(e)) hits->push_back(std::move(hit));
        }
        t_left = t_right;
        g_left = g_right;
      }
      previous_[k] = g_left;
    }
    const double direction = tb >= ta ? 1.0 : -1.0;
    std::stable_sort(hits->begin(), hits->end(), [&](const EventHit<Y>& a, const EventHit<Y>& b) {
      return direction * (a.t - b.t) < 0.0;
    });
    for (std::size_t k = 0; k < hits->size(); ++k) {
      if (events[(*hits)[k].event].action == EventAction::kStop) {
        hits->resize(k + 1);
        break;
      }
    }
  }

 private:
  double StartZone(const Event& e) const {
    const double round_off =
        8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t0_));
    return std::isfinite(e.time_tolerance) ? std::max(round_off, e.time_tolerance) : round_off;
  }

  double OnInterpolant(const Event& e,
                       double t,
                       double ta,
                       const Y& ya,
                       const Y& fa,
                       double tb,
                       const Y& yb,
                       const Y& fb) {
    stepper_.Interpolate(t, ta, ya, fa, tb, yb, fb, watch_.event_components, scratch_);
    return e.value(t, scratch_.data());
  }

  // The root in [tl, tr] (g of opposite signs or zero at tr): Illinois on the interpolant, then,
  // for a finite tolerance, Newton (or secant) iterations on exact sub-steps from ta.
  void Locate(const Event& e,
              double ta,
              const Y& ya,
              const Y& fa,
              double tb,
              const Y& yb,
              const Y& fb,
              double tl,
              double gl,
              double tr,
              double gr,
              EventHit<Y>* hit) {
    double root = tr;
    if (gr != 0.0) {
      double a = tl, fa_ = gl, b = tr, fb_ = gr;
      int side = 0;
      for (int it = 0; it < 200; ++it) {
        const double c = (a * fb_ - b * fa_) / (fb_ - fa_);
        const double width = std::abs(b - a);
        if (!(width >
              4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b))) ||
            !std::isfinite(c)) {
          break;
        }
        const double fc = OnInterpolant(e, c, ta, ya, fa, tb, yb, fb);
        if (fc == 0.0) {
          a = b = c;
          break;
        }
        if ((fc < 0.0) == (fb_ < 0.0)) {
          b = c;
          fb_ = fc;
          if (side == -1) fa_ *= 0.5;
          side = -1;
        } else {
          a = c;
          fa_ = fc;
          if (side == 1) fb_ *= 0.5;
          side = 1;
        }
      }
      root = 0.5 * (a + b);
    }
    hit->y = ya;
    if (!std::isfinite(e.time_tolerance)) {
      hit->t = root;
      stepper_.Interpolate(root, ta, ya, fa, tb, yb, fb, 0, hit->y);
      return;
    }
    // Newton on the exact sub-step map t -> g(t, y(t)): from the interpolant's root the first
    // correction is of the interpolation error and the second of its square.
    Y f = fa;
    double t = root;
    double t_prev = std::abs(tl - root) < std::abs(tr - root) ? tr : tl;
    double g_prev = t_prev == tl ? gl : gr;
    constexpr int kMaxIterations = 10;
    for (int it = 0; it < kMaxIterations; ++it) {
      if (t == ta) {
        hit->y = ya;
        f = fa;
      } else {
        stepper_.Step(sys_, ya, fa, ta, t, hit->y, f);
      }
      const double g = e.value(t, hit->y.data());
      double correction = 0.0;
      if (e.rate) {
        correction = -g / e.rate(t, hit->y.data(), f.data());
      } else if (g != g_prev) {
        correction = -g * (t - t_prev) / (g - g_prev);
      }
      if (!std::isfinite(correction) || std::abs(correction) <= e.time_tolerance) break;
      t_prev = t;
      g_prev = g;
      const double next = t + correction;
      // Kept inside the step: outside it the sub-step would extrapolate.
      const double lo = std::min(ta, tb);
      const double hi = std::max(ta, tb);
      t = next < lo ? 0.5 * (t + lo) : next > hi ? 0.5 * (t + hi) : next;
    }
    hit->t = t;
  }

  const Watch<Y>& watch_;
  const System& sys_;
  S& stepper_;
  double t0_;
  std::vector<double> previous_;
  Y scratch_;
};

template <StepperKind kKind, class System, class Y>
PropagationResult<Y> Run(const System& sys,
                         const Model& model,
                         const Y& y0,
                         double t0,
                         double t1,
                         const IntegratorOptions& o,
                         const Watch<Y>& watch) {
  using Clock = std::chrono::steady_clock;
  PropagationResult<Y> out;
  out.t_end = t0;
  out.y = y0;
  auto fail = [&](PropagationStatus status, std::string detail) {
    out.status = status;
    out.detail = std::move(detail);
    return out;
  };
  std::string error;
  if (!o.IsValid(&error)) return fail(PropagationStatus::kInvalidOptions, error);
  if (!o.abs_tolerances.empty() && o.abs_tolerances.size() != y0.size()) {
    return fail(PropagationStatus::kInvalidOptions,
                Format("IntegratorOptions::abs_tolerances has %zu entries for %zu components",
                       o.abs_tolerances.size(),
                       y0.size()));
  }
  if (!std::isfinite(t0) || !std::isfinite(t1)) {
    return fail(PropagationStatus::kInvalidOptions,
                Format("t0 and t1 must be finite, got %g and %g", t0, t1));
  }
  if (model.frame != Frame::kNone && !(model.lu_km > 0.0)) {
    return fail(PropagationStatus::kInvalidOptions,
                Format("Model::lu_km must be > 0, got %g", model.lu_km));
  }
  error = WatchError(watch, y0.size(), t0, t1);
  if (!error.empty()) return fail(PropagationStatus::kInvalidOptions, "Watch::" + error);
  if (!AllFinite(y0)) return fail(PropagationStatus::kNonFinite, "the initial vector");
  if (model.max_mass_rate > 0.0 && y0[6] - model.max_mass_rate * std::abs(t1 - t0) <= 0.0) {
    return fail(PropagationStatus::kPropellantExhausted,
                Format("full thrust spends the mass %.6g within %.6g of the %.6g asked",
                       y0[6],
                       y0[6] / model.max_mass_rate,
                       std::abs(t1 - t0)));
  }
  const double earth_guard2 =
      model.frame == Frame::kNone ? 0.0 : std::pow(model.EarthGuardLu(o), 2);
  const double moon_guard2 = model.frame == Frame::kNone ? 0.0 : std::pow(model.MoonGuardLu(o), 2);
  // "", or the primary whose guard sphere holds the position.
  auto inside_guard = [&](const Y& y) -> const char* {
    double re2 = 0.0, rm2 = 0.0;
    if (model.frame == Frame::kSynodic) {
      const double dx1 = y[0] + model.mu;
      const double dx2 = y[0] - (1.0 - model.mu);
      const double rho2 = y[1] * y[1] + y[2] * y[2];
      re2 = dx1 * dx1 + rho2;
      rm2 = dx2 * dx2 + rho2;
    } else if (model.frame == Frame::kEarthPolar) {
      // Earth-centred: the Moon sits at (1, 0, 0).
      re2 = y[0] * y[0] + y[2] * y[2];
      rm2 = re2 - 2.0 * y[0] * std::cos(y[1]) + 1.0;
    } else if (model.frame == Frame::kEarthCentred) {
      re2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
      rm2 = std::numeric_limits<double>::infinity();
    } else {
      return "";
    }
    if (re2 < earth_guard2) return "the Earth";
    if (rm2 < moon_guard2) return "the Moon";
    return "";
  };

  Stepper<Y, kKind> stepper(o);
  Y ya = y0, fa = y0, yb = y0, fb = y0;
  sys(ya, fa, t0);
  const bool has_events = !watch.events.empty();
  std::vector<EventHit<Y>> hits;
  std::optional<EventLocator<Y, Stepper<Y, kKind>, System>> locator;
  if (has_events) locator.emplace(watch, t0, y0, sys, stepper);
  if (watch.observer) watch.observer(t0, ya);

  const double direction = t1 >= t0 ? 1.0 : -1.0;
  const bool on_grid = !watch.grid.empty();
  const std::span<const double> stops = on_grid ? std::span<const double>() : watch.stop_times;
  std::size_t next_stop = 0;
  while (next_stop < stops.size() && direction * (stops[next_stop] - t0) < 0.0) ++next_stop;
  if (next_stop < stops.size() && stops[next_stop] == t0) {
    if (watch.at_stop) watch.at_stop(static_cast<int>(next_stop), ya);
    ++next_stop;
  }
  std::size_t next_sample = 0;
  while (next_sample < watch.sample_times.size() &&
         direction * (watch.sample_times[next_sample] - t0) < 0.0) {
    ++next_sample;
  }
  if (next_sample < watch.sample_times.size() && watch.sample_times[next_sample] == t0) {
    if (watch.at_sample) watch.at_sample(static_cast<int>(next_sample), ya);
    ++next_sample;
  }
  std::size_t next_grid = 0;
  // A step is stretched to land on the next stop (or t1) when it would fall short of it by less
  // than this fraction, so that no sliver of a step is left.
  constexpr double kStretch = 1e-6;
  double dt = direction * o.initial_step;
  const bool has_deadline = std::isfinite(o.max_wall_s);
  const Clock::time_point deadline =
      has_deadline ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(o.max_wall_s))
                   : Clock::time_point::max();
  double ta = t0;
  while (ta != t1) {
    if (out.steps >= o.max_steps) {
      return fail(
          PropagationStatus::kTooManySteps,
          Format("%lld accepted steps by t = %.17g", static_cast<long long>(out.steps), ta));
    }
    // The clock costs ~20 ns against a 13-stage step: read it at every step.
    if (has_deadline && Clock::now() > deadline) {
      return fail(PropagationStatus::kTimedOut, Format("%g s at t = %.17g", o.max_wall_s, ta));
    }
    double tb;
    bool landed_stop = false;
    if (on_grid) {
      tb = watch.grid[next_grid++];
      stepper.GridStep(sys, ya, fa, ta, tb, yb, fb);
    } else {
      const bool stop_ahead =
          next_stop < stops.size() && direction * (t1 - stops[next_stop]) >= 0.0;
      const double target = stop_ahead ? stops[next_stop] : t1;
      const bool lands = direction * (target - ta) <= std::abs(dt) * (1.0 + kStretch);
      double h = lands ? target - ta : dt;
      double t_step = ta;
      if (!stepper.Try(sys, ya, fa, t_step, yb, fb, h)) {
        ++out.rejected_steps;
        dt = h;
        if (!(std::abs(dt) > 0.0) || out.rejected_steps > o.max_steps) {
          return fail(PropagationStatus::kNonFinite,
                      Format("the step size collapsed at t = %.17g after %lld rejections",
                             ta,
                             static_cast<long long>(out.rejected_steps)));
        }
        continue;
      }
      // h is now the suggestion for the next step; after a shortened landing step the step size
      // that the error control had reached is kept.
      dt = lands ? direction * std::max(std::abs(dt), std::abs(h)) : h;
      tb = lands ? target : t_step;
      landed_stop = lands && stop_ahead;
      stepper.Derivative(sys, yb, fb, tb);
    }
    ++out.steps;
    if (!AllFinite(yb)) {
      out.t_end = tb;
      out.y = yb;
      return fail(PropagationStatus::kNonFinite, Format("after the step to t = %.17g", tb));
    }
    double t_limit = tb;
    if (has_events) {
      locator->Scan(ta, ya, fa, tb, yb, fb, &hits);
      if (!hits.empty() && watch.events[hits.back().event].action == EventAction::kStop) {
        t_limit = hits.back().t;
      }
    }
    while (next_sample < watch.sample_times.size() &&
           direction * (watch.sample_times[next_sample] - t_limit) <= 0.0) {
      Y& sample = out.y;  // scratch until the end
      stepper.Interpolate(watch.sample_times[next_sample], ta, ya, fa, tb, yb, fb, 0, sample);
      if (watch.at_sample) watch.at_sample(static_cast<int>(next_sample), sample);
      ++next_sample;
    }
    for (EventHit<Y>& hit : hits) out.events.push_back(std::move(hit));
    if (t_limit != tb) {
      out.t_end = out.events.back().t;
      out.y = out.events.back().y;
      if (watch.observer) watch.observer(out.t_end, out.y);
      out.status = PropagationStatus::kStoppedByEvent;
      return out;
    }
    if (const char* primary = inside_guard(yb); *primary != '\0') {
      out.t_end = tb;
      out.y = yb;
      return fail(PropagationStatus::kHitPrimary,
                  Format("inside the guard sphere of %s at t = %.17g", primary, tb));
    }
    if (landed_stop) {
      if (watch.at_stop) watch.at_stop(static_cast<int>(next_stop), yb);
      ++next_stop;
    }
    if (watch.observer) watch.observer(tb, yb);
    std::swap(ya, yb);
    std::swap(fa, fb);
    ta = tb;
  }
  out.t_end = t1;
  out.y = ya;
  return out;
}

}  // namespace integrator_detail

template <class System, class Y>
PropagationResult<Y> Propagate(const System& sys,
                               const Model& model,
                               const Y& y0,
                               double t0,
                               double t1,
                               const IntegratorOptions& options,
                               const Watch<Y>& watch) {
  switch (options.stepper) {
    case StepperKind::kDopri5:
      return integrator_detail::Run<StepperKind::kDopri5>(sys, model, y0, t0, t1, options, watch);
    case StepperKind::kRkf78:
      break;
  }
  return integrator_detail::Run<StepperKind::kRkf78>(sys, model, y0, t0, t1, options, watch);
}

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_DETAIL_INTEGRATOR_IMPL_H_
