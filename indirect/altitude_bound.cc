#include "indirect/altitude_bound.h"

namespace lt3b::indirect {

double AltitudeBound::RadialSpeed(const StateCostate& y) const {
  const cr3bp::Vector3 d = FromEarth(y);
  return d.dot(y.segment<3>(3)) / d.norm();
}

StateCostate AltitudeBound::GapGradient(const StateCostate& y) const {
  StateCostate g = StateCostate::Zero();
  g.head<3>() = FromEarth(y).normalized();
  return g;
}

StateCostate AltitudeBound::RadialSpeedGradient(const StateCostate& y) const {
  const cr3bp::Vector3 d = FromEarth(y);
  const double n = d.norm();
  const cr3bp::Vector3 u = d / n;
  const cr3bp::Vector3 v = y.segment<3>(3);
  StateCostate g = StateCostate::Zero();
  // d(d.v / |d|)/dd = (v - u (u.v)) / |d|; d/dv = u.
  g.head<3>() = (v - u * u.dot(v)) / n;
  g.segment<3>(3) = u;
  return g;
}

StateCostate AltitudeBound::Apply(const StateCostate& y, double nu) const {
  StateCostate out = y;
  out.segment<3>(kLr) += Jump(y, nu);
  return out;
}

Matrix14 AltitudeBound::ApplyJacobian(double nu) const {
  Matrix14 j = Matrix14::Identity();
  j.block<3, 3>(kLr, 0).diagonal().setConstant(2.0 * nu);
  return j;
}

StateCostate AltitudeBound::ApplyNuDerivative(const StateCostate& y) const {
  StateCostate d = StateCostate::Zero();
  d.segment<3>(kLr) = 2.0 * FromEarth(y);
  return d;
}

}  // namespace lt3b::indirect
