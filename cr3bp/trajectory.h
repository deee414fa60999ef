#ifndef LT3B_CR3BP_TRAJECTORY_H_
#define LT3B_CR3BP_TRAJECTORY_H_

#include <vector>

#include "cr3bp/state.h"

namespace lt3b::cr3bp {

struct TrajectorySample {
  double t = 0.0;
  Vector6 state = Vector6::Zero();  // synodic
  double mass = 1.0;                // mass fraction
  // Thrust acceleration direction times throttle, synodic axes: a unit vector while thrusting.
  Vector3 thrust = Vector3::Zero();
};

// Time samples of a path. Every stage that produces a path produces this; validation and plots
// consume only this.
struct Trajectory {
  std::vector<TrajectorySample> samples;

  bool empty() const { return samples.empty(); }
  std::size_t size() const { return samples.size(); }
  const TrajectorySample& front() const { return samples.front(); }
  const TrajectorySample& back() const { return samples.back(); }
};

// Smallest distances from the surfaces of the Earth and the Moon, in km.
struct Altitudes {
  double earth_km = 0.0;
  double moon_km = 0.0;
};

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_TRAJECTORY_H_
