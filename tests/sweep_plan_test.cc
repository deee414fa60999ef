// Sweep plans (sweep/plan.h): the product of the axes, stable task ids, the canonical hash, and
// one pinned one-line error per bad field.

#include <gtest/gtest.h>

#include "cr3bp/input_error.h"
#include "sweep/plan.h"

namespace lt3b::sweep {
namespace {

const char* kPlan = R"(command = "verify"
case = "10N"
[axes]
thrust_n = [5.0, 10, 2.5]
seed = [1, 2]
[options]
no_plots = true
max_iterations = 40
)";

Plan Parse(const std::string& text) { return ParsePlan(text, "plan.toml", "."); }

void ExpectError(const std::string& text, const std::string& message) {
  try {
    Parse(text);
    ADD_FAILURE() << "no error for\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(SweepPlanTest, TasksAreTheProductLastAxisFastest) {
  const Plan plan = Parse(kPlan);
  const std::vector<Task> tasks = Tasks(plan);
  ASSERT_EQ(tasks.size(), 6u);  // 3 thrust levels x 2 seeds
  EXPECT_EQ(tasks[0].Label(), "thrust_n=5 seed=1");
  EXPECT_EQ(tasks[1].Label(), "thrust_n=5 seed=2");
  EXPECT_EQ(tasks[2].Label(), "thrust_n=10 seed=1");
  EXPECT_EQ(tasks[5].Label(), "thrust_n=2.5 seed=2");
  EXPECT_EQ(tasks[5].case_name, "2.5N");
  EXPECT_EQ(tasks[5].thrust_n, 2.5);
  const std::vector<std::string> args = {"verify",
                                         "--case",
                                         "10N",
                                         "--thrust-n",
                                         "2.5",
                                         "--seed",
                                         "2",
                                         "--max-iterations",
                                         "40",
                                         "--no-plots"};
  EXPECT_EQ(tasks[5].args, args);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(tasks[static_cast<std::size_t>(i)].id, i);
}

TEST(SweepPlanTest, IdsAndHashDoNotDependOnTheOrderOfKeys) {
  const Plan a = Parse(kPlan);
  const Plan b = Parse(R"(case = "10N"
command = "verify"
[options]
max-iterations = 40
no_plots = true
[axes]
seed = [1, 2]
thrust_n = [5, 10.0, 2.5]
)");
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(Tasks(a)[3].Label(), Tasks(b)[3].Label());
}

TEST(SweepPlanTest, HashChangesWithAnyValue) {
  const Plan a = Parse(kPlan);
  std::string text = kPlan;
  text.replace(text.find("40"), 2, "41");
  EXPECT_NE(Parse(text).hash, a.hash);
  text = kPlan;
  text.replace(text.find("[1, 2]"), 6, "[2, 1]");  // the order of values is the order of ids
  EXPECT_NE(Parse(text).hash, a.hash);
}

TEST(SweepPlanTest, FalseFlagIsLeftOut) {
  const Plan plan = Parse("command = \"verify\"\ncase = \"10N\"\n[options]\nno_plots = false\n");
  ASSERT_EQ(Tasks(plan).size(), 1u);
  EXPECT_EQ(Tasks(plan)[0].args, (std::vector<std::string>{"verify", "--case", "10N"}));
  EXPECT_EQ(Tasks(plan)[0].Label(), "(no axes)");
}

TEST(SweepPlanTest, ScanTakesRevolutionRanges) {
  const Plan plan = Parse("command = \"scan\"\ncase = \"10N\"\n[axes]\nnrev = [\"4..6\", 7]\n");
  EXPECT_EQ(Tasks(plan)[0].args,
            (std::vector<std::string>{"scan", "--case", "10N", "--nrev", "4..6"}));
  EXPECT_EQ(OutArgs("scan", "d"), (std::vector<std::string>{"--out", "d/scan.json"}));
  EXPECT_EQ(OutArgs("verify", "d"), (std::vector<std::string>{"--out", "d"}));
}

TEST(SweepPlanTest, Fnv1a64OfKnownStrings) {
  // The FNV-1a reference values (Fowler, Noll, Vo): the offset basis for "" and "a".
  EXPECT_EQ(Fnv1a64(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64("a"), "af63dc4c8601ec8c");
}

TEST(SweepPlanTest, BadInputNamesTheField) {
  const std::string head = "command = \"verify\"\ncase = \"10N\"\n";
  ExpectError(head + "[axes]\nspeed = [1]\n",
              "plan.toml: axes.speed is not an axis (axes: thrust_n, seed, nrev, min_altitude_km)");
  ExpectError(head + "[axes]\nseed = []\n",
              "plan.toml: axes.seed is empty: an axis needs at least one value");
  ExpectError(head + "[axes]\nthrust_n = [5, 60]\n",
              "plan.toml: axes.thrust_n[1] must be a thrust in (0.5, 50] N, got 60");
  ExpectError(head + "[axes]\nthrust_n = [0.5]\n",
              "plan.toml: axes.thrust_n[0] must be a thrust in (0.5, 50] N, got 0.5");
  ExpectError(head + "[axes]\nseed = [1, 1]\n", "plan.toml: axes.seed lists 1 twice");
  ExpectError(head + "[axes]\nseed = [-1]\n",
              "plan.toml: axes.seed[0] must be an integer >= 0, got -1");
  ExpectError(head + "[axes]\nnrev = [\"4..6\"]\n",
              "plan.toml: axes.nrev[0] must be an integer in [0, 200], got \"4..6\"");
  ExpectError(head + "[axes]\nmin_altitude_km = [\"on\"]\n",
              "plan.toml: axes.min_altitude_km[0] must be a number >= 0 or \"off\", got \"on\"");
  ExpectError(
      head + "[options]\nout = \"x\"\n",
      "plan.toml: options.out is the sweep's own (out, case and the axes are set per task)");
  ExpectError(
      head + "[options]\nseed = 3\n",
      "plan.toml: options.seed is the sweep's own (out, case and the axes are set per task)");
  ExpectError(head + "colour = 1\n",
              "plan.toml: colour is not a plan key (keys: command, case, [axes], [options])");
  ExpectError("command = \"fly\"\ncase = \"10N\"\n",
              "plan.toml: command must be \"verify\", \"scan\" or \"fuel\", got \"fly\"");
  ExpectError("case = \"10N\"\n", "plan.toml: command is missing");
  ExpectError("command = \"verify\"\ncase = \"11N\"\n",
              "plan.toml: case must be a built-in case or a case file: unknown built-in case "
              "'11N' (built-in cases: 10N, 5N, 2N; or give the path of a .toml case file)");
}

}  // namespace
}  // namespace lt3b::sweep
