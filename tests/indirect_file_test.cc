// An indirect file read and written again says what it said (the record with the solution), and
// a file judged too loosely is judged again, and solved again where it misses
// (shooting::JudgedAgain).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"

namespace lt3b::shooting {
namespace {

constexpr double kJudge = 1e-16;

json_io::Json Fixture(const std::string& name) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/" + name;
  return json_io::Parse(ReadFile(path), path);
}

cr3bp::Case Unbounded() {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  c.approx.min_altitude_km.reset();
  return c;
}

// 10 N's N_rev 5 under the bound, with its touch and the altitude continuation's record.
TEST(IndirectFileTest, ReadAndWrittenAgainItIsTheSameFile) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const json_io::Json file = Fixture("10N_verify_indirect.json");
  const RecordedExtremal read = IndirectSolutionFromJson(file, c, "10N_verify_indirect.json");
  const json_io::Json again = ToJson(read.solution, read.record, c);
  for (const char* field : {"method",
                            "message",
                            "source",
                            "status",
                            "iterations",
                            "wall_s",
                            "tolerances",
                            "altitude_continuation",
                            "residual",
                            "lambda0",
                            "tf",
                            "n_rev"}) {
    EXPECT_EQ(again.at(field), file.at(field)) << field;
  }
  ASSERT_EQ(again.at("touches").size(), 1u);
  EXPECT_EQ(again["touches"][0]["t"], file["touches"][0]["t"]);
  EXPECT_EQ(again["touches"][0]["nu"], file["touches"][0]["nu"]);
}

// JSON has no infinity: a fold's infinite dtf/dT is written null and read back infinite.
TEST(IndirectFileTest, TheThrustContinuationsPathSurvivesAFold) {
  const cr3bp::Case c = Unbounded();
  RecordedExtremal e = IndirectSolutionFromJson(
      Fixture("10N_verify_indirect_unconstrained.json"), c, "unconstrained.json");
  e.record.thrust = SolveRecord::Thrust{
      9.0, "reached", {{9.0, 1.7, -0.08}, {9.5, 1.66, std::numeric_limits<double>::infinity()}}};
  const json_io::Json written =
      json_io::Parse(json_io::Dump(ToJson(e.solution, e.record, c)), "written.json");
  EXPECT_TRUE(written["thrust_continuation"]["path"][1]["dtf_dthrust"].is_null());
  const RecordedExtremal back = IndirectSolutionFromJson(written, c, "written.json");
  ASSERT_TRUE(back.record.thrust.has_value());
  EXPECT_EQ(back.record.thrust->from_thrust_n, 9.0);
  EXPECT_EQ(back.record.thrust->termination, "reached");
  ASSERT_EQ(back.record.thrust->path.size(), 2u);
  EXPECT_EQ(back.record.thrust->path[0].dtf_dthrust, -0.08);
  EXPECT_TRUE(std::isinf(back.record.thrust->path[1].dtf_dthrust));
}

// Five revolutions: the end point of a solve judged at 1e-14 is as good at 1e-16, so the file is
// judged again without a solve, and a file judged at 1e-16 is not judged a third time.
TEST(IndirectFileTest, AFileThatHoldsAtTheTighterCheckIsJudgedWithoutASolve) {
  const cr3bp::Case c = Unbounded();
  const RecordedExtremal read = IndirectSolutionFromJson(
      Fixture("10N_verify_indirect_unconstrained.json"), c, "unconstrained.json");
  ASSERT_GT(read.record.tolerances->check_rel, kJudge);
  const std::optional<RecordedExtremal> again =
      JudgedAgain(ShootingProblem::FromCase(c), read, kJudge);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(again->IsConverged()) << again->record.message;
  EXPECT_EQ(again->record.tolerances->check_rel, kJudge);
  EXPECT_EQ(again->record.tolerances->check_abs, kJudge);
  EXPECT_EQ(again->solution.lambda0, read.solution.lambda0);
  EXPECT_EQ(again->record.iterations, read.record.iterations);
  EXPECT_EQ(again->record.method, read.record.method);
  EXPECT_LT(std::max(again->solution.reintegration.pos_err, again->solution.reintegration.vel_err),
            1e-9);
  EXPECT_FALSE(JudgedAgain(ShootingProblem::FromCase(c), *again, kJudge).has_value());
}

// A file whose verdict was wrong: its tf moved by 1e-8 TU (the end point ~1e-8 from the target)
// while it still says converged. Judged again it misses, and the solve from its numbers returns
// the extremal the file was written from (its tf to 1e-10 TU, the solve's own spread).
TEST(IndirectFileTest, AFileThatMissesIsSolvedAgainToItsExtremal) {
  const cr3bp::Case c = Unbounded();
  json_io::Json file = Fixture("10N_verify_indirect_unconstrained.json");
  const double tf = file["tf"].get<double>();
  file["tf"] = tf + 1e-8;
  const RecordedExtremal read = IndirectSolutionFromJson(file, c, "moved.json");
  ASSERT_TRUE(read.IsConverged());
  ASSERT_FALSE(read.solution.converged);
  int solves = 0;
  const std::optional<RecordedExtremal> again =
      JudgedAgain(ShootingProblem::FromCase(c), read, kJudge, [&](const std::string& line) {
        solves += line.rfind("solve again", 0) == 0;
      });
  ASSERT_TRUE(again.has_value());
  ASSERT_TRUE(again->IsConverged()) << again->record.message;
  EXPECT_GE(solves, 1);
  EXPECT_NEAR(again->solution.tf, tf, 1e-10);
  EXPECT_GT(again->record.iterations, read.record.iterations);
  EXPECT_EQ(again->record.method, read.record.method);
  EXPECT_EQ(again->record.tolerances->check_rel, kJudge);
  // The result re-integrated on its own at the judge's tolerance, as another reader would.
  ShootingSolver::Options options = WithTolerances({}, *again->record.tolerances);
  const Reintegration check =
      ShootingSolver(ShootingProblem::FromCase(c), options)
          .Reintegrate(again->solution.lambda0, again->solution.tf, nullptr, {}, std::nullopt);
  EXPECT_LT(std::max(check.pos_err, check.vel_err), 1e-9);
}

TEST(IndirectFileTest, AFileThatSaysNotConvergedIsNotJudgedAgain) {
  const cr3bp::Case c = Unbounded();
  json_io::Json file = Fixture("10N_verify_indirect_unconstrained.json");
  file["status"] = "not converged";
  file["converged"] = false;
  const RecordedExtremal read = IndirectSolutionFromJson(file, c, "not.json");
  EXPECT_FALSE(JudgedAgain(ShootingProblem::FromCase(c), read, kJudge).has_value());
}

}  // namespace
}  // namespace lt3b::shooting
