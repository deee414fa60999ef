#include "cr3bp/halo.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cr3bp/dynamics.h"
#include "cr3bp/events.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/lagrange.h"

namespace lt3b::cr3bp {
namespace {

// The corrector starts from a perpendicular crossing: y, vx, vz of the start must be zero to this
// (the case files and Richardson's guess hold exact zeros; this admits a state written in decimal).
constexpr double kCrossingSlack = 1e-12;

// Az / gamma of RichardsonAmplitudeRange (halo.h says why these ends).
constexpr double kMinAzOverGamma = 0.02;
constexpr double kMaxAzOverGamma = 0.4;

Model SynodicModel(double mu, double lu_km) { return Model{Frame::kSynodic, mu, lu_km, 0.0}; }

void CheckMu(double mu) {
  if (!(mu > 0.0 && mu <= 0.5)) {
    throw std::invalid_argument(Format("halo: mu must be in (0, 0.5], got %.17g", mu));
  }
}

}  // namespace

Vector6 BallisticDerivative(const Vector6& x, double mu) {
  double g[3];
  EffectiveGravity(x.data(), mu, g);
  Vector6 f;
  f << x[3], x[4], x[5], g[0] + 2.0 * x[4], g[1] - 2.0 * x[3], g[2];
  return f;
}

Matrix6 BallisticJacobian(const Vector6& x, double mu) {
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> gradient;
  EffectiveGravityGradient(x.data(), mu, gradient.data());
  Matrix6 a = Matrix6::Zero();
  a.block<3, 3>(0, 3).setIdentity();
  a.block<3, 3>(3, 0) = gradient;
  a(3, 4) = 2.0;
  a(4, 3) = -2.0;
  return a;
}

void BallisticSystem::operator()(const BallisticState& y, BallisticState& dy, double) const {
  double g[3];
  EffectiveGravity(y.data(), mu, g);
  dy = {y[3], y[4], y[5], g[0] + 2.0 * y[4], g[1] - 2.0 * y[3], g[2]};
}

void BallisticStmSystem::operator()(const BallisticStmState& y,
                                    BallisticStmState& dy,
                                    double) const {
  double g[3];
  EffectiveGravity(y.data(), mu, g);
  dy[0] = y[3];
  dy[1] = y[4];
  dy[2] = y[5];
  dy[3] = g[0] + 2.0 * y[4];
  dy[4] = g[1] - 2.0 * y[3];
  dy[5] = g[2];
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> gradient;
  EffectiveGravityGradient(y.data(), mu, gradient.data());
  // A's block structure: the top rows of Phi' are Phi's bottom rows, the bottom ones
  // G Phi_top + W Phi_bottom, W the Coriolis block; a full 6x6 product would spend half its
  // multiplications on zeros.
  const Eigen::Map<const Matrix6> phi(y.data() + 6);
  Eigen::Map<Matrix6> dphi(dy.data() + 6);
  dphi.topRows<3>() = phi.bottomRows<3>();
  dphi.bottomRows<3>().noalias() = gradient * phi.topRows<3>();
  dphi.row(3) += 2.0 * phi.row(4);
  dphi.row(4) -= 2.0 * phi.row(3);
}

std::string_view ToString(HaloHold hold) { return hold == HaloHold::kZ0 ? "z0" : "x0"; }

HaloHold ParseHaloHold(std::string_view text, const std::string& field) {
  if (text == "z0") return HaloHold::kZ0;
  if (text == "x0") return HaloHold::kX0;
  throw InputError(field + " must be z0 or x0, got '" + std::string(text) + "'");
}

double LagrangeX(double mu, LagrangePoint point) {
  return point == LagrangePoint::kL1 ? LagrangeL1(mu) : LagrangeL2(mu);
}

double LagrangeGamma(double mu, LagrangePoint point) {
  return std::abs(LagrangeX(mu, point) - (1.0 - mu));
}

AmplitudeRange RichardsonAmplitudeRange(double mu, LagrangePoint point) {
  const double gamma = LagrangeGamma(mu, point);
  return {kMinAzOverGamma * gamma, kMaxAzOverGamma * gamma};
}

RichardsonCoefficients ComputeRichardsonCoefficients(double mu, LagrangePoint point) {
  CheckMu(mu);
  RichardsonCoefficients r;
  const double g = LagrangeGamma(mu, point);
  r.gamma = g;
  // c_n: the coefficients of the Legendre expansion of the potential about the point, in units of
  // gamma. The Moon lies at +gamma (L1) or -gamma (L2) on the x axis, the Earth at -(1 -+ gamma);
  // a body at signed distance d contributes (sign d)^n m / |d|^(n+1) gamma^(n+1) / gamma^3.
  const double s = point == LagrangePoint::kL1 ? 1.0 : -1.0;
  auto c = [&](int n) {
    const double sign_n = (n % 2 == 0) ? 1.0 : -1.0;  // (-1)^n
    const double moon = std::pow(s, n) * mu;
    const double earth = sign_n * (1.0 - mu) * std::pow(g / (1.0 - s * g), n + 1);
    return (moon + earth) / (g * g * g);
  };
  r.c2 = c(2);
  r.c3 = c(3);
  r.c4 = c(4);
  const double c2 = r.c2, c3 = r.c3, c4 = r.c4;
  // The linearised in-plane motion x'' - 2 y' - (1 + 2 c2) x = 0, y'' + 2 x' + (c2 - 1) y = 0 has
  // the oscillating root lambda^4 + (c2 - 2) lambda^2 - (c2 - 1)(1 + 2 c2) = 0; x = -Ax cos,
  // y = k Ax sin in the first equation gives k.
  const double b = c2 - 2.0;
  const double q = (c2 - 1.0) * (1.0 + 2.0 * c2);
  const double lambda2 = 0.5 * (-b + std::sqrt(b * b + 4.0 * q));
  const double l = std::sqrt(lambda2);
  const double k = (lambda2 + 1.0 + 2.0 * c2) / (2.0 * l);
  r.lambda = l;
  r.k = k;
  r.delta = lambda2 - c2;
  const double k2 = k * k;
  const double d1 = 3.0 * lambda2 / k * (k * (6.0 * lambda2 - 1.0) - 2.0 * l);
  const double d2 = 8.0 * lambda2 / k * (k * (11.0 * lambda2 - 1.0) - 2.0 * l);
  // Second order (Richardson 1980, eqs. for the a2j, b2j, d21).
  r.a21 = 3.0 * c3 * (k2 - 2.0) / (4.0 * (1.0 + 2.0 * c2));
  r.a22 = 3.0 * c3 / (4.0 * (1.0 + 2.0 * c2));
  r.a23 = -3.0 * c3 * l / (4.0 * k * d1) * (3.0 * k2 * k * l - 6.0 * k * (k - l) + 4.0);
  r.a24 = -3.0 * c3 * l / (4.0 * k * d1) * (2.0 + 3.0 * k * l);
  r.b21 = -3.0 * c3 * l / (2.0 * d1) * (3.0 * k * l - 4.0);
  r.b22 = 3.0 * c3 * l / d1;
  r.d21 = -c3 / (2.0 * lambda2);
  // Third order.
  const double p = 9.0 * lambda2 + 1.0 - c2;
  const double pp = 9.0 * lambda2 + 1.0 + 2.0 * c2;
  r.a31 = -9.0 * l / (4.0 * d2) * (4.0 * c3 * (k * r.a23 - r.b21) + k * c4 * (4.0 + k2)) +
          p / (2.0 * d2) * (3.0 * c3 * (2.0 * r.a23 - k * r.b21) + c4 * (2.0 + 3.0 * k2));
  r.a32 = -1.0 / d2 *
          (9.0 * l / 4.0 * (4.0 * c3 * (k * r.a24 - r.b22) + k * c4) +
           1.5 * p * (c3 * (k * r.b22 + r.d21 - 2.0 * r.a24) - c4));
  r.b31 = 3.0 / (8.0 * d2) *
          (8.0 * l * (3.0 * c3 * (k * r.b21 - 2.0 * r.a23) - c4 * (2.0 + 3.0 * k2)) +
           pp * (4.0 * c3 * (k * r.a23 - r.b21) + k * c4 * (4.0 + k2)));
  r.b32 = 1.0 / d2 *
          (9.0 * l * (c3 * (k * r.b22 + r.d21 - 2.0 * r.a24) - c4) +
           3.0 / 8.0 * pp * (4.0 * c3 * (k * r.a24 - r.b22) + k * c4));
  r.d31 = 3.0 / (64.0 * lambda2) * (4.0 * c3 * r.a24 + c4);
  r.d32 = 3.0 / (64.0 * lambda2) * (4.0 * c3 * (r.a23 - r.d21) + c4 * (4.0 + k2));
  // Frequency corrections and the amplitude constraint (the Lindstedt-Poincare conditions that
  // remove the secular terms at third order).
  const double sd = 2.0 * l * (l * (1.0 + k2) - 2.0 * k);
  r.s1 = (1.5 * c3 * (2.0 * r.a21 * (k2 - 2.0) - r.a23 * (k2 + 2.0) - 2.0 * k * r.b21) -
          3.0 / 8.0 * c4 * (3.0 * k2 * k2 - 8.0 * k2 + 8.0)) /
         sd;
  r.s2 =
      (1.5 * c3 * (2.0 * r.a22 * (k2 - 2.0) + r.a24 * (k2 + 2.0) + 2.0 * k * r.b22 + 5.0 * r.d21) +
       3.0 / 8.0 * c4 * (12.0 - k2)) /
      sd;
  r.l1 = -1.5 * c3 * (2.0 * r.a21 + r.a23 + 5.0 * r.d21) - 3.0 / 8.0 * c4 * (12.0 - k2) +
         2.0 * lambda2 * r.s1;
  r.l2 = 1.5 * c3 * (r.a24 - 2.0 * r.a22) + 9.0 / 8.0 * c4 + 2.0 * lambda2 * r.s2;
  return r;
}

namespace {

struct RichardsonPoint {
  RichardsonHalo halo;
  Vector6 state = Vector6::Zero();
};

RichardsonPoint Richardson(double mu, LagrangePoint point, HaloBranch branch, double az, double t) {
  CheckMu(mu);
  const AmplitudeRange range = RichardsonAmplitudeRange(mu, point);
  if (!(az >= range.lo && az <= range.hi)) {
    throw std::invalid_argument(
        Format("halo: az must be in [%.6g, %.6g] LU for %s (Az / gamma in [%g, %g]), got %.6g",
               range.lo,
               range.hi,
               std::string(ToString(point)).c_str(),
               kMinAzOverGamma,
               kMaxAzOverGamma,
               az));
  }
  const RichardsonCoefficients r = ComputeRichardsonCoefficients(mu, point);
  const double g = r.gamma;
  const double Az = az / g;
  const double Ax2 = -(r.delta + r.l2 * Az * Az) / r.l1;
  const double Ax = std::sqrt(std::max(Ax2, 0.0));
  const double omega = 1.0 + r.s1 * Ax * Ax + r.s2 * Az * Az;
  const double rate = r.lambda * omega;  // d tau1 / dt
  const double z2 = r.d21 * Ax * Az;
  const double z3 = r.d32 * Az * Ax * Ax - r.d31 * Az * Az * Az;
  // Richardson's delta_m = 2 - m, m = 1 (class I) or 3 (class II), multiplies z. The second-order
  // term -2 d21 Ax Az adds to |z| at tau1 = 0 where c3 > 0 (L1) and at tau1 = pi where c3 < 0
  // (L2): delta_m is chosen so that the larger excursion has the branch's sign.
  const double z_at_0 = Az - 2.0 * z2 + z3;
  const double z_at_pi = -Az - 2.0 * z2 - z3;
  const double sign = branch == HaloBranch::kNorthern ? 1.0 : -1.0;
  const double dm = std::abs(z_at_0) >= std::abs(z_at_pi) ? sign : -sign;
  const double tau = rate * t;
  const double c1 = std::cos(tau), c2t = std::cos(2 * tau), c3t = std::cos(3 * tau);
  const double s1 = std::sin(tau), s2t = std::sin(2 * tau), s3t = std::sin(3 * tau);
  const double x2 = r.a23 * Ax * Ax - r.a24 * Az * Az;
  const double x3 = r.a31 * Ax * Ax * Ax - r.a32 * Ax * Az * Az;
  const double y2 = r.b21 * Ax * Ax - r.b22 * Az * Az;
  const double y3 = r.b31 * Ax * Ax * Ax - r.b32 * Ax * Az * Az;
  const double x = r.a21 * Ax * Ax + r.a22 * Az * Az - Ax * c1 + x2 * c2t + x3 * c3t;
  const double y = r.k * Ax * s1 + y2 * s2t + y3 * s3t;
  const double z = dm * (Az * c1 + z2 * (c2t - 3.0) + z3 * c3t);
  const double vx = rate * (Ax * s1 - 2.0 * x2 * s2t - 3.0 * x3 * s3t);
  const double vy = rate * (r.k * Ax * c1 + 2.0 * y2 * c2t + 3.0 * y3 * c3t);
  const double vz = rate * dm * (-Az * s1 - 2.0 * z2 * s2t - 3.0 * z3 * s3t);
  // Richardson's axes are the synodic ones, centred on the point and scaled by gamma.
  RichardsonPoint out;
  out.state << LagrangeX(mu, point) + g * x, g * y, g * z, g * vx, g * vy, g * vz;
  out.halo.az = az;
  out.halo.ax = g * Ax;
  out.halo.period = 2.0 * std::numbers::pi / rate;
  return out;
}

}  // namespace

RichardsonHalo RichardsonGuess(double mu, LagrangePoint point, HaloBranch branch, double az) {
  RichardsonPoint p = Richardson(mu, point, branch, az, 0.0);
  p.halo.initial = p.state;
  // Exact zeros where the symmetry puts them (sin 0 is 0, but say it).
  p.halo.initial[1] = p.halo.initial[3] = p.halo.initial[5] = 0.0;
  return p.halo;
}

Vector6 RichardsonState(double mu, LagrangePoint point, HaloBranch branch, double az, double t) {
  return Richardson(mu, point, branch, az, t).state;
}

bool HaloCorrectorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "HaloCorrectorOptions::" + message;
    return false;
  };
  if (hold != HaloHold::kZ0 && hold != HaloHold::kX0) {
    return fail(Format("hold must be z0 or x0, got %d", static_cast<int>(hold)));
  }
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    return fail(Format("tolerance must be finite and > 0, got %g", tolerance));
  }
  if (max_iterations < 0)
    return fail(Format("max_iterations must be >= 0, got %d", max_iterations));
  if (!integrator.IsValid(error)) return false;
  if (!(lu_km > 0.0) || !std::isfinite(lu_km)) {
    return fail(Format("lu_km must be finite and > 0, got %g", lu_km));
  }
  if (!(max_half_period > 0.0) || !std::isfinite(max_half_period)) {
    return fail(Format("max_half_period must be finite and > 0, got %g", max_half_period));
  }
  return true;
}

