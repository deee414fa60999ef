// lt3b export --format oem (validation/oem_export.h): the file read back by a KVN parser of this
// test's own, which checks the grammar of CCSDS 502.0-B-2's OEM (keywords present and in order,
// comments only where the standard allows them), the times, the units and the velocities against
// the positions; the first state against the map of the case's departure; and the bad input.

#include "validation/oem_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "cr3bp/units.h"
#include "ephemeris/epoch.h"
#include "ephemeris/frame.h"
#include "shooting/solution_io.h"
#include "tests/run_lt3b.h"

namespace lt3b::validation {
namespace {

using cr3bp::Vector6;

struct DataLine {
  std::string epoch;
  Vector6 state = Vector6::Zero();
};

// An OEM as the parser read it; errors lists every departure from the grammar.
struct Oem {
  std::map<std::string, std::string> values;  // header and metadata keywords
  std::vector<std::string> data_comments;
  std::vector<DataLine> lines;
  std::vector<std::string> errors;
};

// One segment of an OEM 2.0 in KVN: the header (CCSDS_OEM_VERS first, then comments, then
// CREATION_DATE and ORIGINATOR), META_START, comments, the metadata keywords in the standard's
// order (the optional ones where they may stand), META_STOP, comments, then data lines of an
// epoch and six numbers. Blank lines are allowed anywhere; a comment anywhere else, a keyword out
// of order, missing or repeated, or a data line of another shape is an error.
Oem ParseOem(const std::string& text) {
  Oem oem;
  enum class Part { kVersion, kHeader, kBeforeMeta, kMeta, kData } part = Part::kVersion;
  const std::vector<std::string> header = {"CREATION_DATE", "ORIGINATOR"};
  const std::vector<std::pair<std::string, bool>> metadata = {{"OBJECT_NAME", true},
                                                              {"OBJECT_ID", true},
                                                              {"CENTER_NAME", true},
                                                              {"REF_FRAME", true},
                                                              {"REF_FRAME_EPOCH", false},
                                                              {"TIME_SYSTEM", true},
                                                              {"START_TIME", true},
                                                              {"USEABLE_START_TIME", false},
                                                              {"USEABLE_STOP_TIME", false},
                                                              {"STOP_TIME", true},
                                                              {"INTERPOLATION", false},
                                                              {"INTERPOLATION_DEGREE", false}};
  std::size_t next_header = 0, next_meta = 0;
  bool comments_allowed = false;
  const std::regex kKeyValue(R"(([A-Z_]+) = (\S.*))");
  const std::regex kEpoch(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}(\.\d+)?)");
  std::istringstream in(text);
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& what) {
    oem.errors.push_back("line " + std::to_string(number) + ": " + what + ": " + line);
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(' ') == std::string::npos) continue;
    if (line.rfind("COMMENT", 0) == 0) {
      if (!comments_allowed) fail("a comment where the standard allows none");
      if (part == Part::kData) oem.data_comments.push_back(line.substr(8));
      continue;
    }
    std::smatch m;
    if (part == Part::kVersion) {
      if (line != "CCSDS_OEM_VERS = 2.0") fail("not the version line");
      part = Part::kHeader;
      comments_allowed = true;
      continue;
    }
    if (part == Part::kHeader) {
      if (!std::regex_match(line, m, kKeyValue) || next_header == header.size() ||
          m[1] != header[next_header]) {
        fail("expected " + (next_header < header.size() ? header[next_header] : "META_START"));
        continue;
      }
      oem.values[m[1]] = m[2];
      comments_allowed = false;
      if (++next_header == header.size()) part = Part::kBeforeMeta;
      continue;
    }
    if (part == Part::kBeforeMeta) {
      if (line != "META_START") fail("expected META_START");
      part = Part::kMeta;
      comments_allowed = true;
      continue;
    }
    if (part == Part::kMeta) {
      if (line == "META_STOP") {
        for (; next_meta < metadata.size(); ++next_meta) {
          if (metadata[next_meta].second) fail("missing " + metadata[next_meta].first);
        }
        part = Part::kData;
        comments_allowed = true;
        continue;
      }
      comments_allowed = false;
      if (!std::regex_match(line, m, kKeyValue)) {
        fail("not KEYWORD = value");
        continue;
      }
      while (next_meta < metadata.size() && metadata[next_meta].first != m[1]) {
        if (metadata[next_meta].second) fail("missing " + metadata[next_meta].first);
        ++next_meta;
      }
      if (next_meta == metadata.size()) {
        fail("unknown, repeated or out of order");
        continue;
      }
      oem.values[m[1]] = m[2];
      ++next_meta;
      continue;
    }
    comments_allowed = false;
    std::istringstream fields(line);
    DataLine data;
    fields >> data.epoch;
    for (int i = 0; i < 6; ++i) fields >> data.state[i];
    std::string rest;
    if (!std::regex_match(data.epoch, kEpoch) || fields.fail() || (fields >> rest)) {
      fail("not an epoch and six numbers");
      continue;
    }
    oem.lines.push_back(data);
  }
  if (part != Part::kData) oem.errors.push_back("ended before the data");
  return oem;
}

