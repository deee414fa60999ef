#include "approx/search_bounds.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "approx/polar_propagator.h"
#include "cr3bp/input_error.h"
#include "cr3bp/state.h"

namespace lt3b::approx {

TransverseSpiral TransverseThrustSpiral(const cr3bp::Case& c) {
  const PolarPropagator propagator(c.engine(), c.mu, c.units.lu_km, PolarIntegratorOptions(1e-11));
  FourierLaw law(0, 0);
  law.phi.cos_terms[0] = std::numbers::pi;  // phi = c0 / 2 = pi / 2, delta = 0
  PolarState initial;
  initial.head<6>() = cr3bp::SynodicToPolar(c.initial, c.mu);
  initial[6] = 1.0;
  const cr3bp::Vector6 target = cr3bp::SynodicToPolar(c.target, c.mu);
  const double radius = target[0];
  auto run = [&](double t) { return propagator.Propagate(law, t, initial, false); };
  auto fail = [&](const std::string& why) {
    throw InputError("case '" + c.name + "': the search bounds cannot come from the transverse " +
                     "spiral: " + why + "; give approx.tf_bounds and approx.nrev_bounds");
  };

  // The law is constant, so a run to t is the first t of any longer run: bracket the first time
  // the radius reaches the target's on sampled runs of growing length, then bisect on the end.
  const double burnout = 1.0 / c.engine().MassFlow();
  double horizon = std::min(1.0, 0.99 * burnout);
  double below = 0.0, above = 0.0;
  for (;;) {
    cr3bp::Trajectory samples;
    const PolarPropagation p = propagator.Propagate(law, horizon, initial, false, &samples);
    double theta = initial[1];
    for (const cr3bp::TrajectorySample& s : samples.samples) {
      const cr3bp::Vector6 polar = cr3bp::SynodicToPolar(s.state, c.mu, theta);
      theta = polar[1];
      if (polar[0] >= radius) {
        above = s.t;
        break;
      }
      below = s.t;
    }
    if (above > 0.0) break;
    if (p.status != PropagationStatus::kReachedEnd) {
      fail("its propagation stopped at t = " + std::to_string(p.t_end) + " TU (" +
           std::string(ToString(p.status)) + ")");
    }
    if (horizon >= 0.99 * burnout)
      fail("it burns the propellant before reaching the target radius");
    horizon = std::min(2.0 * horizon, 0.99 * burnout);
  }
  // r(below) < radius <= r(above): bisect on the end time.
  while (above - below > 1e-10 * above) {
    const double mid = 0.5 * (below + above);
    (run(mid).final_state[0] >= radius ? above : below) = mid;
  }
  const double theta_f = std::fmod(target[1] + cr3bp::kTwoPi, cr3bp::kTwoPi);
  return {above, (run(above).final_state[1] - theta_f) / cr3bp::kTwoPi};
}

SearchBounds ResolveSearchBounds(const cr3bp::Case& c) {
  SearchBounds bounds;
  if (!c.approx.tf_bounds || !c.approx.nrev_bounds) bounds.spiral = TransverseThrustSpiral(c);
  if (c.approx.tf_bounds) {
    bounds.tf = *c.approx.tf_bounds;
  } else {
    const double burnout = 1.0 / c.engine().MassFlow();
    bounds.tf = {kSpiralTfFactors[0] * bounds.spiral->t,
                 std::min(kSpiralTfFactors[1] * bounds.spiral->t, 0.99 * burnout)};
  }
  if (c.approx.nrev_bounds) {
    bounds.n_rev = *c.approx.nrev_bounds;
  } else {
    const int turns = static_cast<int>(std::floor(bounds.spiral->turns));
    bounds.n_rev = {turns, turns + kSpiralExtraTurns};
  }
  return bounds;
}

}  // namespace lt3b::approx