std::string_view ToString(HaloStatus status) {
  switch (status) {
    case HaloStatus::kNotRun:
      return "not run";
    case HaloStatus::kConverged:
      return "converged";
    case HaloStatus::kNotConverged:
      return "did not converge";
    case HaloStatus::kNoCrossing:
      return "no half-period crossing";
    case HaloStatus::kSingular:
      return "singular correction";
    case HaloStatus::kNotAPerpendicularCrossing:
      return "the start is not a perpendicular y = 0 crossing";
    case HaloStatus::kInvalidOptions:
      return "invalid options";
  }
  return "unknown";
}

std::string HaloSummary::BriefReport() const {
  std::string text = std::string(ToString(status));
  if (status == HaloStatus::kConverged || status == HaloStatus::kNotConverged) {
    text += Format(" after %d iteration%s", iterations, iterations == 1 ? "" : "s");
  }
  if (!residuals.empty()) {
    text += ": |(vx, vz)| at the half period";
    for (std::size_t i = 0; i < residuals.size(); ++i) {
      text += Format("%s%.2e", i == 0 ? " " : " -> ", residuals[i]);
    }
  }
  if (!message.empty() && status != HaloStatus::kConverged) text += " (" + message + ")";
  return text;
}

std::optional<HalfPeriodCrossing> NextCrossing(const Vector6& start,
                                               double mu,
                                               double max_t,
                                               const IntegratorOptions& integrator,
                                               double lu_km,
                                               std::string* error) {
  BallisticStmState y0{};
  std::copy(start.data(), start.data() + 6, y0.begin());
  Eigen::Map<Matrix6>(y0.data() + 6).setIdentity();
  // The start lies on y = 0 and the core does not report a root at the start: the first root is
  // the next crossing, whichever way it goes.
  const std::vector<Event> events = {
      PlaneCrossingEvent(1, 0.0, EventDirection::kBoth, EventAction::kStop, 1e-14)};
  Watch<BallisticStmState> watch;
  watch.events = events;
  watch.event_components = 6;
  const auto run =
      Propagate(BallisticStmSystem{mu}, SynodicModel(mu, lu_km), y0, 0.0, max_t, integrator, watch);
  if (run.status != PropagationStatus::kStoppedByEvent) {
    if (error != nullptr) {
      *error = run.ok() ? Format("no y = 0 crossing within %g TU", max_t) : run.Message();
    }
    return std::nullopt;
  }
  HalfPeriodCrossing out;
  out.t = run.t_end;
  out.state = Eigen::Map<const Vector6>(run.y.data());
  out.stm = Eigen::Map<const Matrix6>(run.y.data() + 6);
  return out;
}

