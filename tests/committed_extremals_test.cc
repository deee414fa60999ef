// The committed extremals of docs/ re-integrated from their files' numbers alone (lambda0, tf,
// the touches' nu, the case) with the integration core's Dormand-Prince 5(4), a stepper that shares
// no stages or error estimate with the RKF78 that solved them: what scripts/check_indirect.py does
// in Python.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "indirect/min_time_system.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"

namespace lt3b {
namespace {

// "Converged" is 1e-9 LU and VU on the re-integration; DOPRI5 at 1e-13 keeps its own error below
// that on these arcs (scripts/check_indirect.py's Dormand-Prince at 1e-13: 2.2e-10 / 4.3e-10 on
// 5 N, 3.5e-10 / 5.2e-10 on 2 N).
constexpr double kConverged = 1e-9;
constexpr double kDopriTolerance = 1e-13;

struct Committed {
  const char* case_name;
  const char* file;
};

class CommittedExtremalTest : public ::testing::TestWithParam<Committed> {};

TEST_P(CommittedExtremalTest, ReachesTheTargetUnderAnotherStepper) {
  const cr3bp::Case c = cr3bp::BuiltinCase(GetParam().case_name);
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/" + GetParam().file;
  const shooting::RecordedExtremal file =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  ASSERT_TRUE(file.IsConverged()) << path;
  cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(kDopriTolerance);
  o.stepper = cr3bp::StepperKind::kDopri5;
  const indirect::MinTimeSystem system(c.engine(), c.mu, 1.0);
  const indirect::MinTimePropagator propagator(system, o, c.units.lu_km);
  indirect::StateCostate y;
  y << c.initial, 1.0, file.solution.lambda0;
  // The touches of the altitude bound: lr jumps by 2 nu (r - r_E) at each, from the file's nu
  // and the state reached (shooting/README.md, "The altitude bound").
  std::int64_t steps = 0;
  double t = 0.0;
  for (std::size_t k = 0; k <= file.solution.touches.size(); ++k) {
    const double t_end =
        k < file.solution.touches.size() ? file.solution.touches[k].t : file.solution.tf;
    const indirect::Propagation run = propagator.Propagate(y, t, t_end);
    ASSERT_EQ(run.status, cr3bp::PropagationStatus::kReachedEnd) << ToString(run.status);
    steps += run.steps;
    y = run.final_state;
    t = t_end;
    if (k == file.solution.touches.size()) break;
    const cr3bp::Vector3 d(y[0] + c.mu, y[1], y[2]);
    // The touch is a perigee at the bound: altitude to 1e-6 km, dS/dt = 2 d.v to 1e-9.
    EXPECT_NEAR(d.norm() * c.units.lu_km - cr3bp::kEarthRadiusKm, *c.approx.min_altitude_km, 1e-6);
    EXPECT_LT(std::abs(2.0 * d.dot(y.segment<3>(3))), 1e-9);
    EXPECT_GT(file.solution.touches[k].nu, 0.0);
    y.segment<3>(indirect::kLr) += 2.0 * file.solution.touches[k].nu * d;
  }
  const double pos_err = (y.head<3>() - c.target.head<3>()).norm();
  const double vel_err = (y.segment<3>(3) - c.target.tail<3>()).norm();
  std::printf("%s: DOPRI5 at %.0e, %lld steps, %zu touches: |r - rf| %.2e LU, |v - vf| %.2e VU\n",
              GetParam().file,
              kDopriTolerance,
              static_cast<long long>(steps),
              file.solution.touches.size(),
              pos_err,
              vel_err);
  EXPECT_LT(pos_err, kConverged);
  EXPECT_LT(vel_err, kConverged);
  // m' is constant: only the round-off of the steps' sums accumulates (1e-16 a step).
  EXPECT_NEAR(y[6], 1.0 - c.engine().MassFlow() * file.solution.tf, 1e-16 * steps);
}

INSTANTIATE_TEST_SUITE_P(Docs,
                         CommittedExtremalTest,
                         ::testing::Values(Committed{"10N", "docs/10N/indirect.json"},
                                           Committed{"10N", "docs/10N/indirect_unconstrained.json"},
                                           Committed{"5N", "docs/5N/indirect.json"},
                                           Committed{"2N", "docs/2N/indirect.json"}),
                         [](const auto& test) {
                           // docs/10N/indirect.json -> docs_10N_indirect_json
                           std::string name = test.param.file;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace lt3b
