#include "cr3bp/lagrange.h"

#include <cmath>

#include "cr3bp/input_error.h"

namespace lt3b::cr3bp {
namespace {

// The root near the Hill radius (mu/3)^(1/3) of the quintic in gamma, the distance from the Moon,
// that g_x(x, 0, 0) = 0 becomes on either side of the Moon (Szebehely, Theory of Orbits, 1967):
//   gamma^5 -+ (3 - mu) gamma^4 + (3 - 2 mu) gamma^3 - mu gamma^2 +- 2 mu gamma - mu = 0,
// upper signs for L1 (s = -1), lower for L2 (s = +1). Newton from the Hill radius converges for
// every mu in (0, 1/2] (lagrange_test); the cap only guards against a NaN mu.
double MoonDistanceOfCollinearPoint(double mu, double s) {
  const double c4 = s * (3.0 - mu);
  const double c3 = 3.0 - 2.0 * mu;
  const double c2 = -mu;
  const double c1 = -s * 2.0 * mu;
  const double c0 = -mu;
  double gamma = std::cbrt(mu / 3.0);
  for (int i = 0; i < 50; ++i) {
    const double p = (((((gamma + c4) * gamma + c3) * gamma + c2) * gamma + c1) * gamma) + c0;
    const double dp =
        (((5.0 * gamma + 4.0 * c4) * gamma + 3.0 * c3) * gamma + 2.0 * c2) * gamma + c1;
    const double step = p / dp;
    gamma -= step;
    if (std::abs(step) <= 1e-16 * gamma) break;
  }
  return gamma;
}

}  // namespace

double LagrangeL1(double mu) { return 1.0 - mu - MoonDistanceOfCollinearPoint(mu, -1.0); }

double LagrangeL2(double mu) { return 1.0 - mu + MoonDistanceOfCollinearPoint(mu, +1.0); }

std::string_view ToString(LagrangePoint point) { return point == LagrangePoint::kL1 ? "L1" : "L2"; }

std::string_view ToString(HaloBranch branch) {
  return branch == HaloBranch::kNorthern ? "north" : "south";
}

LagrangePoint ParseLagrangePoint(std::string_view text, const std::string& field) {
  if (text == "L1") return LagrangePoint::kL1;
  if (text == "L2") return LagrangePoint::kL2;
  throw InputError(field +
                   " must be L1 or L2 (the collinear points with halo families that lt3b builds), "
                   "got '" +
                   std::string(text) + "'");
}

HaloBranch ParseHaloBranch(std::string_view text, const std::string& field) {
  if (text == "north") return HaloBranch::kNorthern;
  if (text == "south") return HaloBranch::kSouthern;
  throw InputError(field + " must be north or south, got '" + std::string(text) + "'");
}

}  // namespace lt3b::cr3bp
