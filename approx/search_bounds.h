#ifndef LT3B_APPROX_SEARCH_BOUNDS_H_
#define LT3B_APPROX_SEARCH_BOUNDS_H_

// The swarm's box in tf and N_rev, from the case or derived from its thrust level: the time and
// the turns of the transverse-thrust spiral that reaches the target's radius (approx/README.md,
// "The settings in the cases").

#include <array>
#include <optional>

#include "cr3bp/case.h"

namespace lt3b::approx {

// Always-on thrust along the ECRF transverse axis (delta = 0, phi = pi / 2) from the case's initial
// state, up to the first time its cylindrical radius from the Earth reaches the target's.
struct TransverseSpiral {
  double t = 0.0;      // TU
  double turns = 0.0;  // (thE(t) - thE_f) / (2 pi), thE_f the target's angle in [0, 2 pi)
};
// Throws InputError when the spiral stops (an impact) or burns all the propellant first.
TransverseSpiral TransverseThrustSpiral(const cr3bp::Case& c);

// The box the swarm searches: tf in [0.75 t, 1.5 t] and N_rev in [floor(turns), floor(turns) + 2]
// of the spiral wherever the case leaves them to it. Measured at 10 N (t 1.585 TU, 4.34 turns):
// the extremals of N_rev 4 and 5 take 0.97 t and 1.03 t, and a wider N_rev box made the swarm pick
// families that polished 12-17 % slower (approx/README.md).
struct SearchBounds {
  std::array<double, 2> tf = {0.0, 0.0};  // TU
  std::array<int, 2> n_rev = {0, 0};
  std::optional<TransverseSpiral> spiral;  // present when either bound came from it
};
inline constexpr std::array<double, 2> kSpiralTfFactors = {0.75, 1.5};
inline constexpr int kSpiralExtraTurns = 2;
SearchBounds ResolveSearchBounds(const cr3bp::Case& c);

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_SEARCH_BOUNDS_H_
