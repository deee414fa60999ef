#include "approx/fourier_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace lt3b::approx {
namespace {

// The recurrence for cos(nx), sin(nx) loses about one ulp per order.
constexpr double kRecurrence = 1e-13;

FourierLaw RandomLaw(int nd, int np, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FourierLaw law(nd, np);
  std::vector<double> coefficients(law.size());
  for (double& v : coefficients) v = u(rng);
  law.SetCoefficients(coefficients.data());
  return law;
}

// Eq. 24 summed term by term with std::cos and std::sin.
double DirectSum(const FourierSeries& f, double phase) {
  double v = 0.5 * f.cos_terms[0];
  for (int n = 1; n <= f.order(); ++n) {
    v += f.cos_terms[n] * std::cos(n * phase) + f.sin_terms[n - 1] * std::sin(n * phase);
  }
  return v;
}

TEST(FourierLawTest, ValueMatchesTheDirectSum) {
  const FourierLaw law = RandomLaw(5, 12, 3);
  for (double phase = 0.0; phase <= std::numbers::pi; phase += 0.05) {
    EXPECT_NEAR(law.delta.Value(phase), DirectSum(law.delta, phase), kRecurrence);
    EXPECT_NEAR(law.phi.Value(phase), DirectSum(law.phi, phase), kRecurrence);
  }
}

// The propagator's path: both series from one walk of the harmonics give exactly what each
// series' own Value gives, whichever order is the higher.
TEST(FourierLawTest, EvaluateIsValueForBothSeries) {
  for (const FourierLaw& law : {RandomLaw(5, 9, 7), RandomLaw(8, 3, 11), RandomLaw(0, 4, 13)}) {
    for (double phase = 0.0; phase <= std::numbers::pi; phase += 0.05) {
      double delta, phi;
      law.Evaluate(phase, &delta, &phi);
      EXPECT_EQ(delta, law.delta.Value(phase)) << phase;
      EXPECT_EQ(phi, law.phi.Value(phase)) << phase;
    }
  }
}

// The series are linear in their coefficients, so each basis dotted with them is the value, and
// its entries are the direct cos(n x) and sin(n x).
TEST(FourierLawTest, BasisIsTheDerivativeWithRespectToTheCoefficients) {
  const FourierLaw law = RandomLaw(4, 9, 5);
  const double phase = 1.234;
  std::vector<double> basis_delta(law.delta.size());
  std::vector<double> basis_phi(law.phi.size());
  double delta, phi;
  law.Evaluate(phase, &delta, &phi, basis_delta.data(), basis_phi.data());
  const std::vector<double> all = law.Coefficients();
  double dot_delta = 0.0;
  for (int k = 0; k < law.delta.size(); ++k) dot_delta += basis_delta[k] * all[k];
  double dot_phi = 0.0;
  for (int k = 0; k < law.phi.size(); ++k) dot_phi += basis_phi[k] * all[law.delta.size() + k];
  EXPECT_NEAR(dot_delta, delta, kRecurrence);
  EXPECT_NEAR(dot_phi, phi, kRecurrence);
  EXPECT_EQ(basis_phi[0], 0.5);
  EXPECT_NEAR(basis_phi[3], std::cos(3 * phase), kRecurrence);
  EXPECT_NEAR(basis_phi[9 + 2], std::sin(2 * phase), kRecurrence);
  EXPECT_NEAR(basis_delta[4], std::cos(4 * phase), kRecurrence);
  EXPECT_NEAR(basis_delta[4 + 1], std::sin(phase), kRecurrence);
}

TEST(FourierLawTest, CoefficientsRoundTripInFileOrder) {
  FourierLaw law(2, 1);
  const std::vector<double> c = {1, 2, 3, 4, 5, 6, 7, 8};  // a0 a1 a2 b1 b2 c0 c1 d1
  law.SetCoefficients(c.data());
  EXPECT_EQ(law.delta.cos_terms, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(law.delta.sin_terms, (std::vector<double>{4, 5}));
  EXPECT_EQ(law.phi.cos_terms, (std::vector<double>{6, 7}));
  EXPECT_EQ(law.phi.sin_terms, (std::vector<double>{8}));
  EXPECT_EQ(law.Coefficients(), c);
}

// Zero harmonics add exact zeros to the sums: the raised law is the same function, bit for bit,
// which is what lets the order elevation start a level from the last one's trajectory.
TEST(FourierLawTest, RaisedLawHasTheSameAnglesBitForBit) {
  const FourierLaw law = RandomLaw(5, 8, 7);
  const FourierLaw raised = law.Raised(10, 16);
  EXPECT_EQ(raised.delta.order(), 10);
  EXPECT_EQ(raised.phi.order(), 16);
  for (double phase = 0.0; phase <= std::numbers::pi; phase += 0.05) {
    double d0, p0, d1, p1;
    law.Evaluate(phase, &d0, &p0);
    raised.Evaluate(phase, &d1, &p1);
    EXPECT_EQ(d0, d1) << phase;
    EXPECT_EQ(p0, p1) << phase;
  }
  EXPECT_THROW(law.Raised(4, 8), std::invalid_argument);
}

}  // namespace
}  // namespace lt3b::approx
