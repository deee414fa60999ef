#ifndef LT3B_TESTS_TEST_UTIL_H_
#define LT3B_TESTS_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "cr3bp/units.h"

namespace lt3b::testing {

// The propellant mass fraction of full thrust over tf TU from the spacecraft in SI,
// T tf / (Isp g0 M0): not through the normalised Engine (tmax / c) that the library computes m_p
// with. The two differ by a dozen roundings of numbers near 1 (kSiRounding).
inline double PropellantFromSi(const cr3bp::Spacecraft& s, const cr3bp::Units& u, double tf) {
  return s.thrust_n * (tf * u.tu_s) / (s.isp_s * cr3bp::kStandardGravity * s.mass_kg);
}
inline constexpr double kSiRounding = 1e-14;

// |actual - expected| <= tolerance * max(|expected|, floor): relative, falling back to absolute
// (tolerance * floor) near zero, where a relative test would demand the impossible.
inline bool NearRelative(double actual, double expected, double tolerance, double floor = 1.0) {
  return std::abs(actual - expected) <= tolerance * std::max(std::abs(expected), floor);
}

// Fourth-order central difference (-f(2h) + 8 f(h) - 8 f(-h) + f(-2h)) / 12h of a function of the
// offset h: truncation O(h^4) lets h be large enough that adaptive-step noise stays small.
// The result is evaluated here, into f's own return type: an Eigen expression returned as is
// would refer to the temporaries f(h), ... after they are gone.
template <typename F>
auto CentralDifference(F f, double h) {
  using Value = std::decay_t<decltype(f(h))>;
  const Value result = (8.0 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12.0 * h);
  return result;
}

// The trapezoid rule over the points (x_k, slope_k) of a continuation's path, the integral of the
// slope from the first x to the last, and the bound of its error: sum of |h|^3 / 12 |f''| over
// the steps, f'' bounded by twice the largest second divided difference of the slopes (the
// curvature the path itself shows). tests/follow_cli_test.cc measured 1.1e-5 TU against a bound
// of 2.4e-5 on 10 N to 9.5 N.
struct Trapezoid {
  double integral = 0.0;
  double error_bound = 0.0;
};
inline Trapezoid TrapezoidOfSlope(const std::vector<double>& x, const std::vector<double>& slope) {
  Trapezoid t;
  double cubes = 0.0, curvature = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double h = x[k] - x[k - 1];
    t.integral += 0.5 * (slope[k] + slope[k - 1]) * h;
    cubes += std::abs(h * h * h);
    if (k + 1 < x.size()) {
      const double left = (slope[k] - slope[k - 1]) / h;
      const double right = (slope[k + 1] - slope[k]) / (x[k + 1] - x[k]);
      curvature = std::max(curvature, std::abs(2.0 * (right - left) / (x[k + 1] - x[k - 1])));
    }
  }
  t.error_bound = 2.0 * cubes / 12.0 * curvature;
  return t;
}

}  // namespace lt3b::testing

#endif  // LT3B_TESTS_TEST_UTIL_H_