TEST(OemParserTest, FindsTheGrammarsErrors) {
  const std::string good =
      "CCSDS_OEM_VERS = 2.0\nCOMMENT c\nCREATION_DATE = 2026-12-24T00:00:00\nORIGINATOR = x\n\n"
      "META_START\nCOMMENT c\nOBJECT_NAME = a\nOBJECT_ID = b\nCENTER_NAME = EARTH\n"
      "REF_FRAME = EME2000\nTIME_SYSTEM = TDB\nSTART_TIME = 2027-01-15T00:00:00\n"
      "STOP_TIME = 2027-01-15T00:01:00\nMETA_STOP\nCOMMENT c\n"
      "2027-01-15T00:00:00 1 2 3 4 5 6\n2027-01-15T00:01:00 1 2 3 4 5 6\n";
  EXPECT_TRUE(ParseOem(good).errors.empty());
  EXPECT_EQ(ParseOem(good).lines.size(), 2u);
  // The first error of each edit names the line the edit broke.
  const auto first_error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    const std::vector<std::string> errors = ParseOem(text).errors;
    return errors.empty() ? std::string("none") : errors.front();
  };
  EXPECT_EQ(first_error("CCSDS_OEM_VERS = 2.0", "CCSDS_OEM_VERS = 1.0"),
            "line 1: not the version line: CCSDS_OEM_VERS = 1.0");
  EXPECT_EQ(first_error("OBJECT_ID = b\n", ""), "line 9: missing OBJECT_ID: CENTER_NAME = EARTH");
  EXPECT_EQ(first_error("OBJECT_NAME = a\nOBJECT_ID = b\n", "OBJECT_ID = b\nOBJECT_NAME = a\n"),
            "line 8: missing OBJECT_NAME: OBJECT_ID = b");
  EXPECT_EQ(first_error("1 2 3 4 5 6\n2027", "1 2 3 4 5 6\nCOMMENT late\n2027"),
            "line 18: a comment where the standard allows none: COMMENT late");
  EXPECT_EQ(first_error("ORIGINATOR = x\n", "ORIGINATOR = x\nCOMMENT late\n"),
            "line 5: a comment where the standard allows none: COMMENT late");
  EXPECT_EQ(first_error("4 5 6\n2027", "4 5\n2027"),
            "line 17: not an epoch and six numbers: 2027-01-15T00:00:00 1 2 3 4 5");
  EXPECT_EQ(first_error("META_STOP\n", ""),
            "line 15: a comment where the standard allows none: COMMENT c");
}

double SecondsBetween(const std::string& a, const std::string& b) {
  return ephemeris::ParseEpoch(b, "b").SecondsSince(ephemeris::ParseEpoch(a, "a"));
}

ephemeris::Epoch TestEpoch() { return ephemeris::ParseEpoch("2027-01-15T00:00:00", "epoch"); }

struct Exported {
  Oem oem;
  std::string text;
};

Exported Export(const std::string& from, const std::string& epoch, double step_s) {
  // Named after the test too: ctest -j runs the tests of one executable side by side.
  const std::string out = ::testing::TempDir() +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                          epoch.substr(0, 10) + ".oem";
  const lt3b::testing::Lt3bRun run = lt3b::testing::RunLt3b(
      "export --from " + std::string(LT3B_SOURCE_DIR) + "/" + from + " --epoch " + epoch +
      " --format oem --out " + out + " --step-s " + ShortestDecimal(step_s));
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  std::printf("%s", run.stdout_text.c_str());
  Exported e;
  e.text = lt3b::testing::ReadText(out);
  e.oem = ParseOem(e.text);
  return e;
}

