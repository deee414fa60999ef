#include "validation/report_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"

namespace lt3b::validation {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

// A report with every column and error block present and every field a distinct value: seed 1's
// N_rev 6 extremal against Table 5, so that the families differ and notes are written.
Report FullReport() {
  approx::ApproxSolution a;
  a.tf = 1.784138123456789;
  a.m_p = 0.15188;
  a.n_rev = 6;
  a.terminal_error = {1e-12, -3.25e-11, 2e-12, 0.0, 1e-13, -1e-12};
  a.min_altitude = {212.5, 61234.5};
  a.polished = true;
  a.seed = 18446744073709551615u;  // the largest seed, beyond int64
  a.wall_s = 41.75;
  shooting::RecordedExtremal i;
  i.solution.tf = 1.72469222;
  i.solution.m_p = 0.146823;
  i.solution.converged = true;
  shooting::Reintegration& x = i.solution.reintegration;
  x.n_rev = 6;
  x.pos_err = 1.7e-11;
  x.vel_err = 4.0e-11;
  x.lm_tf = -1.5e-13;
  x.h0 = 2.5e-13;
  x.h_drift = 4.0e-12;
  x.min_altitude = {-721.6, 52000.25};
  i.record.status = shooting::ShootingStatus::kConverged;
  i.record.message = "the re-integration meets the target";
  i.record.iterations = 10;
  i.record.wall_s = 1.4;
  return Compare(cr3bp::BuiltinCase("10N"), a, i);
}

// What verify writes when the costate estimate fails (the 7 N tasks of docs/sweep): the
// approximate column and no extremal, with the reason.
Report FailedEstimateReport() {
  Report r = Compare(cr3bp::BuiltinCase("10N"), FullReport().approx, std::nullopt);
  r.no_extremal = NoExtremal{shooting::ShootingStatus::kInvalidGuess,
                             "costate estimate failed (extremal propagation failed): the extremal "
                             "from the path fit does not reach tf: hit a primary",
                             0.125};
  return r;
}

TEST(ReportIoTest, AReportWithoutAnExtremalSaysWhy) {
  const Report r = FailedEstimateReport();
  const Json j = ToJson(r);
  EXPECT_TRUE(j.at("indirect").is_null());
  EXPECT_TRUE(j.at("indirect_unconstrained").is_null());
  EXPECT_EQ(j.at("no_extremal").at("status"), "invalid guess");
  EXPECT_EQ(j.at("no_extremal").at("wall_s"), 0.125);
  EXPECT_THAT(ToText(r),
              HasSubstr("indirect (ours): NOT converged, no extremal: invalid guess (costate "
                        "estimate failed"));
}

TEST(ReportIoTest, AReportWithAnExtremalHasANullNoExtremal) {
  EXPECT_TRUE(ToJson(FullReport()).at("no_extremal").is_null());
}

TEST(ReportIoTest, AnEmptyReportHasEveryKeyNull) {
  cr3bp::Case c = cr3bp::BuiltinCase("5N");
  c.approx.min_altitude_km = std::nullopt;
  const Json j = ToJson(Compare(c, std::nullopt, std::nullopt));
  for (const char* key :
       {"approx", "indirect", "no_extremal", "indirect_unconstrained", "thrust_angle_deg"}) {
    EXPECT_TRUE(j.at(key).is_null()) << key;
  }
  EXPECT_TRUE(j.at("required_min_altitude_km").is_null());
  EXPECT_TRUE(j.at("errors").at("approx_vs_indirect").is_null());
}

TEST(ReportIoTest, JsonHasTheDocumentedKeys) {
  const Json j = ToJson(FullReport());
  EXPECT_EQ(j.at("case"), "10N");
  EXPECT_EQ(j.at("approx").at("n_rev"), 6);
  EXPECT_EQ(j.at("approx").at("tf"), 1.784138123456789);
  EXPECT_TRUE(j.at("approx").at("m_p").is_number());
  EXPECT_EQ(j.at("indirect").at("converged"), true);
  EXPECT_EQ(j.at("indirect").at("tf"), 1.72469222);
  EXPECT_EQ(j.at("indirect").at("m_p"), 0.146823);
  EXPECT_EQ(j.at("indirect").at("n_rev"), 6);
  EXPECT_EQ(j.at("published").at("approx").at("tf"), 1.8265);
  EXPECT_EQ(j.at("published").at("indirect").at("m_p"), 0.1538);
  EXPECT_EQ(j.at("published").at("indirect").at("n_rev"), 5);
  const Json& e = j.at("errors").at("approx_vs_indirect");
  EXPECT_NEAR(
      e.at("tf_pct").get<double>(), 100.0 * (1.784138123456789 - 1.72469222) / 1.72469222, 1e-12);
  EXPECT_TRUE(e.at("m_p_pct").is_number());
  EXPECT_EQ(e.at("n_rev"), 0);
  EXPECT_EQ(j.at("errors").at("indirect_vs_published_indirect").at("same_family"), false);
  EXPECT_EQ(j.at("errors").at("printed").at("tf_pct"), 1.1097);
  // By hand: 1.8065 TU x 375676.967 s / 86400 s = 7.854866 days.
  EXPECT_NEAR(j.at("published").at("indirect").at("tf_days").get<double>(), 7.854866, 1e-6);
}

// The figures the report computes from the records rather than copies: the approximate
// solution's largest terminal error by magnitude (of theta here), each touch's altitude from the
// re-integration's check of it (null where the check is missing), and converged from the record's
// status alone, whatever the solution's own flag says (a continuation on the bound that stopped
// short returns a converged extremal of a lower bound).
TEST(ReportIoTest, DerivedFiguresComeFromTheirRecords) {
  Report r = FullReport();
  r.indirect->solution.touches = {{0.5, 1e-3}, {1.25, 2e-3}};
  r.indirect->solution.reintegration.touches.resize(1);
  r.indirect->solution.reintegration.touches[0].altitude_km = 199.9999999;
  // Through text, as report.json is written: a NaN is written as null.
  const Json j = json_io::Parse(json_io::Dump(ToJson(r)), "report.json");
  EXPECT_EQ(j.at("approx").at("max_terminal_error"), 3.25e-11);
  const Json& touches = j.at("indirect").at("touches");
  ASSERT_EQ(touches.size(), 2u);
  EXPECT_EQ(touches[0].at("t"), 0.5);
  EXPECT_EQ(touches[0].at("nu"), 1e-3);
  EXPECT_EQ(touches[0].at("altitude_km"), 199.9999999);
  EXPECT_EQ(touches[1].at("t"), 1.25);
  EXPECT_TRUE(touches[1].at("altitude_km").is_null());
  EXPECT_EQ(j.at("indirect").at("iterations"), 10);
  EXPECT_EQ(j.at("indirect").at("wall_s"), 1.4);

  using shooting::ShootingStatus;
  for (const ShootingStatus s : {ShootingStatus::kNotRun,
                                 ShootingStatus::kNotConverged,
                                 ShootingStatus::kInvalidGuess,
                                 ShootingStatus::kBadMultiplier,
                                 ShootingStatus::kInvalidOptions,
                                 ShootingStatus::kTimedOut}) {
    r.indirect->record.status = s;
    const Json k = ToJson(r);
    EXPECT_EQ(k.at("indirect").at("converged"), false) << shooting::ToString(s);
    EXPECT_EQ(k.at("indirect").at("status"), shooting::ToString(s));
  }
}

// The constrained extremal and the same family without the bound, each from its own record.
TEST(ReportIoTest, TheUnconstrainedColumnIsItsOwnExtremal) {
  Report r = FullReport();
  shooting::RecordedExtremal u = *r.indirect;
  u.solution.tf = 1.7;
  u.solution.reintegration.min_altitude = {-1500.0, 52000.0};
  u.record.message = "the extremal before the continuation on the bound";
  r.unconstrained = u;
  const Json j = ToJson(r);
  EXPECT_EQ(j.at("indirect_unconstrained").at("tf"), 1.7);
  EXPECT_EQ(j.at("indirect_unconstrained").at("min_altitude_km").at("earth"), -1500.0);
  EXPECT_EQ(j.at("indirect").at("tf"), 1.72469222);
  EXPECT_THAT(ToText(r), HasSubstr("the bound costs +2.469222e-02 TU"));
}

TEST(ReportIoTest, MarkdownHoldsTheTablesAndNotes) {
  const std::string md = ToMarkdown(FullReport());
  EXPECT_THAT(md, HasSubstr("| m_p | 0.151880 | 0.146823 | 0.1554 | 0.1538 |"));
  EXPECT_THAT(md, HasSubstr("| tf (TU) | 1.784138 | 1.724692 | 1.8265 | 1.8065 |"));
  EXPECT_THAT(md, HasSubstr("| N_rev | 6 | 6 | 5 | 5 |"));
  // Recomputed from Table 5's rounded values (METHOD.md §2), beside the printed column.
  EXPECT_THAT(md,
              HasSubstr("| published approximate vs indirect, recomputed | +1.0403 % | +1.1071 % "
                        "| 0 |"));
  EXPECT_THAT(md,
              HasSubstr("| published approximate vs indirect, as printed | +1.1016 % | +1.1097 % "
                        "| 0 |"));
  // The N_rev 6 extremal against the published N_rev 5: not presented as an error.
  EXPECT_THAT(md, HasSubstr("| indirect (ours) vs published indirect | different family ("));
  EXPECT_THAT(md, HasSubstr("different family (-4.5285 %) | +1 |"));
  EXPECT_THAT(md, HasSubstr("- our indirect extremal (N_rev = 6, tf = 1.724692 TU)"));
  EXPECT_THAT(md, HasSubstr("minimum altitude -721.6 km over the Earth"));
  EXPECT_THAT(md, HasSubstr("|r - rf| 1.70e-11 LU"));
  EXPECT_THAT(md, HasSubstr("seed 18446744073709551615, wall 41.75 s"));
}

TEST(ReportIoTest, TextHoldsTheNumbersInAlignedColumns) {
  const std::string text = ToText(FullReport());
  EXPECT_THAT(text, HasSubstr("0.151880"));
  EXPECT_THAT(text, HasSubstr("1.724692"));
  EXPECT_THAT(text, HasSubstr("+1.1097 %"));
  EXPECT_THAT(text, HasSubstr("different family"));
  EXPECT_THAT(text, HasSubstr("Notes:"));
  // The figures table: header, rule and four rows, all of one width.
  std::istringstream lines(text.substr(text.find("\n\n") + 2));
  std::string header;
  std::getline(lines, header);
  for (int row = 0; row < 5; ++row) {
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line.size(), header.size()) << line;
  }
}

}  // namespace
}  // namespace lt3b::validation
