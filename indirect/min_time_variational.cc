#include "indirect/min_time_variational.h"

#include <cmath>

namespace lt3b::indirect {

namespace {

constexpr int kN = kStateCostateSize;

// The non-trivial blocks of A at one y, shared by the STM right-hand side and the matrix.
struct Blocks {
  double g[9];       // G, row-major
  double t[9];       // T = d(G lv)/dr, row-major
  double alpha[3];   // -lv / |lv|
  double thrust_m;   // a/m = tmax/m^2: dv'/dm = -(a/m) alpha, dlm'/dlv = (a/m) alpha^T
  double thrust_lv;  // a/|lv| = tmax/(m |lv|): dv'/dlv = -(a/|lv|)(I - alpha alpha^T)
  double lm_m;       // 2 a |lv| / m^2 = d lm' / dm
};

Blocks ComputeBlocks(const MinTimeSystem& system, const double* y) {
  Blocks b;
  const double* lv = y + kLv;
  const double m = y[6];
  const double tmax = system.engine().tmax;
  const double lv_norm = std::sqrt(lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]);
  for (int i = 0; i < 3; ++i) b.alpha[i] = -lv[i] / lv_norm;
  EffectiveGravityGradient(y, system.mu(), b.g);
  EffectiveGravityThirdDerivative(y, lv, system.mu(), b.t);
  b.thrust_m = tmax / (m * m);
  b.thrust_lv = tmax / (m * lv_norm);
  b.lm_m = 2.0 * tmax * lv_norm / (m * m * m);
  return b;
}

// Row i of the 3x3 row-major matrix a times the 3-vector x.
inline double RowDot(const double* a, int i, const double* x) {
  return a[3 * i] * x[0] + a[3 * i + 1] * x[1] + a[3 * i + 2] * x[2];
}

}  // namespace

void EffectiveGravityThirdDerivative(const double* r, const double* lv, double mu, double* t) {
  for (int i = 0; i < 9; ++i) t[i] = 0.0;
  const double centres[2] = {-mu, 1.0 - mu};
  const double gm[2] = {1.0 - mu, mu};
  for (int p = 0; p < 2; ++p) {
    const double d[3] = {r[0] - centres[p], r[1], r[2]};
    const double s = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double q = 3.0 * gm[p] / (s * s * std::sqrt(s));
    const double dl = d[0] * lv[0] + d[1] * lv[1] + d[2] * lv[2];
    const double w = 5.0 * dl / s;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double value = lv[i] * d[j] + d[i] * lv[j] - w * d[i] * d[j];
        if (i == j) value += dl;
        t[3 * i + j] += q * value;
      }
    }
  }
}

void MinTimeStmDerivative(const MinTimeSystem& system, const double* y, double* dy) {
  // The state part through Derivative itself, so that it is the plain propagation's bit for bit;
  // recomputing G here costs two square roots against the ~700 multiply-adds below.
  system.Derivative(y, dy);
  const Blocks b = ComputeBlocks(system, y);
  const double* const alpha = b.alpha;
  for (int j = 0; j < kN; ++j) {
    const double* p = y + kN + kN * j;
    double* q = dy + kN + kN * j;
    const double* p_r = p;
    const double* p_v = p + 3;
    const double p_m = p[6];
    const double* p_lr = p + kLr;
    const double* p_lv = p + kLv;
    const double alpha_lv = alpha[0] * p_lv[0] + alpha[1] * p_lv[1] + alpha[2] * p_lv[2];
    q[0] = p_v[0];
    q[1] = p_v[1];
    q[2] = p_v[2];
    for (int i = 0; i < 3; ++i) {
      q[3 + i] = RowDot(b.g, i, p_r) - b.thrust_m * alpha[i] * p_m -
                 b.thrust_lv * (p_lv[i] - alpha[i] * alpha_lv);
    }
    q[3] += 2.0 * p_v[1];
    q[4] -= 2.0 * p_v[0];
    q[6] = 0.0;
    for (int i = 0; i < 3; ++i) q[kLr + i] = -(RowDot(b.t, i, p_r) + RowDot(b.g, i, p_lv));
    q[kLv] = -p_lr[0] + 2.0 * p_lv[1];
    q[kLv + 1] = -p_lr[1] - 2.0 * p_lv[0];
    q[kLv + 2] = -p_lr[2];
    q[kLm] = b.lm_m * p_m + b.thrust_m * alpha_lv;
  }
}

Matrix14 MinTimeJacobianClosedForm(const MinTimeSystem& system, const StateCostate& y) {
  const Blocks b = ComputeBlocks(system, y.data());
  Matrix14 a = Matrix14::Zero();
  for (int i = 0; i < 3; ++i) {
    a(i, 3 + i) = 1.0;
    a(kLv + i, kLr + i) = -1.0;
    a(3 + i, 6) = -b.thrust_m * b.alpha[i];
    a(kLm, kLv + i) = b.thrust_m * b.alpha[i];
    for (int j = 0; j < 3; ++j) {
      a(3 + i, j) = b.g[3 * i + j];
      a(3 + i, kLv + j) = -b.thrust_lv * ((i == j ? 1.0 : 0.0) - b.alpha[i] * b.alpha[j]);
      a(kLr + i, j) = -b.t[3 * i + j];
      a(kLr + i, kLv + j) = -b.g[3 * i + j];
    }
  }
  a(3, 4) = 2.0;
  a(4, 3) = -2.0;
  a(kLv, kLv + 1) = 2.0;
  a(kLv + 1, kLv) = -2.0;
  a(kLm, 6) = b.lm_m;
  return a;
}

}  // namespace lt3b::indirect
