#include "ephemeris/min_time_system.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace lt3b::ephemeris {
namespace {

using Vector3 = cr3bp::Vector3;
using Matrix3 = Eigen::Matrix3d;
constexpr int kN = indirect::kStateCostateSize;

// The pieces of A and of the derivatives that every function below needs, at one (t, y).
struct Local {
  Bodies bodies;
  Vector3 r, v, lr, lv, alpha;
  double m = 1.0, lm = 0.0, lv_norm = 0.0, a = 0.0;
  Matrix3 gradient;  // G
};

Local At(const cr3bp::Engine& engine, const Bodies& bodies, const double* y) {
  Local l;
  l.bodies = bodies;
  l.r = Eigen::Map<const Vector3>(y);
  l.v = Eigen::Map<const Vector3>(y + 3);
  l.m = y[6];
  l.lr = Eigen::Map<const Vector3>(y + indirect::kLr);
  l.lv = Eigen::Map<const Vector3>(y + indirect::kLv);
  l.lm = y[indirect::kLm];
  l.lv_norm = l.lv.norm();
  l.alpha = -l.lv / l.lv_norm;
  l.a = engine.tmax / l.m;
  l.gradient = GravityGradient(l.r, bodies);
  return l;
}

void Set3(double* out, const Vector3& value) {
  out[0] = value[0];
  out[1] = value[1];
  out[2] = value[2];
}

// The flow with the thrust scaled by the throttle u (1: the minimum-time system).
void FlowOf(const cr3bp::Engine& engine, const Local& l, double u, double* dy) {
  Set3(dy, l.v);
  Set3(dy + 3, Gravity(l.r, l.bodies) + u * l.a * l.alpha);
  dy[6] = -u * engine.MassFlow();
  Set3(dy + indirect::kLr, -l.gradient * l.lv);
  Set3(dy + indirect::kLv, -l.lr);
  dy[indirect::kLm] = -u * engine.tmax * l.lv_norm / (l.m * l.m);
}

// df/du at fixed y: the thrust's terms of FlowOf over u.
StateCostate ThrottleColumn(const cr3bp::Engine& engine, const Local& l) {
  StateCostate out = StateCostate::Zero();
  out.segment<3>(3) = l.a * l.alpha;
  out[6] = -engine.MassFlow();
  out[indirect::kLm] = -engine.tmax * l.lv_norm / (l.m * l.m);
  return out;
}

// T = d(G lv)/dr, summed over the three bodies.
Matrix3 ThirdDerivative(const Local& l) {
  const BodyStates& b = l.bodies.states;
  return -l.bodies.earth_gm * PointMassKDerivative(l.r, l.lv) -
         l.bodies.moon_gm * PointMassKDerivative(l.r - b.moon_r, l.lv) -
         l.bodies.sun_gm * PointMassKDerivative(l.r - b.sun_r, l.lv);
}

// A x for one column x of Phi (or psi), A in the blocks of the header with the thrust's terms
// scaled by u, plus df/du (du/dy . x) for a throttle that depends on y (du_dy null: it does not).
void ApplyA(const Local& l,
            const Matrix3& third,
            double u,
            const StateCostate& throttle_column,
            const StateCostate* du_dy,
            const double* x,
            double* out) {
  const Eigen::Map<const Vector3> xr(x), xv(x + 3), xlr(x + indirect::kLr), xlv(x + indirect::kLv);
  const double xm = x[6];
  const Vector3 lv_perp = xlv - l.alpha * l.alpha.dot(xlv);
  const double ua = u * l.a;
  Set3(out, xv);
  Set3(out + 3, l.gradient * xr - (ua / l.m) * l.alpha * xm - (ua / l.lv_norm) * lv_perp);
  out[6] = 0.0;
  Set3(out + indirect::kLr, -third * xr - l.gradient * xlv);
  Set3(out + indirect::kLv, -xlr);
  out[indirect::kLm] = 2.0 * ua * l.lv_norm / (l.m * l.m) * xm + (ua / l.m) * l.alpha.dot(xlv);
  if (du_dy != nullptr) {
    const double du = du_dy->dot(Eigen::Map<const StateCostate>(x));
    Eigen::Map<StateCostate>(out) += du * throttle_column;
  }
}

// df/deps: the Moon's place moves by moon_r_per_eps, the Sun's GM by sun_gm_per_eps.
void EpsColumn(const Local& l, double* out) {
  const BodyStates& b = l.bodies.states;
  const Vector3 dm = l.r - b.moon_r;
  const Vector3 ds = l.r - b.sun_r;
  const Vector3 drm = l.bodies.moon_r_per_eps;
  const double k = l.bodies.moon_gm;
  // dg/dr_M = k (K(d_M) - K(r_M)); dg/dk_S = -(d_S / |d_S|^3 + r_S / |r_S|^3).
  const Vector3 dv = k * (PointMassK(dm) - PointMassK(b.moon_r)) * drm -
                     l.bodies.sun_gm_per_eps * (ds / std::pow(ds.squaredNorm(), 1.5) +
                                                b.sun_r / std::pow(b.sun_r.squaredNorm(), 1.5));
  // lr' = -G lv with G's Moon term -k K(d_M), d_M = r - r_M: d(lr')/dr_M = -k dK lv/dd; the
  // Sun's term: d(lr')/dk_S = K(d_S) lv.
  const Vector3 dlr =
      -k * PointMassKDerivative(dm, l.lv) * drm + l.bodies.sun_gm_per_eps * PointMassK(ds) * l.lv;
  for (int i = 0; i < kN; ++i) out[i] = 0.0;
  Set3(out + 3, dv);
  Set3(out + indirect::kLr, dlr);
}

}  // namespace