HaloOrbit::HaloOrbit(double mu,
                     const Vector6& initial,
                     double period,
                     const HaloCorrectorOptions& options)
    : mu_(mu), initial_(initial), period_(period), options_(options) {}

double HaloOrbit::jacobi() const { return JacobiConstant(initial_, mu_); }

bool HaloOrbit::Characterize(std::string* error) {
  BallisticStmState y0{};
  std::copy(initial_.data(), initial_.data() + 6, y0.begin());
  Eigen::Map<Matrix6>(y0.data() + 6).setIdentity();
  // The extremes of z fall where vz = 0.
  Event vz_zero;
  vz_zero.name = "vz = 0";
  vz_zero.value = [](double, const double* y) { return y[5]; };
  vz_zero.rate = [](double, const double*, const double* f) { return f[5]; };
  const std::vector<Event> events = {vz_zero};
  Watch<BallisticStmState> watch;
  watch.events = events;
  watch.event_components = 6;
  const auto run = Propagate(BallisticStmSystem{mu_},
                             SynodicModel(mu_, options_.lu_km),
                             y0,
                             0.0,
                             period_,
                             options_.integrator,
                             watch);
  if (!run.ok()) {
    if (error != nullptr) *error = "one period with the STM: " + run.Message();
    return false;
  }
  monodromy_ = Eigen::Map<const Matrix6>(run.y.data() + 6);
  return_error_ = Eigen::Map<const Vector6>(run.y.data()) - initial_;
  max_abs_z_ = std::abs(initial_[2]);
  for (const auto& hit : run.events) max_abs_z_ = std::max(max_abs_z_, std::abs(hit.y[2]));
  const Eigen::EigenSolver<Matrix6> eigen(monodromy_, /*computeEigenvectors=*/false);
  double largest = 0.0;
  for (int i = 0; i < 6; ++i) largest = std::max(largest, std::abs(eigen.eigenvalues()[i]));
  stability_index_ = 0.5 * (largest + 1.0 / largest);
  return true;
}

