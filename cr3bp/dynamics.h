#ifndef LT3B_CR3BP_DYNAMICS_H_
#define LT3B_CR3BP_DYNAMICS_H_

// Equations of motion of the thrusting CR3BP in both frames, templated on the scalar so that Ceres
// Jets can differentiate them. State layouts (7 numbers, mass fraction last):
//   synodic: [x, y, z, vx, vy, vz, m]        (eq. 8)
//   polar:   [rE, thE, z, rE', thE', z', m]  (eq. 28)

#include <cmath>

#include "cr3bp/state.h"
#include "cr3bp/units.h"

namespace lt3b::cr3bp {

inline constexpr int kStateSize = 7;

// g(r) of eq. 8: gravity of both primaries plus the centrifugal term, synodic axes.
template <typename T>
void EffectiveGravity(const T* r, double mu, T* g) {
  using std::sqrt;
  const T dx1 = r[0] + mu;
  const T dx2 = r[0] - (1.0 - mu);
  const T rho2 = r[1] * r[1] + r[2] * r[2];
  const T r1 = sqrt(dx1 * dx1 + rho2);
  const T r2 = sqrt(dx2 * dx2 + rho2);
  const T k1 = (1.0 - mu) / (r1 * r1 * r1);
  const T k2 = mu / (r2 * r2 * r2);
  g[0] = r[0] - k1 * dx1 - k2 * dx2;
  g[1] = r[1] - (k1 + k2) * r[1];
  g[2] = -(k1 + k2) * r[2];
}

// G = dg/dr of EffectiveGravity (symmetric, row-major 3x3), in closed form so that the
// costate equation lr' = -G lv stays a first-derivative expression that Jets can differentiate.
template <typename T>
void EffectiveGravityGradient(const T* r, double mu, T* gradient) {
  using std::sqrt;
  const T d1[3] = {r[0] + mu, r[1], r[2]};
  const T d2[3] = {r[0] - (1.0 - mu), r[1], r[2]};
  const T s1 = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2];
  const T s2 = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2];
  const T inv3_1 = 1.0 / (s1 * sqrt(s1));
  const T inv3_2 = 1.0 / (s2 * sqrt(s2));
  // d/dr of -k d / |d|^3 is -k (I / |d|^3 - 3 d d^T / |d|^5).
  const T k1 = (1.0 - mu) * inv3_1;
  const T k2 = mu * inv3_2;
  const T q1 = 3.0 * k1 / s1;
  const T q2 = 3.0 * k2 / s2;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      T value = q1 * d1[i] * d1[j] + q2 * d2[i] * d2[j];
      if (i == j) value -= k1 + k2;
      if (i == j && i < 2) value += 1.0;  // centrifugal term (x, y)
      gradient[3 * i + j] = value;
    }
  }
}

// Eq. 8 with throttle u and unit thrust direction alpha (synodic axes).
template <typename T>
void SynodicDerivative(
    const T* x, const T* alpha, const T& u, const Engine& engine, double mu, T* dx) {
  T g[3];
  EffectiveGravity(x, mu, g);
  const T accel = u * engine.tmax / x[6];
  dx[0] = x[3];
  dx[1] = x[4];
  dx[2] = x[5];
  dx[3] = g[0] + 2.0 * x[4] + accel * alpha[0];
  dx[4] = g[1] - 2.0 * x[3] + accel * alpha[1];
  dx[5] = g[2] + accel * alpha[2];
  dx[6] = -u * engine.MassFlow();
}

// sin and cos of the thrust angles of eq. 28, for a caller that evaluates its law once per time
// and reuses it across right-hand sides at that time.
template <typename T>
struct ThrustAngleTrig {
  T sin_delta, cos_delta, sin_phi, cos_phi;
};

// Eq. 28: delta the in-plane thrust angle from the transverse direction toward the radial one, phi
// the angle from +z (METHOD.md §3.1), given by their sin and cos.
template <typename T>
void PolarDerivative(const T* x,
                     const ThrustAngleTrig<T>& trig,
                     const T& u,
                     const Engine& engine,
                     double mu,
                     T* dx) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T& r = x[0];
  const T& th = x[1];
  const T& z = x[2];
  const T& rdot = x[3];
  const T& thdot = x[4];
  const T cth = cos(th);
  const T sth = sin(th);
  const T re2 = r * r + z * z;
  const T rm2 = re2 - 2.0 * r * cth + 1.0;
  const T re3 = re2 * sqrt(re2);
  const T rm3 = rm2 * sqrt(rm2);
  const T accel = u * engine.tmax / x[6];
  const T w = 1.0 + thdot;
  dx[0] = rdot;
  dx[1] = thdot;
  dx[2] = x[5];
  dx[3] = r * w * w - mu * cth - (1.0 - mu) * r / re3 - mu * (r - cth) / rm3 +
          accel * trig.sin_delta * trig.sin_phi;
  dx[4] =
      (-2.0 * rdot * w + mu * sth * (1.0 - 1.0 / rm3) + accel * trig.cos_delta * trig.sin_phi) / r;
  dx[5] = (-(1.0 - mu) / re3 - mu / rm3) * z + accel * trig.cos_phi;
  dx[6] = -u * engine.MassFlow();
}

// Eq. 28 with the thrust angles themselves.
template <typename T>
void PolarDerivative(
    const T* x, const T& delta, const T& phi, const T& u, const Engine& engine, double mu, T* dx) {
  using std::cos;
  using std::sin;
  PolarDerivative(
      x, ThrustAngleTrig<T>{sin(delta), cos(delta), sin(phi), cos(phi)}, u, engine, mu, dx);
}

// The Jacobi constant C = 2 Omega - v^2 with Omega = (x^2 + y^2)/2 + (1-mu)/r1 + mu/r2; conserved
// on ballistic arcs.
double JacobiConstant(const Vector6& synodic, double mu);

// Distances of a synodic position from the Earth and from the Moon.
double EarthDistance(const Vector3& r, double mu);
double MoonDistance(const Vector3& r, double mu);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_DYNAMICS_H_
