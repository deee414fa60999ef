// cr3bp::RunHalo and the halo file: written, read back and characterised again from its numbers.

#include "cr3bp/halo_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::cr3bp {
namespace {

TEST(HaloRunTest, TheFileReadBackIsTheSameOrbit) {
  const HaloRun run = RunHalo(BuiltinCase("10N"), HaloRunOptions{});
  ASSERT_TRUE(run.IsSolutionUsable()) << run.failure;
  const std::string text = json_io::Dump(ToJson(run));
  const HaloOrbit orbit = HaloOrbitFromJson(json_io::Parse(text, "halo.json"), "halo.json");
  EXPECT_EQ(orbit.initial(), run.correction.orbit.initial());
  EXPECT_EQ(orbit.period(), run.correction.orbit.period());
  // Characterised again by the same propagation from the same numbers: the same monodromy.
  EXPECT_NEAR(orbit.stability_index(),
              run.correction.orbit.stability_index(),
              1e-9 * run.correction.orbit.stability_index());
  EXPECT_LT(orbit.return_error().lpNorm<Eigen::Infinity>(), 1e-10);
  // The Jacobi constant from the state alone.
  EXPECT_EQ(orbit.jacobi(), run.correction.orbit.jacobi());
}

TEST(HaloRunTest, AMalformedFileNamesItsField) {
  const HaloRun run = RunHalo(BuiltinCase("10N"), HaloRunOptions{});
  ASSERT_TRUE(run.IsSolutionUsable()) << run.failure;
  const json_io::Json good = ToJson(run);
  const auto expect = [](json_io::Json j, const std::string& message) {
    try {
      HaloOrbitFromJson(j, "h.json");
      ADD_FAILURE() << "no error, expected " << message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  json_io::Json j = good;
  j["kind"] = "indirect";
  expect(j, "h.json: kind must be \"halo\", got \"indirect\"");
  j = good;
  j["initial"][1] = 1e-3;
  expect(j, "h.json: initial must be a y = 0 crossing [x, 0, z, 0, vy, 0]");
  j = good;
  j["period"] = -1.0;
  expect(j, "h.json: period must be positive, got -1");
  j = good;
  j["mu"] = 0.7;
  expect(j, "h.json: mu must be in (0, 0.5], got 0.7");
}

TEST(HaloRunTest, SettingsOutOfRangeNameTheirField) {
  HaloRunOptions o;
  o.mu = 0.0;
  o.mu_field = "--mu";
  EXPECT_THROW(RunHalo(BuiltinCase("10N"), o), InputError);
  o = HaloRunOptions{};
  o.az_km = 1e7;
  try {
    RunHalo(BuiltinCase("10N"), o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("az_km must be in [", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace lt3b::cr3bp
