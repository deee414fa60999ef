#include "indirect/min_time_variational.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "cr3bp/dynamics.h"
#include "tests/test_util.h"

namespace lt3b::indirect {
namespace {

using lt3b::testing::CentralDifference;
using lt3b::testing::NearRelative;

// The 10 N case (cr3bp::BuiltinCase("10N")): mu, and the engine in LU, TU and the initial mass.
constexpr double kMu = 0.012150582;
constexpr double kTmax = 2.4476474;
constexpr double kExhaustSpeed = 28.751961;
constexpr int kDraws = 500;

using StmArray = std::array<double, kStmStateSize>;

MinTimeSystem TenNewtonSystem() { return MinTimeSystem(cr3bp::Engine{kTmax, kExhaustSpeed}, kMu); }

// A state-costate drawn from a fixed-seed engine: 0.02-1 LU from the Earth (GTO perigee to the
// Moon's distance) in a random direction and at least 0.02 LU from the Moon, a velocity of the
// circular speed's size there, mass fraction 0.8-1 and a standard normal costate.
StateCostate RandomStateCostate(std::mt19937_64& engine) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> distance(0.02, 1.0);
  std::uniform_real_distribution<double> mass(0.8, 1.0);
  constexpr double kMinMoonDistance = 0.02;
  StateCostate y;
  for (;;) {
    const cr3bp::Vector3 direction(normal(engine), normal(engine), normal(engine));
    const double rho = distance(engine);
    const cr3bp::Vector3 r = cr3bp::Vector3(-kMu, 0.0, 0.0) + rho * direction.normalized();
    if (cr3bp::MoonDistance(r, kMu) < kMinMoonDistance) continue;
    const double speed = 1.0 / std::sqrt(rho);
    y.head<3>() = r;
    for (int i = 3; i < 6; ++i) y[i] = speed * normal(engine);
    y[6] = mass(engine);
    for (int i = kLr; i <= kLm; ++i) y[i] = normal(engine);
    return y;
  }
}

Matrix14 RandomPhi(std::mt19937_64& engine) {
  std::normal_distribution<double> normal;
  Matrix14 phi;
  for (int k = 0; k < phi.size(); ++k) phi.data()[k] = normal(engine);
  return phi;
}

// The blocks of A by rows and columns: r, v, m, lr, lv, lm.
constexpr int kBlockStart[] = {0, 3, 6, kLr, kLv, kLm};
constexpr int kBlockSize[] = {3, 3, 1, 3, 3, 1};

// max over the entries of |actual - expected| / (the largest |expected| in its block of A),
// with exact agreement demanded of a block that is zero in expected.
double MaxBlockRelativeError(const Matrix14& actual, const Matrix14& expected) {
  double worst = 0.0;
  for (int bi = 0; bi < 6; ++bi) {
    for (int bj = 0; bj < 6; ++bj) {
      const auto e =
          expected.block(kBlockStart[bi], kBlockStart[bj], kBlockSize[bi], kBlockSize[bj]);
      const auto a = actual.block(kBlockStart[bi], kBlockStart[bj], kBlockSize[bi], kBlockSize[bj]);
      const double scale = e.cwiseAbs().maxCoeff();
      const double error = (a - e).cwiseAbs().maxCoeff();
      if (scale == 0.0) {
        if (error != 0.0) return INFINITY;
        continue;
      }
      worst = std::max(worst, error / scale);
    }
  }
  return worst;
}

// Both sides evaluate the same short sums of products in different orders (the Jets by the
// chain rule through |lv|, 1/m and |d|^-3, the closed form by the formula), so they differ by a
// few ulps of the largest term, which away from a primary and from lv = 0 is within a small
// factor of the block's (or the product's) scale: measured 1.8e-15 for A and 2.9e-15 for A Phi.
// 64 ulps (1.4e-14) leaves that margin; a wrong term would be O(1), and scaling T's 5 (d.lv) by
// 1 + 1e-12 already fails.
constexpr double kRoundOff = 64.0 * std::numeric_limits<double>::epsilon();

TEST(MinTimeVariationalTest, ClosedFormJacobianIsTheJetJacobian) {
  const MinTimeSystem system = TenNewtonSystem();
  std::mt19937_64 engine(14);
  double worst = 0.0;
  for (int n = 0; n < kDraws; ++n) {
    const StateCostate y = RandomStateCostate(engine);
    const double error =
        MaxBlockRelativeError(MinTimeJacobianClosedForm(system, y), system.Jacobian(y));
    worst = std::max(worst, error);
    EXPECT_LE(error, kRoundOff) << "draw " << n << ", y = " << y.transpose();
  }
  std::printf("closed-form A against the Jets: worst block-relative difference %.2e\n", worst);
}

// dPhi = A Phi entry by entry, against the dense Jet product of the propagation's StmSystem, and
// the state part against Derivative bit for bit.
TEST(MinTimeVariationalTest, StmDerivativeIsJacobianTimesPhi) {
  const MinTimeSystem system = TenNewtonSystem();
  std::mt19937_64 engine(15);
  double worst = 0.0;
  for (int n = 0; n < kDraws; ++n) {
    const StateCostate y = RandomStateCostate(engine);
    const Matrix14 phi = RandomPhi(engine);
    StmArray in;
    Eigen::Map<StateCostate>(in.data()) = y;
    Eigen::Map<Matrix14>(in.data() + kStateCostateSize) = phi;
    StmArray out;
    out.fill(NAN);  // every entry must be written
    MinTimeStmDerivative(system, in.data(), out.data());

    const StateCostate dy = system.Derivative(y);
    for (int i = 0; i < kStateCostateSize; ++i) {
      EXPECT_EQ(out[i], dy[i]) << "draw " << n << ", component " << i;
    }
    const Matrix14 jacobian = system.Jacobian(y);
    const Matrix14 expected = jacobian * phi;
    // The round-off of a product's entry is relative to sum_k |A_ik| |Phi_kj|, not to the entry,
    // which cancellation can make arbitrarily small.
    const Matrix14 scale = jacobian.cwiseAbs() * phi.cwiseAbs();
    const Eigen::Map<const Matrix14> actual(out.data() + kStateCostateSize);
    for (int j = 0; j < kStateCostateSize; ++j) {
      for (int i = 0; i < kStateCostateSize; ++i) {
        if (scale(i, j) > 0.0) {
          worst = std::max(worst, std::abs(actual(i, j) - expected(i, j)) / scale(i, j));
        }
        EXPECT_TRUE(NearRelative(actual(i, j), expected(i, j), kRoundOff, scale(i, j)))
            << "draw " << n << ", dPhi(" << i << ", " << j << "): " << actual(i, j) << " vs "
            << expected(i, j) << ", y = " << y.transpose();
      }
    }
  }
  std::printf("dPhi against Jacobian * Phi: worst relative difference %.2e\n", worst);
}

// The third-derivative term: the lr-rows' position columns, -d(G lv)/dr, from the Jets and the
// closed form against fourth-order central differences of lr' = -G lv, so that both agree with
// numbers and not only with each other.
TEST(MinTimeVariationalTest, ThirdDerivativeMatchesCentralDifferences) {
  // Step 3e-4 of the distance to the nearer primary, where the two errors of the fourth-order
  // difference of -k d / |d|^3 terms balance: truncation ~(h/|d|)^4 times the fifth derivative's
  // factor 3*4*5*6*7/30 ~ 1e-12, rounding ~eps |G lv| / h ~ eps (|d| / h) |T| ~ 1e-12 |T|
  // (measured: 1.5e-12 here, 4e-12 at 1e-4, 5e-11 at 1e-3).
  constexpr double kRelativeStep = 3e-4;
  // Those estimates with a margin of 10; a wrong third-derivative term would be O(1).
  constexpr double kAgreement = 1e-11;
  const MinTimeSystem system = TenNewtonSystem();
  std::mt19937_64 engine(16);
  double worst_jets = 0.0;
  double worst_closed = 0.0;
  for (int n = 0; n < kDraws; ++n) {
    const StateCostate y = RandomStateCostate(engine);
    const double nearest =
        std::min(cr3bp::EarthDistance(y.head<3>(), kMu), cr3bp::MoonDistance(y.head<3>(), kMu));
    Eigen::Matrix3d fd;
    for (int j = 0; j < 3; ++j) {
      const cr3bp::Vector3 column = CentralDifference(
          [&](double h) {
            StateCostate shifted = y;
            shifted[j] += h;
            return cr3bp::Vector3(system.Derivative(shifted).segment<3>(kLr));
          },
          kRelativeStep * nearest);
      fd.col(j) = column;
    }
    const Eigen::Matrix3d jets = system.Jacobian(y).block<3, 3>(kLr, 0);
    const Eigen::Matrix3d closed = MinTimeJacobianClosedForm(system, y).block<3, 3>(kLr, 0);
    const double scale = fd.cwiseAbs().maxCoeff();
    const double error_jets = (jets - fd).cwiseAbs().maxCoeff() / scale;
    const double error_closed = (closed - fd).cwiseAbs().maxCoeff() / scale;
    worst_jets = std::max(worst_jets, error_jets);
    worst_closed = std::max(worst_closed, error_closed);
    EXPECT_LE(error_jets, kAgreement) << "draw " << n << ", y = " << y.transpose();
    EXPECT_LE(error_closed, kAgreement) << "draw " << n << ", y = " << y.transpose();
  }
  std::printf("-d(G lv)/dr against central differences: worst %.2e (Jets), %.2e (closed form)\n",
              worst_jets,
              worst_closed);
}

}  // namespace
}  // namespace lt3b::indirect
