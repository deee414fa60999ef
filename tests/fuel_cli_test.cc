// lt3b fuel's bad input: one line on stderr naming the field, exit 2, nothing written.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/run_lt3b.h"

namespace {

const std::string kFrom =
    std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";

void ExpectBadInput(const std::string& arguments, const std::string& message) {
  const std::string out = testing::TempDir() + "lt3b_fuel_cli_out_" +
                          testing::UnitTest::GetInstance()->current_test_info()->name();
  lt3b::testing::ExpectBadInput("fuel --case 10N " + arguments, message, out);
}

TEST(FuelCliTest, TfRatioBelowOneIsBadInput) {
  ExpectBadInput("--from " + kFrom + " --tf-ratio 0.9",
                 "--tf-ratio must be >= 1 (no transfer is faster than the minimum time), got 0.9");
}

TEST(FuelCliTest, NonFiniteTfRatioIsBadInput) {
  ExpectBadInput("--from " + kFrom + " --tf-ratio nan",
                 "--tf-ratio must be a finite number, got 'nan'");
  ExpectBadInput("--from " + kFrom + " --tf-ratio inf",
                 "--tf-ratio must be a finite number, got 'inf'");
}

TEST(FuelCliTest, AFileOfAnotherCaseIsBadInput) {
  const std::string other = std::string(LT3B_SOURCE_DIR) + "/tests/data/5N_verify_indirect.json";
  ExpectBadInput("--from " + other + " --tf-ratio 1.1", other + ": engine does not match case 10N");
}

// The fuel problem has no altitude bound: an extremal with touches is not its start.
TEST(FuelCliTest, AnExtremalWithTouchesOfTheBoundIsBadInput) {
  const std::string constrained =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect.json";
  ExpectBadInput("--from " + constrained + " --tf-ratio 1.1",
                 constrained +
                     ": touches: the minimum-time extremal touches the altitude bound, and the "
                     "fuel problem has no bound; give the family's unconstrained extremal "
                     "(verify's indirect_unconstrained.json or scan's "
                     "scan_nN_indirect_unconstrained.json)");
}

TEST(FuelCliTest, TfBelowTheMinimumTimeIsBadInput) {
  ExpectBadInput("--from " + kFrom + " --tf 1.6",
                 "--tf must be >= the family's minimum time 1.63737321 TU (7.1195 days), got 1.6");
  // 1.63737321 TU of 375676.967 s each: 7.1195 days.
  ExpectBadInput(
      "--from " + kFrom + " --tf-days 7.1",
      "--tf-days must be >= the family's minimum time 1.63737321 TU (7.1195 days), got 7.1");
  ExpectBadInput("--from " + kFrom + " --tf-days 0", "--tf-days must be > 0, got 0");
  ExpectBadInput("--from " + kFrom + " --tf-days -3", "--tf-days must be > 0, got -3");
}

TEST(FuelCliTest, OneStartIsAsked) {
  ExpectBadInput("--from " + kFrom + " --ladder " + testing::TempDir() + " --tf-days 9",
                 "--from and --ladder both name the start: give one");
  ExpectBadInput("--ladder " + testing::TempDir() + " --sweep 1.1..1.2",
                 "--sweep follows one family: give it as --from, not --ladder");
}

TEST(FuelCliTest, ExactlyOneFlightTimeIsAsked) {
  ExpectBadInput("--from " + kFrom,
                 "fuel needs exactly one of --tf-ratio, --tf, --tf-days and --sweep");
  ExpectBadInput("--from " + kFrom + " --sweep 1.2..1.1",
                 "--sweep must be A..B with 1 <= A < B, got 1.2..1.1");
}

}  // namespace