// The step of the test's exports: short enough for the velocity check below.
constexpr double kStepS = 60.0;
// The 16 printed digits of a data value: 5e-16 of it, and the map's own round-off.
constexpr double kPrinted = 2e-15;
// The fourth-order central difference of positions 60 s apart against the velocities. Its
// truncation is h^4 |r^(5)| / 30, largest at the lowest perigee, on the altitude bound: the
// two-body orbit through it (6578 km, 10.21 km/s; GM = 398600.4418 km^3/s^2) has |r^(5)| up to
// 1.50e-10 km/s^5 there (a DOP853 integration at 1e-13 and a fifth difference, done by hand
// outside the suite), so 6.5e-5 km/s. Twice that covers the series' next terms, the thrust and
// the Moon; the samples' own error (SampleEveryTest) is a thousandth of it.
constexpr double kVelocityConsistency = 2 * 6.5e-5;  // km/s

TEST(OemExportTest, TenNewtonIndirectAtTwoEpochsConformsAndStartsAtTheMappedDeparture) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect.json";
  const double tf = json_io::Parse(ReadFile(path), path).at("tf").get<double>();
  std::vector<Vector6> departures;
  for (const std::string epoch : {"2027-01-15T00:00:00", "2031-06-03T12:00:00"}) {
    SCOPED_TRACE(epoch);
    const Exported e = Export("tests/data/10N_verify_indirect.json", epoch, kStepS);
    const Oem& oem = e.oem;
    for (const std::string& error : oem.errors) ADD_FAILURE() << error;
    ASSERT_GE(oem.lines.size(), 5u);
    EXPECT_EQ(oem.values.at("ORIGINATOR"), "lt3b");
    EXPECT_EQ(oem.values.at("CENTER_NAME"), "EARTH");
    EXPECT_EQ(oem.values.at("REF_FRAME"), "EME2000");
    EXPECT_EQ(oem.values.at("TIME_SYSTEM"), "TDB");
    EXPECT_EQ(oem.values.at("INTERPOLATION"), "HERMITE");
    EXPECT_EQ(oem.values.at("INTERPOLATION_DEGREE"), "7");
    EXPECT_TRUE(std::regex_match(oem.values.at("CREATION_DATE"),
                                 std::regex(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2})")));

    // Times: from the epoch, every step, the end at tf; microseconds are printed.
    constexpr double kPrintedTime = 1e-6;
    EXPECT_EQ(oem.values.at("START_TIME"), oem.lines.front().epoch);
    EXPECT_EQ(oem.values.at("STOP_TIME"), oem.lines.back().epoch);
    EXPECT_NEAR(SecondsBetween(epoch, oem.lines.front().epoch), 0.0, kPrintedTime);
    EXPECT_NEAR(SecondsBetween(epoch, oem.lines.back().epoch), tf * c.units.tu_s, kPrintedTime);
    for (std::size_t i = 1; i < oem.lines.size(); ++i) {
      const double dt = SecondsBetween(oem.lines[i - 1].epoch, oem.lines[i].epoch);
      ASSERT_GT(dt, 0.0) << i;
      if (i + 1 < oem.lines.size()) {
        ASSERT_NEAR(dt, kStepS, kPrintedTime) << i;
      }
      ASSERT_LE(dt, kStepS + kPrintedTime) << i;
    }

    // Units: km and km/s put the state between the Earth's surface and twice the Moon's
    // distance, slower than the escape speed at the perigee (10.9 km/s at 6778 km); metres, LU
    // or km/day would not.
    for (const DataLine& d : oem.lines) {
      ASSERT_GT(d.state.head<3>().norm(), cr3bp::kEarthRadiusKm) << d.epoch;
      ASSERT_LT(d.state.head<3>().norm(), 2 * 406720.0) << d.epoch;
      ASSERT_LT(d.state.tail<3>().norm(), 10.9) << d.epoch;
    }

    // Velocities against positions (uniform spacing: all but the end point).
    double worst = 0.0;
    for (std::size_t i = 2; i + 3 < oem.lines.size(); ++i) {
      const auto r = [&](int k) { return oem.lines[i + k].state.head<3>(); };
      const Eigen::Vector3d rate = (8.0 * (r(1) - r(-1)) - (r(2) - r(-2))) / (12.0 * kStepS);
      worst = std::max(worst, (rate - oem.lines[i].state.tail<3>()).cwiseAbs().maxCoeff());
    }
    std::printf("velocity vs position differences: largest %.3e km/s\n", worst);
    EXPECT_LT(worst, kVelocityConsistency);

    // The first state is the departure through the fixed-length map at the epoch.
    const ephemeris::SynodicMap map(
        ephemeris::ParseEpoch(epoch, "epoch"), c.mu, c.units, ephemeris::LengthScale::kFixed);
    const Vector6 departure = map.ToInertial(c.initial, 0.0);
    const Vector6& first = oem.lines.front().state;
    EXPECT_LT((first.head<3>() - departure.head<3>()).norm(),
              kPrinted * departure.head<3>().norm());
    EXPECT_LT((first.tail<3>() - departure.tail<3>()).norm(),
              kPrinted * departure.tail<3>().norm());
    departures.push_back(first);

    // One comment per data line at the start of the data: its epoch, the mass falling from M0 to
    // M0 (1 - m_p), full thrust and a unit direction.
    ASSERT_EQ(oem.data_comments.size(), oem.lines.size() + 1);  // and the table's heading
    for (std::size_t i = 0; i < oem.lines.size(); ++i) {
      std::istringstream row(oem.data_comments[i + 1]);
      std::string when;
      double mass = 0.0, thrust = 0.0;
      Eigen::Vector3d u;
      row >> when >> mass >> thrust >> u[0] >> u[1] >> u[2];
      ASSERT_EQ(when, oem.lines[i].epoch);
      ASSERT_NEAR(u.norm(), 1.0, 1e-8) << when;  // 9 printed decimals
      ASSERT_EQ(thrust, c.spacecraft.thrust_n);
      const double t = SecondsBetween(epoch, when) / c.units.tu_s;
      ASSERT_NEAR(mass, c.spacecraft.mass_kg * (1.0 - c.engine().MassFlow() * t), 1e-6) << when;
    }
  }
  // Another epoch, another sky: the Moon's direction has moved, and the departure with it.
  EXPECT_GT((departures[0].head<3>() - departures[1].head<3>()).norm(), 1000.0);
  EXPECT_NEAR(departures[0].head<3>().norm(), departures[1].head<3>().norm(), 1e-8);
}

