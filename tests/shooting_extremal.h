#ifndef LT3B_TESTS_SHOOTING_EXTREMAL_H_
#define LT3B_TESTS_SHOOTING_EXTREMAL_H_

// The synthetic boundary-value problem of the shooting tests: a minimum-time extremal from the
// 10 N perigee (tests/random_extremal.h: random costate direction, fixed seed, lm(tf) = 0 and
// H(0) = 0 with the multiplier 1, positive scale), whose end point is made the target.

#include <cstdint>
#include <cstdio>

#include "cr3bp/case.h"
#include "shooting/shooting_solver.h"
#include "tests/random_extremal.h"

namespace lt3b::testing {

struct ShootingExtremal {
  cr3bp::Case c;  // 10 N with the extremal's end point as its target
  shooting::ShootingProblem problem;
  indirect::Costate lambda = indirect::Costate::Zero();
  double tf = 0.0;
  cr3bp::Trajectory samples;  // the accepted steps of its RKF78 propagation at 1e-13
};

inline ShootingExtremal DrawShootingExtremal(std::uint64_t seed, double tf) {
  ShootingExtremal e;
  e.c = cr3bp::BuiltinCase("10N");
  const indirect::MinTimeSystem system(e.c.engine(), e.c.mu);
  const indirect::MinTimePropagator propagator(
      system, cr3bp::IntegratorOptions::WithTolerance(1e-13), e.c.units.lu_km);
  const RandomExtremalStart start =
      DrawExtremalStart(seed, tf, /*want_positive=*/true, e.c.initial, system, propagator);
  const indirect::Propagation run = propagator.Propagate(start.y0, 0.0, tf, &e.samples);
  e.c.target = run.final_state.head<6>();
  e.problem = shooting::ShootingProblem::FromCase(e.c);
  e.lambda = start.y0.tail<7>();
  e.tf = tf;
  std::printf("seed %llu, draw %d, scale %.4g\n",
              static_cast<unsigned long long>(seed),
              start.draw,
              start.scale);
  return e;
}

}  // namespace lt3b::testing

#endif  // LT3B_TESTS_SHOOTING_EXTREMAL_H_
