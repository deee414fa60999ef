// Bad input below the command line: the readers of files and JSON fields that every
// subcommand shares. The command-line classes, with their exit code, are in cli_test.cc.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"

namespace lt3b {
namespace {

template <typename Call>
void ExpectInputError(Call call, const std::string& message) {
  try {
    call();
    ADD_FAILURE() << "accepted, expected: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

// A minimal 10 N indirect file: the header as shooting::ToJson writes it and the keys the reader
// needs, from the committed unconstrained 10 N extremal.
nlohmann::json IndirectFile(const cr3bp::Case& c) {
  const std::string path =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";
  const nlohmann::json committed = json_io::Parse(ReadFile(path), path);
  nlohmann::json j = json_io::SolutionHeader("indirect", c);
  for (const char* key : {"tf", "n_rev", "converged", "status", "lambda0"}) {
    j[key] = committed.at(key);
  }
  return j;
}

void ExpectIndirectRejected(const std::function<void(nlohmann::json&)>& edit,
                            const std::string& message) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  nlohmann::json j = IndirectFile(c);
  edit(j);
  ExpectInputError([&] { shooting::IndirectSolutionFromJson(j, c, "i.json"); }, message);
}

TEST(BadInputTest, IndirectFileAsWrittenIsAccepted) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const shooting::RecordedExtremal file =
      shooting::IndirectSolutionFromJson(IndirectFile(c), c, "i.json");
  EXPECT_NEAR(file.solution.tf, 1.637, 5e-4);
  EXPECT_EQ(file.solution.reintegration.n_rev, 5);
  EXPECT_TRUE(file.solution.converged);
}

TEST(BadInputTest, IndirectTimeBeyondThePropellantIsRejected) {
  // c / tmax = 28.751961 / 2.4476474 = 11.7468 TU for 10 N (METHOD.md §1).
  ExpectIndirectRejected([](auto& j) { j["tf"] = 11.75; },
                         "i.json: tf must be < 11.7468 TU, when the propellant of case 10N runs "
                         "out (c/tmax), got 11.75");
}

TEST(BadInputTest, IndirectNrevBelowAnIntIsRejected) {
  ExpectIndirectRejected([](auto& j) { j["n_rev"] = -3000000000LL; },
                         "i.json: n_rev must be an integer in [-2147483648, 2147483647], got "
                         "-3000000000");
}

TEST(BadInputTest, IndirectCostateWithNullIsRejected) {
  ExpectIndirectRejected([](auto& j) { j["lambda0"][2] = nullptr; },
                         "i.json: lambda0 must be an array of numbers");
}

TEST(BadInputTest, IndirectConvergedAsStringIsRejected) {
  ExpectIndirectRejected([](auto& j) { j["converged"] = "yes"; },
                         "i.json: converged must be true or false");
}

// converged is the status said again; a file where the two disagree states two results.
TEST(BadInputTest, IndirectConvergedAgainstItsStatusIsRejected) {
  ExpectIndirectRejected([](auto& j) { j["status"] = "timed out"; },
                         "i.json: converged must be false with status 'timed out'");
}

TEST(BadInputTest, IndirectUnknownStatusIsRejected) {
  ExpectIndirectRejected([](auto& j) { j["status"] = "done"; },
                         "i.json: status is no shooting status: 'done'");
}

// The 2 N spacecraft lasts c/tmax = 58.73 TU at full thrust; a box reaching past it is a typo.
TEST(BadInputTest, CaseTimesBeyondThePropellantAreRejected) {
  cr3bp::Case c = cr3bp::BuiltinCase("2N");
  c.approx.tf_bounds = {3.0, 60.0};
  ExpectInputError([&] { cr3bp::ParseCaseToml(cr3bp::CaseToToml(c), "2N.toml"); },
                   "2N.toml: approx.tf_bounds must end before the propellant runs out at c/tmax "
                   "= 58.7339 TU, got [3, 60]");
}

TEST(BadInputTest, RunawayFileIsRejected) {
  const std::string path = testing::TempDir() + "lt3b_bad_input_large.json";
  std::ofstream(path) << "{}";
  std::filesystem::resize_file(path, kMaxInputBytes + 1);  // sparse: no disk used
  ExpectInputError([&] { ReadFile(path); },
                   "cannot read " + path + ": larger than 64 MiB, not an lt3b input file");
  std::filesystem::remove(path);
}

TEST(BadInputTest, DeeplyNestedJsonIsParsedWithoutOverflow) {
  // nlohmann's parser and destructor are iterative; a recursive one would overflow the stack.
  const std::string text = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_TRUE(json_io::Parse(text, "deep.json").is_array());
}

// A path from the command line may be any bytes; Dump must not throw nlohmann's type_error 316.
TEST(BadInputTest, DumpReplacesInvalidUtf8) {
  const nlohmann::json j = {{"source", std::string("approx\xff.json")}};
  EXPECT_EQ(json_io::Dump(j), "{\n  \"source\": \"approx\xEF\xBF\xBD.json\"\n}\n");
}

}  // namespace
}  // namespace lt3b