// The Hermite interpolant through the states of lines (positions and their velocities, degree
// 2 n - 1 for n lines) at seconds t after lines.front(), by Newton's divided differences on the
// doubled nodes.
Eigen::Vector3d HermitePosition(const std::vector<DataLine>& lines, double t) {
  const std::size_t m = 2 * lines.size();
  std::vector<double> z(m);
  std::vector<std::vector<Eigen::Vector3d>> q(m, std::vector<Eigen::Vector3d>(m));
  for (std::size_t i = 0; i < m; ++i) {
    z[i] = SecondsBetween(lines.front().epoch, lines[i / 2].epoch);
    q[i][0] = lines[i / 2].state.head<3>();
  }
  for (std::size_t i = 1; i < m; ++i) {
    q[i][1] = i % 2 == 1 ? Eigen::Vector3d(lines[i / 2].state.tail<3>())
                         : Eigen::Vector3d((q[i][0] - q[i - 1][0]) / (z[i] - z[i - 1]));
  }
  for (std::size_t j = 2; j < m; ++j) {
    for (std::size_t i = j; i < m; ++i) {
      q[i][j] = (q[i][j - 1] - q[i - 1][j - 1]) / (z[i] - z[i - j]);
    }
  }
  Eigen::Vector3d p = q[m - 1][m - 1];
  for (std::size_t k = m - 1; k-- > 0;) p = (p * (t - z[k]) + q[k][k]).eval();
  return p;
}

