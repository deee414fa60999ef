#include "ephemeris/forces.h"

#include <cmath>

#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "ephemeris/bodies.h"
#include "ephemeris/frame.h"

namespace lt3b::ephemeris {

BodyTable::BodyTable(const Epoch& epoch,
                     const cr3bp::Units& units,
                     double span_tu,
                     const std::string& field)
    : epoch_(epoch), step_tu_(kTableStepS / units.tu_s) {
  if (!(span_tu >= 0.0) || !std::isfinite(span_tu)) {
    throw InputError(field + ": the ephemeris table needs a finite span >= 0, got " +
                     Format("%g", span_tu) + " TU");
  }
  const int margin = kTableStencil / 2;
  const int nodes = static_cast<int>(std::ceil(span_tu / step_tu_)) + 2 * margin + 1;
  first_tu_ = -margin * step_tu_;
  const Epoch first = epoch.Plus(first_tu_ * units.tu_s);
  const Epoch last = epoch.Plus((first_tu_ + (nodes - 1) * step_tu_) * units.tu_s);
  CheckInRange(first, field, "the ephemeris table's start, " + FormatEpoch(first, 3) + " TDB,");
  CheckInRange(last, field, "the ephemeris table's end, " + FormatEpoch(last, 3) + " TDB,");
  moon_.reserve(nodes);
  sun_.reserve(nodes);
  for (int k = 0; k < nodes; ++k) {
    const Epoch instant = epoch.Plus((first_tu_ + k * step_tu_) * units.tu_s);
    moon_.push_back(MoonState(instant).position_km / units.lu_km);
    sun_.push_back(SunState(instant).position_km / units.lu_km);
  }
}

bool BodyTable::At(double t, BodyStates* out) const {
  const double x = (t - first_tu_) / step_tu_;
  const int n = static_cast<int>(moon_.size());
  if (!(x >= 0.0) || !(x <= n - 1)) return false;
  // The stencil's first node: the interval [k, k + 1] holding x sits in its middle, shifted
  // inward at the table's ends.
  const int half = kTableStencil / 2;
  int first = static_cast<int>(std::floor(x)) - (half - 1);
  first = std::max(0, std::min(first, n - kTableStencil));
  const double u = x - first;
  // Lagrange weights and their rates in u: the product over i != j of (u - i) / (j - i),
  // differentiated as it is accumulated.
  double w[kTableStencil], dw[kTableStencil];
  for (int j = 0; j < kTableStencil; ++j) {
    double p = 1.0, dp = 0.0, denominator = 1.0;
    for (int i = 0; i < kTableStencil; ++i) {
      if (i == j) continue;
      dp = dp * (u - i) + p;
      p *= u - i;
      denominator *= j - i;
    }
    w[j] = p / denominator;
    dw[j] = dp / (denominator * step_tu_);
  }
  out->moon_r.setZero();
  out->moon_v.setZero();
  out->sun_r.setZero();
  out->sun_v.setZero();
  for (int j = 0; j < kTableStencil; ++j) {
    out->moon_r += w[j] * moon_[first + j];
    out->moon_v += dw[j] * moon_[first + j];
    out->sun_r += w[j] * sun_[first + j];
    out->sun_v += dw[j] * sun_[first + j];
  }
  return true;
}

ForceModel::ForceModel(const Epoch& epoch,
                       double mu,
                       const cr3bp::Units& units,
                       double span_tu,
                       const std::string& field)
    : mu_(mu),
      units_(units),
      sun_gm_(kSunGmKm3s2 * units.tu_s * units.tu_s / (units.lu_km * units.lu_km * units.lu_km)),
      axes0_(EarthMoonFrameAt(epoch).axes),
      table_(std::make_shared<const BodyTable>(epoch, units, span_tu, field)) {}

cr3bp::Vector6 ForceModel::CircularMoon(double t) const {
  cr3bp::Vector6 moon;
  moon.head<3>() = axes0_ * cr3bp::Vector3(std::cos(t), std::sin(t), 0.0);
  moon.tail<3>() = axes0_ * cr3bp::Vector3(-std::sin(t), std::cos(t), 0.0);
  return moon;
}

bool ForceModel::BodiesAt(double t, double eps, Bodies* out) const {
  BodyStates real;
  if (!table_->At(t, &real)) return false;
  const cr3bp::Vector6 circle = CircularMoon(t);
  out->moon_r_per_eps = real.moon_r - circle.head<3>();
  out->moon_v_per_eps = real.moon_v - circle.tail<3>();
  out->states.moon_r = circle.head<3>() + eps * out->moon_r_per_eps;
  out->states.moon_v = circle.tail<3>() + eps * out->moon_v_per_eps;
  out->states.sun_r = real.sun_r;
  out->states.sun_v = real.sun_v;
  out->earth_gm = 1.0 - mu_;
  out->moon_gm = mu_;
  out->sun_gm_per_eps = sun_gm_;
  out->sun_gm = eps * sun_gm_;
  return true;
}

Eigen::Matrix3d PointMassK(const cr3bp::Vector3& d) {
  const double s = d.squaredNorm();
  const double inv3 = 1.0 / (s * std::sqrt(s));
  return inv3 * (Eigen::Matrix3d::Identity() - (3.0 / s) * d * d.transpose());
}

Eigen::Matrix3d PointMassKDerivative(const cr3bp::Vector3& d, const cr3bp::Vector3& l) {
  const double s = d.squaredNorm();
  const double inv5 = 1.0 / (s * s * std::sqrt(s));
  const double dl = d.dot(l);
  return -3.0 * inv5 *
         (l * d.transpose() + d * l.transpose() + dl * Eigen::Matrix3d::Identity() -
          (5.0 * dl / s) * d * d.transpose());
}

namespace {

cr3bp::Vector3 Pull(const cr3bp::Vector3& d) { return d / std::pow(d.squaredNorm(), 1.5); }

}  // namespace

cr3bp::Vector3 Gravity(const cr3bp::Vector3& r, const Bodies& bodies) {
  const BodyStates& b = bodies.states;
  return -bodies.earth_gm * Pull(r) - bodies.moon_gm * (Pull(r - b.moon_r) + Pull(b.moon_r)) -
         bodies.sun_gm * (Pull(r - b.sun_r) + Pull(b.sun_r));
}

Eigen::Matrix3d GravityGradient(const cr3bp::Vector3& r, const Bodies& bodies) {
  const BodyStates& b = bodies.states;
  return -bodies.earth_gm * PointMassK(r) - bodies.moon_gm * PointMassK(r - b.moon_r) -
         bodies.sun_gm * PointMassK(r - b.sun_r);
}

}  // namespace lt3b::ephemeris
