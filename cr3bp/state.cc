#include "cr3bp/state.h"

#include <cmath>
#include <numbers>

namespace lt3b::cr3bp {

double UnwrapNear(double angle, double reference) {
  return angle + kTwoPi * std::round((reference - angle) / kTwoPi);
}

Vector6 SynodicToPolar(const Vector6& synodic, double mu, double theta_reference) {
  const double x = synodic[0] + mu;  // Earth-centred
  const double y = synodic[1];
  const double vx = synodic[3];
  const double vy = synodic[4];
  const double r = std::hypot(x, y);
  Vector6 polar;
  polar[0] = r;
  polar[1] = UnwrapNear(std::atan2(y, x), theta_reference);
  polar[2] = synodic[2];
  polar[3] = (vx * x + vy * y) / r;
  polar[4] = (vy * x - vx * y) / (r * r);
  polar[5] = synodic[5];
  return polar;
}

Vector6 PolarToSynodic(const Vector6& polar, double mu) {
  const double r = polar[0];
  const double c = std::cos(polar[1]);
  const double s = std::sin(polar[1]);
  const double rdot = polar[3];
  const double thdot = polar[4];
  Vector6 synodic;
  synodic << r * c - mu, r * s, polar[2], rdot * c - r * thdot * s, rdot * s + r * thdot * c,
      polar[5];
  return synodic;
}

Matrix6 PolarToSynodicJacobian(const Vector6& polar) {
  const double r = polar[0];
  const double c = std::cos(polar[1]);
  const double s = std::sin(polar[1]);
  const double rdot = polar[3];
  const double thdot = polar[4];
  Matrix6 j = Matrix6::Zero();
  j(0, 0) = c;
  j(0, 1) = -r * s;
  j(1, 0) = s;
  j(1, 1) = r * c;
  j(2, 2) = 1.0;
  j(3, 0) = -thdot * s;
  j(3, 1) = -rdot * s - r * thdot * c;
  j(3, 3) = c;
  j(3, 4) = -r * s;
  j(4, 0) = thdot * c;
  j(4, 1) = rdot * c - r * thdot * s;
  j(4, 3) = s;
  j(4, 4) = r * c;
  j(5, 5) = 1.0;
  return j;
}

Vector3 RadialAxis(double theta) { return {std::cos(theta), std::sin(theta), 0.0}; }

Vector3 TransverseAxis(double theta) { return {-std::sin(theta), std::cos(theta), 0.0}; }

Vector3 PolarThrustDirection(double theta, double delta, double phi) {
  const double in_plane = std::sin(phi);
  return in_plane * std::sin(delta) * RadialAxis(theta) +
         in_plane * std::cos(delta) * TransverseAxis(theta) + std::cos(phi) * Vector3::UnitZ();
}

}  // namespace lt3b::cr3bp