// What the metadata tells a reader: HERMITE of degree 7, four states at a time. At the default
// step (120 s) it must reproduce the states of a 60 s export to 0.1 m, so that a reader's
// interpolation adds nothing beside the sky's own errors (eraMoon98: 6.1 km RMS).
TEST(OemExportTest, StatedInterpolationAtTheDefaultStepReproducesAFinerExport) {
  const Exported fine = Export("tests/data/10N_verify_indirect.json", "2027-01-15T00:00:00", 60.0);
  const Exported coarse =
      Export("tests/data/10N_verify_indirect.json", "2027-01-15T00:00:00", OemOptions{}.step_s);
  ASSERT_EQ(OemOptions{}.step_s, 120.0);
  const std::vector<DataLine>& f = fine.oem.lines;
  const std::vector<DataLine>& c = coarse.oem.lines;
  ASSERT_GT(c.size(), 8u);
  double worst = 0.0;
  // Between c[k] and c[k + 1] (uniform: all but the last interval), from c[k - 1 .. k + 2].
  for (std::size_t k = 1; k + 3 < c.size(); ++k) {
    const std::vector<DataLine> window(c.begin() + k - 1, c.begin() + k + 3);
    const DataLine& between = f[2 * k + 1];
    const Eigen::Vector3d p =
        HermitePosition(window, SecondsBetween(window.front().epoch, between.epoch));
    worst = std::max(worst, (p - between.state.head<3>()).norm());
  }
  std::printf(
      "HERMITE 7 at %.0f s: largest miss of the 60 s states %.3e km\n", OemOptions{}.step_s, worst);
  EXPECT_LT(worst, 1e-4);
}

// An approx file is re-integrated from its law by its reader and exported the same way.
TEST(OemExportTest, TenNewtonApproxStartsAtTheMappedDeparture) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_approx.json";
  const double tf = json_io::Parse(ReadFile(path), path).at("tf").get<double>();
  const Exported e = Export("tests/data/10N_verify_approx.json", "2027-01-15T00:00:00", 600.0);
  for (const std::string& error : e.oem.errors) ADD_FAILURE() << error;
  ASSERT_FALSE(e.oem.lines.empty());
  EXPECT_EQ(e.oem.values.at("OBJECT_NAME"), "10N approx transfer");
  EXPECT_NEAR(
      SecondsBetween("2027-01-15T00:00:00", e.oem.lines.back().epoch), tf * c.units.tu_s, 1e-6);
  const Vector6 departure =
      ephemeris::SynodicMap(TestEpoch(), c.mu, c.units, ephemeris::LengthScale::kFixed)
          .ToInertial(c.initial, 0.0);
  EXPECT_LT((e.oem.lines.front().state - departure).cwiseAbs().maxCoeff(),
            kPrinted * departure.head<3>().norm());
}

// A minimum-fuel export against the file's own switch list: the throttle of each line is the
// switching rule's between the listed switches (full thrust or none), and the mass falls by
// (tmax / c) t over the burns alone, a closed form; velocities agree with positions away from
// the switches (where the acceleration jumps by the thrust's); it starts at start and ends at end
// within the file's end-point error.
void ExpectFuelExportFollowsItsSwitches(const Exported& e,
                                        const std::string& path,
                                        const std::string& epoch,
                                        const Vector6& start,
                                        const Vector6& end,
                                        double end_km) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const nlohmann::json j = json_io::Parse(ReadFile(path), path);
  for (const std::string& error : e.oem.errors) ADD_FAILURE() << error;
  ASSERT_GE(e.oem.lines.size(), 5u);
  struct Switch {
    double t;
    bool to_on;
  };
  std::vector<Switch> switches;
  for (const nlohmann::json& w : j.at("switches")) {
    switches.push_back({w.at("t").get<double>(), w.at("to") == "on"});
  }
  ASSERT_FALSE(switches.empty());
  // On before the first switch iff it turns the engine off.
  const auto on_at = [&](double t) {
    bool on = !switches.front().to_on;
    for (const Switch& w : switches) {
      if (w.t <= t) on = w.to_on;
    }
    return on;
  };
  const auto burned_by = [&](double t) {  // TU of full thrust over [0, t]
    double burned = 0.0, from = 0.0;
    bool on = !switches.front().to_on;
    for (const Switch& w : switches) {
      if (w.t >= t) break;
      if (on) burned += w.t - from;
      from = w.t;
      on = w.to_on;
    }
    return burned + (on ? t - from : 0.0);
  };
  const auto near_switch = [&](double t, double margin) {
    for (const Switch& w : switches) {
      if (std::abs(w.t - t) < margin) return true;
    }
    return false;
  };
  const double step_tu = kStepS / c.units.tu_s;
  ASSERT_EQ(e.oem.data_comments.size(), e.oem.lines.size() + 1);
  int on_lines = 0;
  for (std::size_t i = 0; i < e.oem.lines.size(); ++i) {
    std::istringstream row(e.oem.data_comments[i + 1]);
    std::string when;
    double mass = 0.0, thrust = 0.0;
    row >> when >> mass >> thrust;
    const double t = SecondsBetween(epoch, when) / c.units.tu_s;
    if (near_switch(t, 1e-9)) continue;
    const bool on = on_at(t);
    on_lines += on;
    ASSERT_EQ(thrust, on ? c.spacecraft.thrust_n : 0.0) << when;
    ASSERT_NEAR(mass, c.spacecraft.mass_kg * (1.0 - c.engine().MassFlow() * burned_by(t)), 2e-6)
        << when;
  }
  EXPECT_GT(on_lines, 0);
  EXPECT_LT(on_lines, static_cast<int>(e.oem.lines.size()));

  double worst = 0.0;
  for (std::size_t i = 2; i + 3 < e.oem.lines.size(); ++i) {
    const double t = SecondsBetween(epoch, e.oem.lines[i].epoch) / c.units.tu_s;
    if (near_switch(t, 2.5 * step_tu)) continue;
    const auto r = [&](int k) { return e.oem.lines[i + k].state.head<3>(); };
    const Eigen::Vector3d rate = (8.0 * (r(1) - r(-1)) - (r(2) - r(-2))) / (12.0 * kStepS);
    worst = std::max(worst, (rate - e.oem.lines[i].state.tail<3>()).cwiseAbs().maxCoeff());
  }
  std::printf("velocity vs position differences away from switches: largest %.3e km/s\n", worst);
  EXPECT_LT(worst, kVelocityConsistency);

  const Vector6& first = e.oem.lines.front().state;
  EXPECT_LT((first.head<3>() - start.head<3>()).norm(), kPrinted * start.head<3>().norm());
  EXPECT_LT((first.tail<3>() - start.tail<3>()).norm(), kPrinted * start.tail<3>().norm());
  EXPECT_LT((e.oem.lines.back().state.head<3>() - end.head<3>()).norm(), end_km);
}