std::optional<Vector6> HaloOrbit::StateAt(double tau, std::string* error) const {
  if (!(period_ > 0.0) || !std::isfinite(tau)) {
    if (error != nullptr) *error = Format("StateAt(%g) on an orbit of period %g", tau, period_);
    return std::nullopt;
  }
  double phase = std::fmod(tau, period_);
  if (phase < 0.0) phase += period_;
  // X_h(phase) = X_h(phase - T): whichever of the two is nearer the corrected start.
  const double t1 = phase <= 0.5 * period_ ? phase : phase - period_;
  BallisticState y0;
  std::copy(initial_.data(), initial_.data() + 6, y0.begin());
  const auto run = Propagate(
      BallisticSystem{mu_}, SynodicModel(mu_, options_.lu_km), y0, 0.0, t1, options_.integrator);
  if (!run.ok()) {
    if (error != nullptr) *error = Format("X_h(%g): ", tau) + run.Message();
    return std::nullopt;
  }
  return Vector6(Eigen::Map<const Vector6>(run.y.data()));
}

HaloCorrection CorrectHalo(const Vector6& guess, double mu, const HaloCorrectorOptions& options) {
  HaloCorrection out;
  HaloSummary& summary = out.summary;
  summary.message.clear();
  auto finish = [&](HaloStatus status, std::string message) {
    summary.status = status;
    summary.message = std::move(message);
    return out;
  };
  std::string error;
  if (!options.IsValid(&error)) return finish(HaloStatus::kInvalidOptions, error);
  if (!(mu > 0.0 && mu <= 0.5)) {
    return finish(HaloStatus::kInvalidOptions, Format("mu must be in (0, 0.5], got %g", mu));
  }
  if (!guess.allFinite() || std::abs(guess[1]) > kCrossingSlack ||
      std::abs(guess[3]) > kCrossingSlack || std::abs(guess[5]) > kCrossingSlack) {
    return finish(HaloStatus::kNotAPerpendicularCrossing,
                  Format("y, vx, vz = %.3g, %.3g, %.3g (each must be 0 within %g)",
                         guess[1],
                         guess[3],
                         guess[5],
                         kCrossingSlack));
  }
  Vector6 x0 = guess;
  x0[1] = x0[3] = x0[5] = 0.0;
  // The free coordinates: x0 (or z0) and vy0.
  const int free_position = options.hold == HaloHold::kZ0 ? 0 : 2;
  for (int iteration = 0;; ++iteration) {
    const std::optional<HalfPeriodCrossing> crossing =
        NextCrossing(x0, mu, options.max_half_period, options.integrator, options.lu_km, &error);
    if (!crossing) return finish(HaloStatus::kNoCrossing, error);
    const Vector6& xf = crossing->state;
    const Eigen::Vector2d residual(xf[3], xf[5]);
    summary.residuals.push_back(residual.norm());
    summary.iterations = iteration;
    if (residual.norm() <= options.tolerance) {
      out.orbit = HaloOrbit(mu, x0, 2.0 * crossing->t, options);
      if (!out.orbit.Characterize(&error)) return finish(HaloStatus::kNoCrossing, error);
      return finish(HaloStatus::kConverged, "");
    }
    if (iteration >= options.max_iterations) {
      return finish(HaloStatus::kNotConverged,
                    Format("|(vx, vz)| = %.3g after %d iterations, tolerance %g",
                           residual.norm(),
                           iteration,
                           options.tolerance));
    }
    // The crossing time moves with the start: y(t_f + dt) = 0 gives
    // dt = -(Phi_y . dx0) / vy_f, and d(vx, vz) = (Phi_{vx,vz} - a_{x,z} Phi_y / vy_f) dx0.
    const Vector6 f = BallisticDerivative(xf, mu);
    const Matrix6& phi = crossing->stm;
    const int columns[2] = {free_position, 4};
    Eigen::Matrix2d d;
    for (int j = 0; j < 2; ++j) {
      const int c = columns[j];
      d(0, j) = phi(3, c) - f[3] * phi(1, c) / xf[4];
      d(1, j) = phi(5, c) - f[5] * phi(1, c) / xf[4];
    }
    const Eigen::FullPivLU<Eigen::Matrix2d> lu(d);
    if (!lu.isInvertible()) {
      return finish(HaloStatus::kSingular,
                    Format("the 2x2 correction matrix is singular at iteration %d", iteration));
    }
    const Eigen::Vector2d step = -lu.solve(residual);
    x0[free_position] += step[0];
    x0[4] += step[1];
    if (!x0.allFinite()) {
      return finish(HaloStatus::kNotConverged,
                    Format("non-finite start at iteration %d", iteration));
    }
  }
}

