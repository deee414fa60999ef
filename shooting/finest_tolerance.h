#ifndef LT3B_SHOOTING_FINEST_TOLERANCE_H_
#define LT3B_SHOOTING_FINEST_TOLERANCE_H_

namespace lt3b::shooting {

// The tightest re-integration that still converges, and the floor of SolveTighter's check
// (shooting_solver.h): over 56 revolutions (the ladder's 0.732 N N_rev 56) RKF78's end point
// moves by 8e-10 VU from 1e-15 to 1e-16 and scatters by ~1e-9 between 5e-17, 2e-17 and 1e-17,
// and a check tolerance one ulp above 1e-16 moves it by 1e-9: round-off in double precision
// (shooting/README.md, "Where 1e-14 is not enough").
inline constexpr double kFinestCheckTolerance = 1e-16;

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_FINEST_TOLERANCE_H_
