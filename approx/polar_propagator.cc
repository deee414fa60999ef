#include "approx/polar_propagator.h"

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <bit>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>

#include "cr3bp/dynamics.h"
#include "cr3bp/events.h"
#include "cr3bp/integrator.h"

namespace lt3b::approx {

cr3bp::IntegratorOptions PolarIntegratorOptions(double tolerance) {
  cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(tolerance);
  o.initial_step = 1e-5;
  return o;
}

namespace {

constexpr int kN = cr3bp::kStateSize;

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
// system stays cheap to copy for odeint and one propagation never sees another's law. Both are
// flattened: GCC's unit-growth limit left the Jets' Eigen loops out of line once this unit also
// instantiated the integration core (measured: the sensitivity propagation 1.22x slower).
struct PolarSystem {
  const FourierLaw* law;
  double tf;
  cr3bp::Engine engine;
  double mu;
  LawCache* cache;

  [[gnu::flatten]] void operator()(const std::array<double, kN>& x,
                                   std::array<double, kN>& dxds,
                                   double s) const {
    cr3bp::PolarDerivative(x.data(), cache->At(s).trig, 1.0, engine, mu, dxds.data());
    for (double& v : dxds) v *= tf;
  }

  [[gnu::flatten]] void operator()(const std::vector<double>& y,
                                   std::vector<double>& dyds,
                                   double s) const {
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

double EarthDistance2(const double* x) { return x[0] * x[0] + x[2] * x[2]; }

// In Earth-centred coordinates the Moon sits at (1, 0, 0).
double MoonDistance2(const double* x) {
  return x[0] * x[0] - 2.0 * x[0] * std::cos(x[1]) + x[2] * x[2] + 1.0;
}

}  // namespace

PolarPropagator::PolarPropagator(const cr3bp::Engine& engine,
                                 double mu,
                                 double lu_km,
                                 const cr3bp::IntegratorOptions& options)
    : engine_(engine), mu_(mu), lu_km_(lu_km), options_(options) {}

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
  // In s the mass falls at (tmax/c) tf per unit.
  const cr3bp::Model model{cr3bp::Frame::kEarthPolar, mu_, lu_km_, engine_.MassFlow() * tf};
  // The perigee on the interpolant (see Perigee), watched at the step ends only: a step spans a
  // small part of a revolution, so it never holds a perigee and the apogee beside it.
  std::vector<cr3bp::Event> events = {cr3bp::PolarEarthApsisEvent(
      cr3bp::Apsis::kPeriapsis, std::numeric_limits<double>::infinity())};
  events[0].scan_parts = 1;

  auto record_sample = [&](double s, const double* x) {
    Eigen::Matrix<double, 6, 1> polar = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(x);
    double delta, phi;
    law.Evaluate(std::numbers::pi * s, &delta, &phi);
    samples->samples.push_back({s * tf,
                                cr3bp::PolarToSynodic(polar, mu_),
                                x[6],
                                cr3bp::PolarThrustDirection(x[1], delta, phi)});
  };

