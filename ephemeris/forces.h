#ifndef LT3B_EPHEMERIS_FORCES_H_
#define LT3B_EPHEMERIS_FORCES_H_

// The forces of the ephemeris model: point masses of the Earth, the Moon and the Sun on a
// spacecraft in the Earth-centred inertial frame (GCRS axes, which EME2000 matches to 23 mas), in
// the case's normalised units (ephemeris/README.md, "The dynamics"):
//   r in LU = the case's lu_km, t in TU = the case's tu_s after the epoch, so that the Earth's
//   and the Moon's GM are 1 - mu and mu (G (M_E + M_M) = LU^3 / TU^2 defines the CR3BP's units)
//   and the Sun's is kSunGmKm3s2 / (lu_km^3 / tu_s^2).
//
//   a(r, t) = -(1 - mu) r / |r|^3 + sum over b = Moon, Sun of -k_b (d_b / |d_b|^3 + r_b / |r_b|^3),
//   d_b = r - r_b: each body's pull on the spacecraft minus its pull on the Earth (the indirect
//   term: the frame's origin is the accelerated Earth).
//
// The homotopy eps in [0, 1] moves the Moon and scales the Sun:
//   r_M(t; eps) = (1 - eps) r_c(t) + eps r_M,eph(t),   k_S(eps) = eps k_S,
// with r_c(t) = C0 [cos t, sin t, 0] the CR3BP's Moon (a circle of 1 LU at 1 rad/TU, in the real
// Earth-Moon plane at the epoch, from the real Moon's direction there: C0 the frame of
// EarthMoonFrameAt(epoch)). At eps = 0 the model is the CR3BP seen from the Earth (the Earth's
// own acceleration toward the circling Moon is the indirect term), at eps = 1 the ephemeris.
//
// The Moon's and the Sun's positions come from a table (BodyTable): eraMoon98 costs 2.4 us and
// eraEpv00 26 us a call (measured, g++ -O2, on the shared machine), against ~1 us for the whole
// state-costate-STM right-hand side, which RKF78 evaluates 13 times a step.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "cr3bp/state.h"
#include "cr3bp/units.h"
#include "ephemeris/epoch.h"

namespace lt3b::ephemeris {

// The Sun's GM (IAU 2015 Resolution B3's nominal value), km^3/s^2.
inline constexpr double kSunGmKm3s2 = 1.3271244e11;

// The table's node spacing, s, and its interpolation: the 8 nodes about the interval (degree 7).
// Lagrange's truncation there, h^8 |r^(8)| / 8! times the node polynomial (<= 2.3e3), is ~1e-11
// km for the Moon; what is measured against ERFA (tests/ephemeris_dynamics_test.cc) is ERFA's
// own scatter, 2.9e-7 km for eraMoon98 at any spacing from 900 to 7200 s, and 7e-6 km for the
// Sun at 1.5e8 km: six and four orders below the theories' stated accuracies.
inline constexpr double kTableStepS = 3600.0;
inline constexpr int kTableStencil = 8;

// Geocentric positions and velocities of the Moon and the Sun, LU and LU/TU.
struct BodyStates {
  cr3bp::Vector3 moon_r = cr3bp::Vector3::Zero();
  cr3bp::Vector3 moon_v = cr3bp::Vector3::Zero();
  cr3bp::Vector3 sun_r = cr3bp::Vector3::Zero();
  cr3bp::Vector3 sun_v = cr3bp::Vector3::Zero();
};

// eraMoon98's and eraEpv00's positions (ephemeris/bodies.h) at nodes kTableStepS apart over
// [0, span_tu] TU after the epoch and a stencil's width beyond both ends, interpolated by the
// Lagrange polynomial of the 8 nodes about t; the velocity is that polynomial's rate, so that it
// is the interpolated position's (eraMoon98's own velocity is a series of its own, 3 mm/s off).
class BodyTable {
 public:
  // Throws InputError naming field when the table's span leaves the ephemeris's validity.
  BodyTable(const Epoch& epoch,
            const cr3bp::Units& units,
            double span_tu,
            const std::string& field = "epoch");

  // False outside [first, last] of the table.
  bool At(double t, BodyStates* out) const;

  const Epoch& epoch() const { return epoch_; }
  double first_tu() const { return first_tu_; }
  double last_tu() const { return first_tu_ + (moon_.size() - 1) * step_tu_; }

 private:
  Epoch epoch_;
  double step_tu_;
  double first_tu_;
  std::vector<cr3bp::Vector3> moon_, sun_;  // LU
};

// The bodies and their pulls at one instant for one eps, and how they move with eps.
struct Bodies {
  BodyStates states;      // the Moon at eps (the blend above), the real Sun
  double earth_gm = 0.0;  // 1 - mu
  double moon_gm = 0.0;   // mu
  double sun_gm = 0.0;    // eps k_S
  cr3bp::Vector3 moon_r_per_eps = cr3bp::Vector3::Zero();  // r_M,eph - r_c
  cr3bp::Vector3 moon_v_per_eps = cr3bp::Vector3::Zero();
  double sun_gm_per_eps = 0.0;  // k_S
};

// The model of the header comment for one case and epoch.
class ForceModel {
 public:
  // The table spans [0, span_tu] TU after the epoch (InputError naming field outside validity).
  ForceModel(const Epoch& epoch,
             double mu,
             const cr3bp::Units& units,
             double span_tu,
             const std::string& field = "epoch");

  // False outside the table's span.
  bool BodiesAt(double t, double eps, Bodies* out) const;
  // The CR3BP's circling Moon r_c(t) and its velocity, LU and LU/TU.
  cr3bp::Vector6 CircularMoon(double t) const;

  double mu() const { return mu_; }
  double sun_gm() const { return sun_gm_; }
  const Eigen::Matrix3d& axes0() const { return axes0_; }
  const cr3bp::Units& units() const { return units_; }
  const Epoch& epoch() const { return table_->epoch(); }
  const BodyTable& table() const { return *table_; }

 private:
  double mu_;
  cr3bp::Units units_;
  double sun_gm_;
  Eigen::Matrix3d axes0_;
  std::shared_ptr<const BodyTable> table_;  // shared by copies: models are copied into systems
};

// K(d) = I / |d|^3 - 3 d d^T / |d|^5, so that d/dr of -k d / |d|^3 is -k K(d).
Eigen::Matrix3d PointMassK(const cr3bp::Vector3& d);

// d(K(d) l)/dd contracted: the 3x3 matrix
//   -3 / |d|^5 [l d^T + d l^T + (d.l) I - 5 (d.l) d d^T / |d|^2],
// so that for G = -k K(d) the third derivative contracted with l, d(G l)/dr, is -k times it.
Eigen::Matrix3d PointMassKDerivative(const cr3bp::Vector3& d, const cr3bp::Vector3& l);

// The gravity a(r) of the header comment and its gradient G = da/dr (symmetric).
cr3bp::Vector3 Gravity(const cr3bp::Vector3& r, const Bodies& bodies);
Eigen::Matrix3d GravityGradient(const cr3bp::Vector3& r, const Bodies& bodies);

}  // namespace lt3b::ephemeris

#endif  // LT3B_EPHEMERIS_FORCES_H_