namespace {

// Richardson's guess for a named target, corrected with z0 held.
HaloCorrection CorrectNamedHalo(const HaloTarget& target,
                                double mu,
                                const HaloCorrectorOptions& options) {
  const RichardsonHalo guess =
      RichardsonGuess(mu, target.lagrange, target.branch, target.az_km / options.lu_km);
  HaloCorrectorOptions z0 = options;
  z0.hold = HaloHold::kZ0;
  return CorrectHalo(guess.initial, mu, z0);
}

}  // namespace

std::optional<Vector6> HaloTargetState(const HaloTarget& target,
                                       double mu,
                                       double lu_km,
                                       std::string* error) {
  HaloCorrectorOptions options;
  options.lu_km = lu_km;
  const HaloCorrection c = CorrectNamedHalo(target, mu, options);
  if (!c.summary.IsSolutionUsable()) {
    if (error != nullptr) *error = c.summary.BriefReport();
    return std::nullopt;
  }
  return c.orbit.StateAt(target.phase * c.orbit.period(), error);
}

CaseHalo CorrectCaseTarget(const Case& c, HaloCorrectorOptions options, double mu) {
  options.lu_km = c.units.lu_km;
  CaseHalo out;
  if (c.target_halo) {
    out.correction = CorrectNamedHalo(*c.target_halo, mu, options);
    out.target_tau = c.target_halo->phase * out.correction.orbit.period();
  } else {
    out.correction = CorrectHalo(c.target, mu, options);
  }
  return out;
}

