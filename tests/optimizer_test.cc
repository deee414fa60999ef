#include "approx/optimizer.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace lt3b::approx {
namespace {

constexpr Optimizer kPagmo[] = {Optimizer::kPsoGen, Optimizer::kSade, Optimizer::kCmaes};

Dpso::Problem Parabola() {
  Dpso::Problem problem;
  problem.lower = {-1.0, 0.0};
  problem.upper = {1.0, 3.0};
  problem.is_integer = {false, true};
  problem.objective = [](const std::vector<double>& x) { return x[0] * x[0] + x[1]; };
  return problem;
}

TEST(OptimizerTest, NamesRoundTrip) {
  for (Optimizer o : {Optimizer::kDpso, Optimizer::kPsoGen, Optimizer::kSade, Optimizer::kCmaes}) {
    EXPECT_EQ(OptimizerFromName(OptimizerName(o)), o) << OptimizerName(o);
  }
  EXPECT_EQ(OptimizerNameList(), "dpso, pso_gen, sade, cmaes");
  EXPECT_EQ(OptimizerFromName("DPSO"), std::nullopt);
  EXPECT_EQ(OptimizerFromName("pso"), std::nullopt);
  EXPECT_EQ(OptimizerFromName(""), std::nullopt);
}

TEST(OptimizerTest, DpsoIsAlwaysBuiltAndIsTheDpso) {
  EXPECT_TRUE(IsBuilt(Optimizer::kDpso));
  Dpso::Options options;
  options.swarm_size = 6;
  options.max_iterations = 10;
  options.num_threads = 1;
  const Dpso::Summary direct = Dpso::Minimize(Parabola(), options);
  const Dpso::Summary dispatched = Minimize(Optimizer::kDpso, Parabola(), options);
  EXPECT_EQ(dispatched.best_x, direct.best_x);
  EXPECT_EQ(dispatched.best_value, direct.best_value);
  EXPECT_EQ(dispatched.message, direct.message);
}

// In a build with pagmo tests/pagmo_optimizer_test.cc runs these optimisers instead.
TEST(OptimizerTest, PagmoOptimizersNeedAPagmoBuild) {
  if (IsBuilt(Optimizer::kSade)) GTEST_SKIP() << "built with pagmo";
  Dpso::Options options;
  for (Optimizer o : kPagmo) {
    EXPECT_FALSE(IsBuilt(o)) << OptimizerName(o);
    try {
      Minimize(o, Parabola(), options);
      ADD_FAILURE() << OptimizerName(o) << " ran without pagmo";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                "the optimizer " + OptimizerName(o) +
                    " needs pagmo, and this build has none (configure with -DLT3B_WITH_PAGMO=ON)");
    }
  }
}

}  // namespace
}  // namespace lt3b::approx
