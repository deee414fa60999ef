#include "approx/polar_propagator.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <ceres/jet.h>

#include "cr3bp/dynamics.h"
#include "cr3bp/odeint.h"

namespace lt3b::approx {
namespace odeint = boost::numeric::odeint;

bool PropagatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "PropagatorOptions::" + message;
    return false;
  };
  if (!(abs_tolerance > 0.0)) return fail("abs_tolerance must be > 0");
  if (!(rel_tolerance >= 0.0)) return fail("rel_tolerance must be >= 0");
  if (!(initial_step > 0.0 && initial_step <= 1.0)) return fail("initial_step must be in (0, 1]");
  if (max_steps < 1) return fail("max_steps must be >= 1");
  if (!(guard_radius_fraction > 0.0 && guard_radius_fraction <= 1.0)) {
    return fail("guard_radius_fraction must be in (0, 1]");
  }
  return true;
}

namespace {

constexpr int kN = cr3bp::kStateSize;

// Cubic Hermite interpolation on [0, 1] of a quantity with values y0, y1 and derivatives d0, d1
// (with respect to the unit interval): value and derivative at u.
struct Hermite {
  double y0, y1, d0, d1;
  double Value(double u) const {
    const double u2 = u * u;
    const double u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * d0 + (-2 * u3 + 3 * u2) * y1 +
           (u3 - u2) * d1;
  }
  double Slope(double u) const {
    const double u2 = u * u;
    return (6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * d0 + (-6 * u2 + 6 * u) * y1 +
           (3 * u2 - 2 * u) * d1;
  }
};

// The law at one time s: what every right-hand side at that time needs of it.
struct LawAt {
  double s;
  cr3bp::ThrustAngleTrig<double> trig;
  double* basis_delta;  // delta.size() then phi.size() values, with sensitivities only
  double* basis_phi;
};

// RKF78 evaluates the right-hand side 13 times a step at only 10 distinct times (c = 0, 1/6 and 1
// twice each), and a step starts at the time where the previous one ended, so a step needs the law
// at 9 new times, not 13; the law (a walk of the harmonics and three sin/cos pairs) is most of the
// plain right-hand side's cost. The cache is direct-mapped on the bits of s, so a look-up is one
// comparison (a scan of the recent times cost as much as it saved); two live times that share a
// slot only cost a re-evaluation. A hit is exact: the stepper forms each stage time the same way
// (t + c dt), so it returns what evaluating would.
class LawCache {
 public:
  LawCache(const FourierLaw& law, bool with_basis) : law_(law) {
    for (LawAt& slot : slots_) slot.s = std::numeric_limits<double>::quiet_NaN();
    if (with_basis) basis_.resize(static_cast<std::size_t>(kSlots * law.size()));
  }

  const LawAt& At(double s) {
    const std::size_t index = (std::bit_cast<std::uint64_t>(s) * 0x9E3779B97F4A7C15ull) >> 59;
    LawAt& slot = slots_[index];
    if (slot.s == s) return slot;
    slot.s = s;
    slot.basis_delta = basis_.empty() ? nullptr : basis_.data() + index * law_.size();
    slot.basis_phi = basis_.empty() ? nullptr : slot.basis_delta + law_.delta.size();
    double delta, phi;
    law_.Evaluate(std::numbers::pi * s, &delta, &phi, slot.basis_delta, slot.basis_phi);
    slot.trig = {std::sin(delta), std::cos(delta), std::sin(phi), std::cos(phi)};
    return slot;
  }