std::string_view ToString(Arrival arrival) { return arrival == Arrival::kPoint ? "point" : "halo"; }

std::string ArrivalError(std::string_view text) {
  if (text == "point" || text == "halo") return "";
  return "must be point or halo, got '" + std::string(text) + "'";
}

Arrival ParseArrival(std::string_view text, const std::string& field) {
  if (const std::string error = ArrivalError(text); !error.empty()) {
    throw InputError(field + " " + error);
  }
  return text == "point" ? Arrival::kPoint : Arrival::kHalo;
}

std::optional<HaloArrival> ResolveArrival(const Case& c,
                                          Arrival arrival,
                                          const std::string& field) {
  if (arrival == Arrival::kPoint) return std::nullopt;
  const CaseHalo halo = CorrectCaseTarget(c, HaloCorrectorOptions{}, c.mu);
  if (halo.correction.summary.status == HaloStatus::kNotAPerpendicularCrossing) {
    throw InputError(field + " halo: case " + c.name +
                     ": boundary.target is not a perpendicular y = 0 crossing: " +
                     halo.correction.summary.message);
  }
  if (!halo.correction.summary.IsSolutionUsable()) {
    throw RunFailure(field + " halo: the case's target does not correct onto a halo: " +
                     halo.correction.summary.message);
  }
  return HaloArrival{halo.correction.orbit, halo.target_tau};
}

}  // namespace lt3b::cr3bp
