#ifndef LT3B_CR3BP_STATE_H_
#define LT3B_CR3BP_STATE_H_

#include <Eigen/Core>
#include <numbers>

namespace lt3b::cr3bp {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// A synodic state is [x, y, z, vx, vy, vz] in the barycentric rotating frame (Earth at (-mu, 0,
// 0)). A polar state is the Earth-centred rotating polar (ECRF) state [rE, thE, z, rE', thE', z']
// of METHOD.md §3.1: rE the cylindrical radius from the Earth, thE its polar angle, unwrapped.

// Returns angle + 2 pi k for the integer k that brings it closest to reference, so that a polar
// angle computed with atan2 continues the unwrapped history that reference belongs to.
double UnwrapNear(double angle, double reference);

// theta_reference picks the branch of the polar angle (see UnwrapNear); 0 gives atan2's (-pi, pi].
Vector6 SynodicToPolar(const Vector6& synodic, double mu, double theta_reference = 0.0);
Vector6 PolarToSynodic(const Vector6& polar, double mu);
// d PolarToSynodic / d polar at polar (independent of mu).
Matrix6 PolarToSynodicJacobian(const Vector6& polar);

// Unit vectors of the ECRF at polar angle theta, expressed in synodic axes.
Vector3 RadialAxis(double theta);
Vector3 TransverseAxis(double theta);

// The thrust direction of eq. 28 in synodic axes: delta the in-plane angle from the transverse axis
// toward the radial one, phi the angle from +z.
Vector3 PolarThrustDirection(double theta, double delta, double phi);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_STATE_H_