 private:
  static constexpr int kSlots = 32;  // the top 5 bits of the hash
  const FourierLaw& law_;
  std::array<LawAt, kSlots> slots_;
  std::vector<double> basis_;
};

// sin and cos of a Jet that is an independent variable (derivative 1 in slot), from its value's
// stored sin and cos, exactly as ceres::sin and ceres::cos would form them.
template <typename Jet>
void JetSinCos(double sin_value, double cos_value, int slot, Jet* sin_jet, Jet* cos_jet) {
  const Jet unit(0.0, slot);
  *sin_jet = Jet(sin_value, cos_value * unit.v);
  *cos_jet = Jet(cos_value, -sin_value * unit.v);
}

// The right-hand side in s: the state alone, or the state followed by the 7 x P sensitivity matrix
// (column-major), P = 1 + law.size(), column 0 for tf. The cache is the propagation's own, so the
// system stays cheap to copy for odeint and one propagation never sees another's law.
struct PolarSystem {
  const FourierLaw* law;
  double tf;
  cr3bp::Engine engine;
  double mu;
  LawCache* cache;

  void operator()(const std::array<double, kN>& x, std::array<double, kN>& dxds, double s) const {
    cr3bp::PolarDerivative(x.data(), cache->At(s).trig, 1.0, engine, mu, dxds.data());
    for (double& v : dxds) v *= tf;
  }