Bodies EphemerisMinTimeSystem::BodiesOrNan(double t, bool* ok) const {
  Bodies bodies;
  *ok = model_.BodiesAt(t, eps_, &bodies);
  if (!*ok) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    bodies.states.moon_r.setConstant(nan);
    bodies.states.sun_r.setConstant(nan);
    bodies.earth_gm = nan;
  }
  return bodies;
}

bool EphemerisMinTimeSystem::Derivative(double t, const double* y, double* dy) const {
  return DerivativeAt(t, y, 1.0, dy);
}

StateCostate EphemerisMinTimeSystem::Derivative(double t, const StateCostate& y) const {
  StateCostate dy;
  Derivative(t, y.data(), dy.data());
  return dy;
}

bool EphemerisMinTimeSystem::StmDerivative(double t, const double* y, double* dy) const {
  return StmDerivativeAt(t, y, 1.0, nullptr, dy);
}

Matrix14 EphemerisMinTimeSystem::Jacobian(double t, const StateCostate& y) const {
  return JacobianAt(t, y, 1.0, nullptr);
}

bool EphemerisMinTimeSystem::DerivativeAt(double t, const double* y, double u, double* dy) const {
  bool ok;
  const Bodies bodies = BodiesOrNan(t, &ok);
  FlowOf(engine_, At(engine_, bodies, y), u, dy);
  return ok;
}

bool EphemerisMinTimeSystem::StmDerivativeAt(
    double t, const double* y, double u, const StateCostate* du_dy, double* dy) const {
  bool ok;
  const Bodies bodies = BodiesOrNan(t, &ok);
  const Local l = At(engine_, bodies, y);
  FlowOf(engine_, l, u, dy);
  const Matrix3 third = ThirdDerivative(l);
  const StateCostate throttle_column = ThrottleColumn(engine_, l);
  for (int column = 0; column <= kN; ++column) {
    ApplyA(l, third, u, throttle_column, du_dy, y + kN * (1 + column), dy + kN * (1 + column));
  }
  double eps_column[kN];
  EpsColumn(l, eps_column);
  for (int i = 0; i < kN; ++i) dy[kN * (1 + kN) + i] += eps_column[i];
  return ok;
}

Matrix14 EphemerisMinTimeSystem::JacobianAt(double t,
                                            const StateCostate& y,
                                            double u,
                                            const StateCostate* du_dy) const {
  bool ok;
  const Local l = At(engine_, BodiesOrNan(t, &ok), y.data());
  const Matrix3 third = ThirdDerivative(l);
  const StateCostate throttle_column = ThrottleColumn(engine_, l);
  Matrix14 a;
  const Matrix14 identity = Matrix14::Identity();
  for (int column = 0; column < kN; ++column) {
    ApplyA(l, third, u, throttle_column, du_dy, identity.col(column).data(), a.col(column).data());
  }
  return a;
}

StateCostate EphemerisMinTimeSystem::ThrottleDerivative(double t, const StateCostate& y) const {
  bool ok;
  return ThrottleColumn(engine_, At(engine_, BodiesOrNan(t, &ok), y.data()));
}

double EphemerisMinTimeSystem::GravityWork(double t, const StateCostate& y) const {
  bool ok;
  const Local l = At(engine_, BodiesOrNan(t, &ok), y.data());
  return l.lr.dot(l.v) + l.lv.dot(Gravity(l.r, l.bodies));
}

StateCostate EphemerisMinTimeSystem::EpsDerivative(double t, const StateCostate& y) const {
  bool ok;
  const Local l = At(engine_, BodiesOrNan(t, &ok), y.data());
  StateCostate out;
  EpsColumn(l, out.data());
  return out;
}

double EphemerisMinTimeSystem::Hamiltonian(double t, const StateCostate& y) const {
  bool ok;
  const Local l = At(engine_, BodiesOrNan(t, &ok), y.data());
  return lambda0_ + GravityWork(t, y) - engine_.tmax * l.lv_norm / l.m - l.lm * engine_.MassFlow();
}

double EphemerisMinTimeSystem::HamiltonianTimeRate(double t, const StateCostate& y) const {
  bool ok;
  const Local l = At(engine_, BodiesOrNan(t, &ok), y.data());
  const BodyStates& b = l.bodies.states;
  const Vector3 dg_dt =
      l.bodies.moon_gm * (PointMassK(l.r - b.moon_r) - PointMassK(b.moon_r)) * b.moon_v +
      l.bodies.sun_gm * (PointMassK(l.r - b.sun_r) - PointMassK(b.sun_r)) * b.sun_v;
  return l.lv.dot(dg_dt);
}