TEST(OemExportTest, FuelFileFollowsItsSwitchesFromTheMappedDeparture) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_fuel.json";
  const std::string epoch = "2027-01-15T00:00:00";
  const Exported e = Export("tests/data/10N_fuel.json", epoch, kStepS);
  const nlohmann::json j = json_io::Parse(ReadFile(path), path);
  const double tf = j.at("tf").get<double>();
  const ephemeris::SynodicMap map(TestEpoch(), c.mu, c.units, ephemeris::LengthScale::kFixed);
  // The end: the target mapped at tf, missed by the file's pos_err (LU) and the printing.
  const double end_km = (j.at("reintegration").at("pos_err").get<double>() + 1e-12) * c.units.lu_km;
  ExpectFuelExportFollowsItsSwitches(
      e, path, epoch, map.ToInertial(c.initial, 0.0), map.ToInertial(c.target, tf), end_km);
}

TEST(OemExportTest, EphemerisFuelFileFollowsItsSwitchesFromItsDeparture) {
  const std::string path =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_fuel_ephemeris_2027-01-15.json";
  const std::string epoch = "2027-01-15T00:00:00";
  const Exported e = Export("tests/data/10N_fuel_ephemeris_2027-01-15.json", epoch, kStepS);
  const nlohmann::json j = json_io::Parse(ReadFile(path), path);
  const auto km = [&](const char* key) {
    Vector6 v;
    for (int i = 0; i < 6; ++i) v[i] = j.at(key).at(i).get<double>();
    return v;
  };
  const double end_km = j.at("reintegration").at("pos_err_km").get<double>() + 1e-6;
  ExpectFuelExportFollowsItsSwitches(e, path, epoch, km("departure_km"), km("arrival_km"), end_km);
}

