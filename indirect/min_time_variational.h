#ifndef LT3B_INDIRECT_MIN_TIME_VARIATIONAL_H_
#define LT3B_INDIRECT_MIN_TIME_VARIATIONAL_H_

// The variational equations Phi' = A Phi of the minimum-time system, written on the block
// structure of A = d(dy/dt)/dy instead of as MinTimeSystem::Jacobian (14 Ceres Jets through
// Derivative) times a dense 14x14 Phi: most of A is zero, identity or the constant Coriolis
// matrix, so only four 3x3 blocks need products.
//
// With y = [r, v, m, lr, lv, lm], alpha = -lv/|lv|, a = tmax/m, G = dg/dr (symmetric,
// EffectiveGravityGradient) and W = dh/dv = [[0, 2, 0], [-2, 0, 0], [0, 0, 0]] (Coriolis; the
// costate equation lv' = -lr - W^T lv has -W^T = W), A is, in rows of y' and columns of the
// blocks r, v, m, lr, lv, lm of y,
//
//   r' : [ 0    I    0                0    0                           0 ]
//   v' : [ G    W    -(a/m) alpha     0    -(a/|lv|)(I - alpha alpha^T) 0 ]
//   m' : [ 0    0    0                0    0                           0 ]
//   lr': [ -T   0    0                0    -G                          0 ]
//   lv': [ 0    0    0                -I   W                           0 ]
//   lm': [ 0    0    2 a |lv| / m^2   0    (a/m) alpha^T               0 ]
//
// where T = d(G lv)/dr is the third derivative of the potential contracted with lv, symmetric
// and traceless. For each primary, k its GM (1 - mu or mu) and d = r - r_i, the primary's part of
// G is -k (I / |d|^3 - 3 d d^T / |d|^5), whose derivative contracted with lv is
//
//   T_i = 3k / |d|^5 [lv d^T + d lv^T + (d.lv) I - 5 (d.lv) d d^T / |d|^2];
//
// T is the sum of the two, as the centrifugal part of g is linear in r and adds nothing. In the row
// blocks of Phi that is
//
//   Phi_r'  = Phi_v
//   Phi_v'  = G Phi_r + W Phi_v - (a/m) alpha Phi_m - (a/|lv|)(Phi_lv - alpha (alpha^T Phi_lv))
//   Phi_m'  = 0
//   Phi_lr' = -T Phi_r - G Phi_lv
//   Phi_lv' = -Phi_lr + W Phi_lv
//   Phi_lm' = (2 a |lv| / m^2) Phi_m + (a/m) alpha^T Phi_lv
//
// about 50 multiply-adds per column of Phi against 196 for the dense product, and no Jets.

#include "indirect/min_time_system.h"

namespace lt3b::indirect {

// dy/dt and dPhi/dt for the STM propagation's layout: y and dy hold 14 + 196 doubles, the
// state-costate and then Phi column-major. The state-costate part of dy is system.Derivative's
// bit for bit (it is that call). y and dy must not overlap. |lv| = 0 (no thrust direction) gives
// non-finite entries, as it does in Derivative.
inline constexpr int kStmStateSize = kStateCostateSize * (1 + kStateCostateSize);
void MinTimeStmDerivative(const MinTimeSystem& system, const double* y, double* dy);

// A above, entry by entry: the same as system.Jacobian(y) to round-off, without the Jets.
Matrix14 MinTimeJacobianClosedForm(const MinTimeSystem& system, const StateCostate& y);

// T = d(G lv)/dr above, row-major 3x3, summed over both primaries.
void EffectiveGravityThirdDerivative(const double* r, const double* lv, double mu, double* t);

}  // namespace lt3b::indirect

#endif  // LT3B_INDIRECT_MIN_TIME_VARIATIONAL_H_