namespace {

using Array14 = std::array<double, kN>;
using ArrayStm = std::array<double, kEpsStmSize>;

struct CostateRhs {
  const EphemerisMinTimeSystem* system;
  void operator()(const Array14& y, Array14& dy, double t) const {
    system->Derivative(t, y.data(), dy.data());
  }
};

struct StmRhs {
  const EphemerisMinTimeSystem* system;
  void operator()(const ArrayStm& y, ArrayStm& dy, double t) const {
    system->StmDerivative(t, y.data(), dy.data());
  }
};

void CopyInfo(const auto& result, indirect::PropagationInfo* info) {
  info->status = result.status;
  info->t_end = result.t_end;
  info->steps = result.steps;
  info->rejected_steps = result.rejected_steps;
}

}  // namespace

EphemerisPropagator::EphemerisPropagator(const EphemerisMinTimeSystem& system,
                                         const cr3bp::IntegratorOptions& options,
                                         double lu_km)
    : system_(system),
      options_(options),
      model_{cr3bp::Frame::kEarthCentred, system.model().mu(), lu_km, system.engine().MassFlow()} {}

indirect::Propagation EphemerisPropagator::Propagate(const StateCostate& y0,
                                                     double t0,
                                                     double t1,
                                                     cr3bp::Trajectory* samples,
                                                     std::span<const double> stop_times) const {
  Array14 y;
  Eigen::Map<StateCostate>(y.data()) = y0;
  cr3bp::Watch<Array14> watch;
  const auto add = [samples](double t, const Array14& yt) {
    const Eigen::Map<const Vector3> lv(yt.data() + indirect::kLv);
    samples->samples.push_back(
        {t, Eigen::Map<const cr3bp::Vector6>(yt.data()), yt[6], -lv.normalized()});
  };
  if (samples != nullptr && stop_times.empty()) watch.observer = add;
  if (samples != nullptr && !stop_times.empty()) {
    watch.stop_times = stop_times;
    watch.at_stop = [&](int index, const Array14& yt) { add(stop_times[index], yt); };
  }
  const auto result = cr3bp::Propagate(CostateRhs{&system_}, model_, y, t0, t1, options_, watch);
  indirect::Propagation out;
  CopyInfo(result, &out);
  out.final_state = Eigen::Map<const StateCostate>(result.y.data());
  return out;
}

EpsPropagation EphemerisPropagator::PropagateWithStm(const StateCostate& y0,
                                                     double t0,
                                                     double t1) const {
  ArrayStm y{};
  Eigen::Map<StateCostate>(y.data()) = y0;
  Eigen::Map<Matrix14>(y.data() + kN) = Matrix14::Identity();
  // Under the same error control as the state-costate, as indirect::MinTimePropagator's STM.
  const auto result = cr3bp::Propagate(StmRhs{&system_}, model_, y, t0, t1, options_);
  EpsPropagation out;
  CopyInfo(result, &out);
  out.final_state = Eigen::Map<const StateCostate>(result.y.data());
  out.stm = Eigen::Map<const Matrix14>(result.y.data() + kN);
  out.d_eps = Eigen::Map<const StateCostate>(result.y.data() + kN * (1 + kN));
  return out;
}

Eigen::Matrix3d CircularImage::Rotation(double t) const {
  Matrix3 rz;
  rz << std::cos(t), -std::sin(t), 0.0, std::sin(t), std::cos(t), 0.0, 0.0, 0.0, 1.0;
  return axes0_ * rz;
}

cr3bp::Vector6 CircularImage::StateToInertial(const cr3bp::Vector6& synodic, double t) const {
  return StateRate(synodic, t, 0);
}

cr3bp::Vector6 CircularImage::StateRate(const cr3bp::Vector6& synodic, double t, int order) const {
  const Vector3 ez = Vector3::UnitZ();
  Vector3 q = synodic.head<3>() + Vector3(mu_, 0.0, 0.0);
  Vector3 w = synodic.tail<3>() + ez.cross(q);
  for (int k = 0; k < order; ++k) {
    q = ez.cross(q);
    w = ez.cross(w);
  }
  const Matrix3 rotation = Rotation(t);
  cr3bp::Vector6 out;
  out.head<3>() = rotation * q;
  out.tail<3>() = rotation * w;
  return out;
}

StateCostate CircularImage::ToInertial(const StateCostate& synodic, double t) const {
  const Matrix3 rotation = Rotation(t);
  const Vector3 ez = Vector3::UnitZ();
  StateCostate out = synodic;
  out.head<6>() = StateToInertial(synodic.head<6>(), t);
  const Vector3 lr = synodic.segment<3>(indirect::kLr);
  const Vector3 lv = synodic.segment<3>(indirect::kLv);
  out.segment<3>(indirect::kLr) = rotation * (lr + ez.cross(lv));
  out.segment<3>(indirect::kLv) = rotation * lv;
  return out;
}

}  // namespace lt3b::ephemeris