// The samples between steps are SampleEvery's quintic, whose error grows as h^6: sampled from
// every other accepted step (2h), it misses the steps left out by 64 times its error at h. On the
// 10 N extremal the largest such miss bounds the samples' error 64-fold.
TEST(SampleEveryTest, InterpolantBetweenStepsIsWithinItsMeasuredError) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect.json";
  const cr3bp::Trajectory steps =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path)
          .solution.trajectory;
  double pos = 0.0, vel = 0.0;
  for (std::size_t k = 1; k + 1 < steps.size(); k += 2) {
    cr3bp::Trajectory pair;
    pair.samples = {steps.samples[k - 1], steps.samples[k + 1]};
    const double h = steps.samples[k].t - steps.samples[k - 1].t;
    const cr3bp::Trajectory sampled = SampleEvery(pair, c, h);
    ASSERT_GE(sampled.size(), 3u);
    ASSERT_EQ(sampled.samples[1].t, steps.samples[k].t);
    const Vector6 miss = sampled.samples[1].state - steps.samples[k].state;
    pos = std::max(pos, miss.head<3>().norm());
    vel = std::max(vel, miss.tail<3>().norm());
  }
  double longest = 0.0;
  for (std::size_t k = 1; k < steps.size(); ++k) {
    longest = std::max(longest, steps.samples[k].t - steps.samples[k - 1].t);
  }
  std::printf("longest step %.3e TU (%.1f s)\n", longest, longest * c.units.tu_s);
  std::printf(
      "%zu steps; interpolant over two steps misses the middle by %.3e LU (%.3e km), "
      "%.3e VU (%.3e km/s); over one step ~1/64 of it\n",
      steps.size(),
      pos,
      pos * c.units.lu_km,
      vel,
      vel * c.units.VelocityUnitMps() / 1e3);  // km/s
  // The samples must add nothing that matters beside the sky's own errors (eraMoon98's 6.1 km and
  // 36 mm/s RMS): 0.1 m and 0.01 mm/s at one step, 64 times that over two.
  EXPECT_LT(pos * c.units.lu_km, 64 * 1e-4);
  EXPECT_LT(vel * c.units.VelocityUnitMps(), 64 * 1e-5);
}

// --- Bad input: exit 2, one line naming the field, nothing written ---

TEST(OemExportCliTest, BadInputExitsTwoAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "bad.oem";
  const std::string from =
      " --from " + std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect.json";
  const std::string base = "export" + from + " --format oem";
  using lt3b::testing::ExpectBadInput;
  ExpectBadInput(base + " --epoch 2027-01-15",
                 "--epoch: \"2027-01-15\" is not an ISO 8601 date-time "
                 "YYYY-MM-DDThh:mm:ss[.fffffffff] (TDB, no time zone)",
                 out);
  ExpectBadInput(base + " --epoch 2027-02-30T00:00:00",
                 "--epoch: the day must be in [1, 28], got 30 in \"2027-02-30T00:00:00\"",
                 out);
  ExpectBadInput(base + " --epoch 2101-01-01T00:00:00",
                 "--epoch: the year must be in [1950, 2100] (the ephemeris's validity: "
                 "eraMoon98's stated interval), got 2101 in \"2101-01-01T00:00:00\"",
                 out);
  // The departure is inside the validity, the arrival tf = 1.637510 TU (7.12 d) later is not.
  ExpectBadInput(base + " --epoch 2100-12-28T00:00:00",
                 "--epoch: the transfer's end, 2101-01-04T02:52:54.751853 TDB, lies outside the "
                 "ephemeris's validity, 1950-01-01T00:00:00 to 2100-12-31T23:59:59 TDB "
                 "(eraMoon98's stated interval)",
                 out);
  for (const char* step : {"0", "-300", "nan"}) {
    ExpectBadInput(base + " --epoch 2027-01-15T00:00:00 --step-s " + step,
                   std::string("--step-s: must be a positive number of seconds, got ") + step,
                   out);
  }
  ExpectBadInput(base + " --epoch 2027-01-15T00:00:00 --step-s 1e-6",
                 "--step-s: 1e-06 s gives 615174751854 data lines over the transfer's 615174.8 s, "
                 "more than 1000000",
                 out);
  const std::string report =
      std::string(LT3B_SOURCE_DIR) + "/tests/data/sweep_outputs/10N/report.json";
  ExpectBadInput("export --from " + report + " --format oem --epoch 2027-01-15T00:00:00",
                 report +
                     ": kind must be \"approx\", \"indirect\", \"fuel\", \"ephemeris\" or "
                     "\"ephemeris_fuel\" to be exported, got \"report\"",
                 out);
  // An ephemeris file departs at its own epoch.
  ExpectBadInput("export --from " + std::string(LT3B_SOURCE_DIR) +
                     "/tests/data/10N_fuel_ephemeris_2027-01-15.json --format oem --epoch "
                     "2027-04-01T00:00:00",
                 "--epoch: an ephemeris file departs at its own epoch, 2027-01-15T00:00:00.000, "
                 "not at 2027-04-01T00:00:00.000000",
                 out);
}

}  // namespace
}  // namespace lt3b::validation