  void operator()(const std::vector<double>& y, std::vector<double>& dyds, double s) const {
    using Jet = ceres::Jet<double, kN + 2>;
    const LawAt& at = cache->At(s);
    Jet xj[kN];
    for (int i = 0; i < kN; ++i) xj[i] = Jet(y[i], i);
    cr3bp::ThrustAngleTrig<Jet> trig;
    JetSinCos(at.trig.sin_delta, at.trig.cos_delta, kN, &trig.sin_delta, &trig.cos_delta);
    JetSinCos(at.trig.sin_phi, at.trig.cos_phi, kN + 1, &trig.sin_phi, &trig.cos_phi);
    Jet fj[kN];
    cr3bp::PolarDerivative(xj, trig, Jet(1.0), engine, mu, fj);

    const int p = 1 + law->size();
    Eigen::Matrix<double, kN, kN> a;
    Eigen::Matrix<double, kN, 2> b;
    for (int i = 0; i < kN; ++i) {
      dyds[i] = tf * fj[i].a;
      a.row(i) = fj[i].v.head<kN>().transpose();
      b.row(i) = fj[i].v.tail<2>().transpose();
    }
    Eigen::Map<const Eigen::Matrix<double, kN, Eigen::Dynamic>> phi_in(y.data() + kN, kN, p);
    Eigen::Map<Eigen::Matrix<double, kN, Eigen::Dynamic>> phi_out(dyds.data() + kN, kN, p);
    phi_out.noalias() = tf * (a * phi_in);

    // Control sensitivities: d delta / d(a_n, b_n) and d phi / d(c_n, d_n) are the Fourier basis.
    const int nd = law->delta.size();
    const int np = law->phi.size();
    for (int k = 0; k < nd; ++k) phi_out.col(1 + k) += (tf * at.basis_delta[k]) * b.col(0);
    for (int k = 0; k < np; ++k) phi_out.col(1 + nd + k) += (tf * at.basis_phi[k]) * b.col(1);
    for (int i = 0; i < kN; ++i) phi_out(i, 0) += fj[i].a;
  }
};

bool AllFinite(const double* x, std::size_t n) {
  return std::all_of(x, x + n, [](double v) { return std::isfinite(v); });
}

double EarthDistance2(const double* x) { return x[0] * x[0] + x[2] * x[2]; }

// In Earth-centred coordinates the Moon sits at (1, 0, 0).
double MoonDistance2(const double* x) {
  return x[0] * x[0] - 2.0 * x[0] * std::cos(x[1]) + x[2] * x[2] + 1.0;
}

}  // namespace

PolarPropagator::PolarPropagator(const cr3bp::Engine& engine,
                                 double mu,
                                 double lu_km,
                                 const PropagatorOptions& options)
    : engine_(engine),
      mu_(mu),
      earth_guard_lu_(options.guard_radius_fraction * cr3bp::kEarthRadiusKm / lu_km),
      moon_guard_lu_(options.guard_radius_fraction * cr3bp::kMoonRadiusKm / lu_km),
      options_(options) {}

PolarPropagation PolarPropagator::Propagate(const FourierLaw& law,
                                            double tf,
                                            const PolarState& initial,
                                            bool with_sensitivity,
                                            cr3bp::Trajectory* samples) const {
  return Run(law, tf, initial, with_sensitivity, nullptr, samples);
}

PolarPropagation PolarPropagator::PropagateOnGrid(const FourierLaw& law,
                                                  double tf,
                                                  const PolarState& initial,
                                                  bool with_sensitivity,
                                                  const std::vector<double>& grid) const {
  if (grid.empty() || grid.back() != 1.0 || !(grid.front() > 0.0) ||
      !std::is_sorted(grid.begin(), grid.end(), std::less_equal<double>())) {
    throw std::invalid_argument("PolarPropagator::PropagateOnGrid: grid must increase to 1");
  }
  return Run(law, tf, initial, with_sensitivity, &grid, nullptr);
}

PolarPropagation PolarPropagator::Run(const FourierLaw& law,
                                      double tf,
                                      const PolarState& initial,
                                      bool with_sensitivity,
                                      const std::vector<double>* grid,
                                      cr3bp::Trajectory* samples) const {
  LawCache cache(law, with_sensitivity);
  const PolarSystem system{&law, tf, engine_, mu_, &cache};
  const int p = 1 + law.size();
  PolarPropagation out;
  out.final_state = initial;
  out.min_earth_distance = std::sqrt(EarthDistance2(initial.data()));
  out.min_moon_distance = std::sqrt(MoonDistance2(initial.data()));
  // Always-on thrust spends mass linearly, m(tf) = m0 - (tmax/c) tf. Past the burnout the
  // integration stepped through the singular tmax/m at m = 0 and reported the final time reached
  // (measured on 10 N: tf = 1.2 c/tmax ended at m = -0.2), so such a tf is refused before the
  // first step.
  if (initial[6] - engine_.MassFlow() * tf <= 0.0) {
    out.status = PropagationStatus::kPropellantExhausted;
    return out;
  }

  auto record_sample = [&](double s, const double* x) {
    if (samples == nullptr) return;
    Eigen::Matrix<double, 6, 1> polar = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(x);
    double delta, phi;
    law.Evaluate(std::numbers::pi * s, &delta, &phi);
    samples->samples.push_back({s * tf,
                                cr3bp::PolarToSynodic(polar, mu_),
                                x[6],
                                cr3bp::PolarThrustDirection(x[1], delta, phi)});
  };

  // Called after every accepted step from (s0, y0) to (s1, y1); returns false to stop.
  auto on_step = [&](double s0, const double* y0, double s1, const double* y1) {
    const double h = s1 - s0;
    if (!AllFinite(y1, with_sensitivity ? kN * (1 + p) : kN)) {
      out.status = PropagationStatus::kNonFinite;
      return false;
    }
    const double re2 = EarthDistance2(y1);
    const double rm2 = MoonDistance2(y1);
    out.min_moon_distance = std::min(out.min_moon_distance, std::sqrt(rm2));
    if (re2 < earth_guard_lu_ * earth_guard_lu_ || rm2 < moon_guard_lu_ * moon_guard_lu_) {
      out.status = PropagationStatus::kHitPrimary;
      return false;
    }
    // A perigee lies in the step where rE rE' + z z' turns from negative to non-negative; it is
    // located on the cubic Hermite interpolants of rE and z, accurate to the step's own order.
    const double radial0 = y0[0] * y0[3] + y0[2] * y0[5];
    const double radial1 = y1[0] * y1[3] + y1[2] * y1[5];
    out.min_earth_distance = std::min(out.min_earth_distance, std::sqrt(re2));
    if (radial0 < 0.0 && radial1 >= 0.0) {
      const Hermite rh{y0[0], y1[0], h * tf * y0[3], h * tf * y1[3]};
      const Hermite zh{y0[2], y1[2], h * tf * y0[5], h * tf * y1[5]};
      auto radial = [&](double u) { return rh.Value(u) * rh.Slope(u) + zh.Value(u) * zh.Slope(u); };
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        (radial(mid) < 0.0 ? lo : hi) = mid;
      }
      const double u = 0.5 * (lo + hi);
      Perigee perigee;
      perigee.t = (s0 + u * h) * tf;
      const double r_at = rh.Value(u);
      const double z_at = zh.Value(u);
      perigee.distance = std::hypot(r_at, z_at);
      if (with_sensitivity) {
        // Envelope theorem: at a minimum in time, d distance / dp = (rE drE/dp + z dz/dp) / D.
        perigee.gradient.resize(p);
        for (int k = 0; k < p; ++k) {
          const double* c0 = y0 + kN * (1 + k);
          const double* c1 = y1 + kN * (1 + k);
          const double extra0 = (k == 0) ? y0[3] : 0.0;
          const double extra1 = (k == 0) ? y1[3] : 0.0;
          const double extra_z0 = (k == 0) ? y0[5] : 0.0;
          const double extra_z1 = (k == 0) ? y1[5] : 0.0;
          const Hermite drh{c0[0], c1[0], h * (tf * c0[3] + extra0), h * (tf * c1[3] + extra1)};
          const Hermite dzh{c0[2], c1[2], h * (tf * c0[5] + extra_z0), h * (tf * c1[5] + extra_z1)};
          perigee.gradient[k] = (r_at * drh.Value(u) + z_at * dzh.Value(u)) / perigee.distance;
        }
      }
      out.min_earth_distance = std::min(out.min_earth_distance, perigee.distance);
      out.perigees.push_back(std::move(perigee));
    }
    record_sample(s1, y1);
    return true;
  };

