#include "shooting/revolution_continuation.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "test_util.h"

namespace lt3b::shooting {
namespace {

// A whole turn returns the target itself, to round-off.
TEST(RevolutionContinuationTest, AWholeTurnReturnsTheTarget) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const cr3bp::Vector6 turned = RotatedAboutEarth(c.target, c.mu, 2.0 * std::numbers::pi);
  EXPECT_LT((turned - c.target).norm(), 1e-15);
  // A quarter turn about the Earth takes (x + mu, y) to (-y, x + mu).
  const cr3bp::Vector6 quarter = RotatedAboutEarth(c.target, c.mu, 0.5 * std::numbers::pi);
  EXPECT_NEAR(quarter[0] + c.mu, -c.target[1], 1e-15);
  EXPECT_NEAR(quarter[1], c.target[0] + c.mu, 1e-15);
  EXPECT_NEAR(quarter[3], -c.target[4], 1e-15);
}

// The extremal of N_rev 5 in docs/10N (verify --case 10N) turned by one revolution either way
// reaches the neighbouring families of the 10 N scan (README: N_rev 4 at 1.54475301 TU, from
// `verify --seed 2`; N_rev 6 at 1.72469222 TU, from the scan's N_rev 6 row), each found there
// by its own approximate guide, not by rotation.
struct Neighbour {
  int direction;
  int n_rev;
  double tf;
};

class RotationTest : public ::testing::TestWithParam<Neighbour> {};

TEST_P(RotationTest, ReachesTheNeighbouringFamily) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/docs/10N/indirect.json";
  const IndirectSolutionFile file =
      IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
  ASSERT_EQ(file.n_rev, 5);
  const ShootingProblem problem = ShootingProblem::FromCase(c);
  RevolutionContinuationSummary summary;
  const IndirectSolution s = SolveByRevolutionContinuation(problem,
                                                           ShootingSolver::Options{},
                                                           RevolutionContinuationOptions{},
                                                           file.lambda0,
                                                           file.tf,
                                                           file.n_rev,
                                                           GetParam().direction,
                                                           &summary);
  std::printf("%s\n", summary.BriefReport().c_str());
  ASSERT_TRUE(s.converged) << summary.BriefReport();
  EXPECT_EQ(s.reintegration.n_rev, GetParam().n_rev);
  // Both are converged extremals (re-integrated to 1e-9): one family, tf to 1e-8.
  EXPECT_NEAR(s.tf, GetParam().tf, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(TenNewton,
                         RotationTest,
                         ::testing::Values(Neighbour{+1, 6, 1.72469222}, Neighbour{-1, 4, 1.54475301}),
                         [](const auto& test) { return "To" + std::to_string(test.param.n_rev); });

}  // namespace
}  // namespace lt3b::shooting
