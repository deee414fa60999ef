// lt3b ephemeris as a user runs it: bad input is exit 2 with nothing written; a CR3BP extremal is
// re-converged and its file reproduces its end point from its own numbers; export writes it.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "cr3bp/state.h"
#include "ephemeris/epoch.h"
#include "ephemeris/frame.h"
#include "ephemeris/fuel_system.h"
#include "ephemeris/min_time_system.h"
#include "shooting/ephemeris_shooting.h"
#include "tests/run_lt3b.h"

namespace lt3b {
namespace {

using lt3b::testing::ExpectBadInput;
using lt3b::testing::ReadText;
using lt3b::testing::RunLt3b;

const std::string kData = std::string(LT3B_SOURCE_DIR) + "/tests/data/";
// 10 N's N_rev 4 family without the bound (the scan's N_rev 3 guide reached it).
const std::string kNrev4 = kData + "10N_scan_n3_indirect.json";

cr3bp::Vector6 Vector(const json_io::Json& a) {
  cr3bp::Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = a.at(i).get<double>();
  return v;
}

TEST(EphemerisCliTest, BadInputIsExitTwoWithNothingWritten) {
  const std::string out = ::testing::TempDir() + "ephemeris_bad";
  const std::string base = "ephemeris --from " + kNrev4;
  ExpectBadInput(base + " --epoch 2027-01-15",
                 "--epoch: \"2027-01-15\" is not an ISO 8601 date-time "
                 "YYYY-MM-DDThh:mm:ss[.fffffffff] (TDB, no time zone)",
                 out);
  ExpectBadInput(base + " --epoch 2101-01-01T00:00:00",
                 "--epoch: the year must be in [1950, 2100] (the ephemeris's validity: "
                 "eraMoon98's stated interval), got 2101 in \"2101-01-01T00:00:00\"",
                 out);
  // The departure is inside the validity; tf (1.54 TU, 6.7 d) and the table's 1 TU beyond are not.
  ExpectBadInput(base + " --epoch 2100-12-28T00:00:00",
                 "--epoch: the ephemeris table's end, 2101-01-08T06:00:00.000 TDB, lies outside "
                 "the ephemeris's validity, 1950-01-01T00:00:00 to 2100-12-31T23:59:59 TDB "
                 "(eraMoon98's stated interval)",
                 out);
  const std::string approx = kData + "10N_verify_approx.json";
  ExpectBadInput(
      "ephemeris --from " + approx + " --epoch 2027-01-15T00:00:00",
      approx +
          ": kind must be \"indirect\" or \"fuel\" (a CR3BP minimum-time or minimum-fuel "
          "extremal) to be taken to the ephemeris model, got \"approx\"",
      out);
  const std::string bounded = kData + "10N_verify_indirect.json";
  ExpectBadInput("ephemeris --from " + bounded + " --epoch 2027-01-15T00:00:00",
                 bounded +
                     ": touches must be empty: the ephemeris shooting has no altitude bound (use "
                     "the extremal without it, the file's _unconstrained sibling)",
                 out);
}

// A fuel file the fuel runner cannot continue: a smoothed one (an unfinished homotopy) and one
// that is not converged, each named by its field.
TEST(EphemerisCliTest, AFuelFileThatCannotBeContinuedIsExitTwoNamingItsField) {
  const std::string out = ::testing::TempDir() + "ephemeris_fuel_bad";
  json_io::Json fuel = json_io::Parse(ReadText(kData + "10N_fuel.json"), "10N_fuel.json");
  const auto variant = [&](const std::string& name, const std::string& key, json_io::Json value) {
    json_io::Json j = fuel;
    j[key] = std::move(value);
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << json_io::Dump(j);
    return path;
  };
  const std::string smoothed = variant("fuel_smoothed.json", "eps", 0.01);
  ExpectBadInput("ephemeris --from " + smoothed + " --epoch 2027-01-15T00:00:00",
                 smoothed +
                     ": eps must be 0, the bang-bang extremal a converged `lt3b fuel` writes (a "
                     "smoothed one is an unfinished homotopy, which cannot be continued), got 0.01",
                 out);
  const std::string unconverged = variant("fuel_unconverged.json", "converged", false);
  ExpectBadInput("ephemeris --from " + unconverged + " --epoch 2027-01-15T00:00:00",
                 unconverged + ": converged must be true to be taken to the ephemeris",
                 out);
}

// "Converged" is 1e-9 LU and VU on the re-integration; the core's Dormand-Prince at 1e-13 keeps
// its own error below that on this 4-revolution arc (as on the CR3BP's, committed_extremals_test).
constexpr double kConverged = 1e-9;
// The maps' figures as the file prints them: 17 significant digits of km.
constexpr double kPrintedKm = 1e-9;

TEST(EphemerisCliTest, ReconvergesTenNewtonsNrev4AndItsFileReproducesItsEnd) {
  const std::string out = ::testing::TempDir() + "ephemeris_n4";
  std::filesystem::remove_all(out);
  const auto run =
      RunLt3b("ephemeris --from " + kNrev4 + " --epoch 2027-01-15T00:00:00 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.stdout_text;
  const std::string path = out + "/ephemeris.json";
  const json_io::Json j = json_io::Parse(ReadText(path), path);
  ASSERT_TRUE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("kind"), "ephemeris");
  EXPECT_EQ(j.at("frame"), "EME2000");
  EXPECT_EQ(j.at("model").at("eps").get<double>(), 1.0);
  EXPECT_TRUE(std::filesystem::exists(out + "/ephemeris.md"));

  // The file's boundary points are the maps of the case's states (ephemeris/frame.h).
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ephemeris::Epoch epoch = ephemeris::ParseEpoch(j.at("epoch").get<std::string>(), "epoch");
  const double tf = j.at("tf").get<double>();
  const cr3bp::Vector6 departure =
      ephemeris::SynodicMap(epoch, c.mu, c.units, ephemeris::LengthScale::kFixed)
          .ToInertial(c.initial, 0.0);
  const cr3bp::Vector6 arrival =
      ephemeris::SynodicMap(epoch, c.mu, c.units, ephemeris::LengthScale::kPulsating)
          .ToInertial(c.target, tf);
  EXPECT_LT((Vector(j.at("departure_km")) - departure).cwiseAbs().maxCoeff(), kPrintedKm);
  EXPECT_LT((Vector(j.at("arrival_km")) - arrival).cwiseAbs().maxCoeff(), kPrintedKm);

  // Its extremal from its numbers under the other stepper ends there.
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(c, epoch, tf, "epoch");
  indirect::StateCostate y0;
  y0.head<6>() = Vector(j.at("departure"));
  y0[6] = 1.0;
  for (int i = 0; i < 7; ++i) y0[7 + i] = j.at("lambda0").at(i).get<double>();
  cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  o.stepper = cr3bp::StepperKind::kDopri5;
  const ephemeris::EphemerisMinTimeSystem system(c.engine(), problem.model, 1.0, 1.0);
  const indirect::Propagation end =
      ephemeris::EphemerisPropagator(system, o, c.units.lu_km).Propagate(y0, 0.0, tf);
  ASSERT_EQ(end.status, cr3bp::PropagationStatus::kReachedEnd);
  const cr3bp::Vector6 arrival_normalised = Vector(j.at("arrival"));
  EXPECT_LT((end.final_state.head<3>() - arrival_normalised.head<3>()).norm(), kConverged);
  EXPECT_LT((end.final_state.segment<3>(3) - arrival_normalised.tail<3>()).norm(), kConverged);
  EXPECT_NEAR(end.final_state[6], 1.0 - j.at("m_p").get<double>(), kConverged);

  // export: its first state the departure, its last the arrival within the end point's error.
  const std::string oem = out + "/transfer.oem";
  const auto exported =
      RunLt3b("export --from " + path + " --epoch 2027-01-15T00:00:00 --format oem --out " + oem);
  ASSERT_EQ(exported.exit_code, 0) << exported.stderr_text;
  std::istringstream lines(ReadText(oem));
  std::string line, first, last;
  while (std::getline(lines, line)) {
    if (line.rfind("20", 0) != 0) continue;  // data lines start with their epoch
    if (first.empty()) first = line;
    last = line;
  }
  const auto state_of = [](const std::string& data) {
    std::istringstream in(data);
    std::string when;
    cr3bp::Vector6 v;
    in >> when;
    for (int i = 0; i < 6; ++i) in >> v[i];
    return v;
  };
  EXPECT_LT((state_of(first) - departure).cwiseAbs().maxCoeff(), kPrintedKm);
  EXPECT_LT((state_of(last).head<3>() - arrival.head<3>()).norm(), kConverged * c.units.lu_km);
  ExpectBadInput("export --from " + path + " --epoch 2027-01-16T00:00:00 --format oem --out " +
                     out + "/other.oem",
                 "--epoch: an ephemeris file departs at its own epoch, 2027-01-15T00:00:00.000, "
                 "not at 2027-01-16T00:00:00.000000");
  EXPECT_FALSE(std::filesystem::exists(out + "/other.oem"));
}

// The fuel rule: the re-integration within 1e-8 LU, VU and of lm(tf) = 0 (fuel.json's); the
// other stepper at 1e-13 keeps its own error below it on this 5-revolution arc with 12 switches
// (scipy's DOP853 at 2.3e-14 ends within 2.6e-10 LU and 8.7e-10 VU of it: docs/ephemeris).
constexpr double kFuelRule = 1e-8;

TEST(EphemerisCliTest, ReconvergesTenNewtonsFuelExtremalAndItsFileReproducesItsEnd) {
  const std::string out = ::testing::TempDir() + "ephemeris_fuel";
  std::filesystem::remove_all(out);
  const std::string from = kData + "10N_fuel.json";
  const auto run =
      RunLt3b("ephemeris --from " + from + " --epoch 2027-01-15T00:00:00 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.stdout_text;
  const std::string path = out + "/ephemeris.json";
  const json_io::Json j = json_io::Parse(ReadText(path), path);
  const json_io::Json cr3bp = json_io::Parse(ReadText(from), from);
  ASSERT_TRUE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("kind"), "ephemeris_fuel");
  EXPECT_EQ(j.at("smoothing").get<double>(), 0.0);
  EXPECT_EQ(j.at("tf").get<double>(), cr3bp.at("tf").get<double>());
  EXPECT_EQ(j.at("cr3bp").at("switches").get<int>(), static_cast<int>(cr3bp.at("switches").size()));

  // Its extremal from its numbers under the other stepper, with the sign rule, ends there with
  // the file's switches.
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ephemeris::Epoch epoch = ephemeris::ParseEpoch(j.at("epoch").get<std::string>(), "epoch");
  const double tf = j.at("tf").get<double>();
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(c, epoch, tf, "epoch");
  indirect::StateCostate y0;
  y0.head<6>() = Vector(j.at("departure"));
  y0[6] = 1.0;
  for (int i = 0; i < 7; ++i) y0[7 + i] = j.at("lambda0").at(i).get<double>();
  cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-13);
  o.stepper = cr3bp::StepperKind::kDopri5;
  const indirect::FuelPropagation end =
      ephemeris::EphemerisFuelPropagator(
          ephemeris::EphemerisFuelSystem(c.engine(), problem.model, 1.0, 0.0), o, c.units.lu_km)
          .Propagate(y0, 0.0, tf, false);
  ASSERT_TRUE(end.ok()) << end.detail;
  EXPECT_EQ(end.switches.size(), j.at("switches").size());
  const cr3bp::Vector6 arrival = Vector(j.at("arrival"));
  EXPECT_LT((end.final_state.head<3>() - arrival.head<3>()).norm(), kFuelRule);
  EXPECT_LT((end.final_state.segment<3>(3) - arrival.tail<3>()).norm(), kFuelRule);
  EXPECT_LT(std::abs(end.final_state[indirect::kLm]), kFuelRule);
  EXPECT_NEAR(end.final_state[6], 1.0 - j.at("m_p").get<double>(), kFuelRule);
}

}  // namespace
}  // namespace lt3b