  auto run = [&](auto& y) {
    using State = std::decay_t<decltype(y)>;
    record_sample(0.0, y.data());
    double s = 0.0;
    State previous = y;
    auto accept = [&](double s_before) {
      ++out.steps;
      out.grid.push_back(s);
      return on_step(s_before, previous.data(), s, y.data());
    };
    if (grid != nullptr) {
      odeint::runge_kutta_fehlberg78<State> stepper;
      out.grid.reserve(grid->size());
      for (const double s_next : *grid) {
        const double s_before = s;
        previous = y;
        stepper.do_step(system, y, s, s_next - s);
        s = s_next;
        if (!accept(s_before)) break;
      }
    } else {
      auto stepper = odeint::make_controlled(
          options_.abs_tolerance, options_.rel_tolerance, odeint::runge_kutta_fehlberg78<State>());
      double ds = options_.initial_step;
      constexpr double kEndSlack = 1e-14;
      while (s < 1.0) {
        if (out.steps >= options_.max_steps) {
          out.status = PropagationStatus::kTooManySteps;
          break;
        }
        const bool last = s + ds >= 1.0 - kEndSlack;
        if (last) ds = 1.0 - s;
        const double s_before = s;
        previous = y;
        if (stepper.try_step(system, y, s, ds) == odeint::fail) {
          ++out.rejected_steps;
          if (!(ds > 0.0) || out.rejected_steps > options_.max_steps) {
            out.status = PropagationStatus::kNonFinite;
            break;
          }
          continue;
        }
        if (last) s = 1.0;
        if (!accept(s_before)) break;
      }
    }
    out.t_end = s * tf;
    out.final_state = Eigen::Map<const PolarState>(y.data());
    if (with_sensitivity) {
      out.sensitivity = Eigen::Map<const Eigen::MatrixXd>(y.data() + kN, kN, p);
    }
  };

  if (with_sensitivity) {
    std::vector<double> y(kN * (1 + p), 0.0);
    std::copy(initial.data(), initial.data() + kN, y.begin());
    run(y);
  } else {
    std::array<double, kN> y;
    std::copy(initial.data(), initial.data() + kN, y.begin());
    run(y);
  }
  return out;
}

}  // namespace lt3b::approx