  auto run = [&](const auto& y0) {
    using Y = std::decay_t<decltype(y0)>;
    cr3bp::Watch<Y> watch;
    watch.events = events;
    watch.event_components = kN;
    if (grid != nullptr) watch.grid = *grid;
    watch.observer = [&](double s, const Y& y) {
      if (s != 0.0) out.grid.push_back(s);
      out.min_earth_distance =
          std::min(out.min_earth_distance, std::sqrt(EarthDistance2(y.data())));
      out.min_moon_distance = std::min(out.min_moon_distance, std::sqrt(MoonDistance2(y.data())));
      if (samples != nullptr) record_sample(s, y.data());
    };
    const auto result = cr3bp::Propagate(system, model, y0, 0.0, 1.0, options_, watch);
    out.status = result.status;
    out.steps = result.steps;
    out.rejected_steps = result.rejected_steps;
    out.t_end = result.t_end * tf;
    out.final_state = Eigen::Map<const PolarState>(result.y.data());
    if (with_sensitivity) {
      out.sensitivity = Eigen::Map<const Eigen::MatrixXd>(result.y.data() + kN, kN, p);
    }
    for (const cr3bp::EventHit<Y>& hit : result.events) {
      const double* y = hit.y.data();
      Perigee perigee;
      perigee.t = hit.t * tf;
      perigee.distance = std::hypot(y[0], y[2]);
      if (with_sensitivity) {
        // Envelope theorem: at a minimum in time, d distance / dp = (rE drE/dp + z dz/dp) / D.
        perigee.gradient.resize(p);
        for (int k = 0; k < p; ++k) {
          const double* column = y + kN * (1 + k);
          perigee.gradient[k] = (y[0] * column[0] + y[2] * column[2]) / perigee.distance;
        }
      }
      out.min_earth_distance = std::min(out.min_earth_distance, perigee.distance);
      out.perigees.push_back(std::move(perigee));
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

namespace {

// The perigee of rho on the cubic Hermite interpolant over one step (u in [0, 1]) from rho and
// h drho/dtau at its ends, given drho/dtau < 0 at the start and >= 0 at the end: the root of the
// interpolant's derivative between them, by bisection (it is negative at 0, non-negative at 1).
// Returns {u, rho(u)}.
std::pair<double, double> HermiteMinimum(double p0, double m0, double p1, double m1) {
  const double a = 6.0 * p0 + 3.0 * m0 - 6.0 * p1 + 3.0 * m1;
  const double b = -6.0 * p0 - 4.0 * m0 + 6.0 * p1 - 2.0 * m1;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double u = 0.5 * (lo + hi);
    ((a * u + b) * u + m0 < 0.0 ? lo : hi) = u;
  }
  const double u = 0.5 * (lo + hi);
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double rho = (2.0 * u3 - 3.0 * u2 + 1.0) * p0 + (u3 - 2.0 * u2 + u) * m0 +
                     (-2.0 * u3 + 3.0 * u2) * p1 + (u3 - u2) * m1;
  return {u, rho};
}

// The law's four trigonometric values tabulated at kPointsPerOrder times its highest order
// equal intervals of s (one point beyond each end), read by four-point Lagrange interpolation: the
// regularised steps' times are integrated, not t + c dt, so the law cache cannot serve them, and
// the law is most of a plain right-hand side. A harmonic of order n has n pi / (32 n) radians per
// interval, so the interpolation error is ~(pi / 32)^4 / 40 ~ 2e-6 of its amplitude (the swarm's
// J moves by less: approx/README.md, "The swarm's propagation").
class TabulatedTrig {
 public:
  static constexpr int kPointsPerOrder = 32;

  explicit TabulatedTrig(const FourierLaw& law)
      : n_(kPointsPerOrder * std::max({1, law.delta.order(), law.phi.order()})),
        table_(static_cast<std::size_t>(4 * (n_ + 3))) {
    for (int k = -1; k <= n_ + 1; ++k) {
      double delta, phi;
      law.Evaluate(std::numbers::pi * k / n_, &delta, &phi);
      double* v = table_.data() + 4 * (k + 1);
      v[0] = std::sin(delta);
      v[1] = std::cos(delta);
      v[2] = std::sin(phi);
      v[3] = std::cos(phi);
    }
  }

  cr3bp::ThrustAngleTrig<double> At(double s) const {
    const double x = s * n_;
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, n_ - 1);
    const double u = x - i;
    const double w0 = -u * (u - 1.0) * (u - 2.0) / 6.0;
    const double w1 = (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0;
    const double w2 = -(u + 1.0) * u * (u - 2.0) / 2.0;
    const double w3 = (u + 1.0) * u * (u - 1.0) / 6.0;
    const double* v = table_.data() + 4 * i;  // the points i - 1 .. i + 2
    double out[4];
    for (int j = 0; j < 4; ++j) out[j] = w0 * v[j] + w1 * v[4 + j] + w2 * v[8 + j] + w3 * v[12 + j];
    return {out[0], out[1], out[2], out[3]};
  }

 private:
  int n_;
  std::vector<double> table_;
};

}  // namespace

PolarPropagation PolarPropagator::PropagateRegularized(const FourierLaw& law,
                                                       double tf,
                                                       const PolarState& initial,
                                                       int steps_per_revolution) const {
  PolarPropagation out;
  out.final_state = initial;
  out.min_earth_distance = std::sqrt(EarthDistance2(initial.data()));
  out.min_moon_distance = std::sqrt(MoonDistance2(initial.data()));
  if (steps_per_revolution < 1 || !(tf > 0.0) || !std::isfinite(tf)) {
    out.status = PropagationStatus::kInvalidOptions;
    return out;
  }
  if (initial[6] - engine_.MassFlow() * tf <= 0.0) {
    out.status = PropagationStatus::kPropellantExhausted;
    return out;
  }
  const cr3bp::Model model{cr3bp::Frame::kEarthPolar, mu_, lu_km_, 0.0};
  const double earth_guard = model.EarthGuardLu(options_);
  const double moon_guard = model.MoonGuardLu(options_);
  const double sqrt_gm_earth = std::sqrt(1.0 - mu_);
  const double sqrt_gm_moon = std::sqrt(mu_);
  const double h = 2.0 * std::numbers::pi / steps_per_revolution;

  // The state and s = t / tf, integrated in tau (see the header), or in t for the last step.
  using Y = std::array<double, kN + 1>;
  const TabulatedTrig trig(law);
  bool in_tau = true;
  auto system = [&](const Y& y, Y& dy, double /*independent variable*/) {
    cr3bp::PolarDerivative(y.data(), trig.At(y[kN]), 1.0, engine_, mu_, dy.data());
    double dt = 1.0;
    if (in_tau) {
      const double earth = std::sqrt(EarthDistance2(y.data()));
      const double moon = std::sqrt(MoonDistance2(y.data()));
      dt = 1.0 /
           (sqrt_gm_earth / (earth * std::sqrt(earth)) + sqrt_gm_moon / (moon * std::sqrt(moon)));
      for (int i = 0; i < kN; ++i) dy[i] *= dt;
    }
    dy[kN] = dt / tf;
  };
  boost::numeric::odeint::runge_kutta_fehlberg78<Y> stepper;

  Y y;
  std::copy(initial.data(), initial.data() + kN, y.begin());
  y[kN] = 0.0;
  Y dy, next;
  // rho and drho/dtau at the last step's end, for the perigee test.
  double last_rho = 0.0;
  double last_rate = 0.0;
  double last_s = 0.0;
  auto finish = [&](PropagationStatus status) {
    out.status = status;
    out.t_end = y[kN] * tf;
    out.final_state = Eigen::Map<const PolarState>(y.data());
    return out;
  };
  while (true) {
    in_tau = true;
    system(y, dy, 0.0);
    const double rho = std::sqrt(EarthDistance2(y.data()));
    const double rho_rate = (y[0] * dy[0] + y[2] * dy[2]) / rho;
    if (out.steps > 0 && last_rate < 0.0 && rho_rate >= 0.0) {
      const auto [u, distance] = HermiteMinimum(last_rho, h * last_rate, rho, h * rho_rate);
      out.perigees.push_back({(last_s + u * (y[kN] - last_s)) * tf, distance, {}});
      out.min_earth_distance = std::min(out.min_earth_distance, distance);
    }
    last_rho = rho;
    last_rate = rho_rate;
    last_s = y[kN];
    stepper.do_step(system, y, dy, 0.0, next, h);
    if (next[kN] >= 1.0) {
      // The rest, less than this step's, in t itself so that it ends on tf.
      in_tau = false;
      const double dt = (1.0 - y[kN]) * tf;
      stepper.do_step(system, y, 0.0, next, dt);
      next[kN] = 1.0;
    }
    y = next;
    ++out.steps;
    if (!std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); })) {
      return finish(PropagationStatus::kNonFinite);
    }
    const double earth = std::sqrt(EarthDistance2(y.data()));
    const double moon = std::sqrt(MoonDistance2(y.data()));
    out.min_earth_distance = std::min(out.min_earth_distance, earth);
    out.min_moon_distance = std::min(out.min_moon_distance, moon);
    if (earth < earth_guard || moon < moon_guard) return finish(PropagationStatus::kHitPrimary);
    if (y[kN] == 1.0) return finish(PropagationStatus::kReachedEnd);
    if (out.steps >= options_.max_steps) return finish(PropagationStatus::kTooManySteps);
  }
}

}  // namespace lt3b::approx
