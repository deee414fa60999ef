#include "validation/report_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "cr3bp/case.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::validation {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

// A report with every column and error block present and every field a distinct value: seed 1's
// N_rev 6 extremal against Table 5, so that the families differ and notes are written.
Report FullReport() {
  ApproxFigures a;
  a.tf = 1.784138123456789;
  a.m_p = 0.15188;
  a.n_rev = 6;
  a.max_terminal_error = 3.25e-11;
  a.min_altitude = {212.5, 61234.5};
  a.polished = true;
  a.seed = 18446744073709551615u;  // the largest seed, beyond int64
  a.wall_s = 41.75;
  IndirectFigures i;
  i.tf = 1.72469222;
  i.m_p = 0.146823;
  i.n_rev = 6;
  i.status = shooting::ShootingStatus::kConverged;
  i.message = "the re-integration meets the target";
  i.pos_err = 1.7e-11;
  i.vel_err = 4.0e-11;
  i.lm_tf = -1.5e-13;
  i.h0 = 2.5e-13;
  i.h_drift = 4.0e-12;
  i.min_altitude = {-721.6, 52000.25};
  i.iterations = 10;
  i.wall_s = 1.4;
  return Compare(cr3bp::BuiltinCase("10N"), a, i);
}

void ExpectSameAltitudes(const cr3bp::Altitudes& a, const cr3bp::Altitudes& b) {
  EXPECT_EQ(a.earth_km, b.earth_km);
  EXPECT_EQ(a.moon_km, b.moon_km);
}

void ExpectSameDifference(const std::optional<Difference>& a,
                          const std::optional<Difference>& b,
                          std::string_view what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->m_p_pct, b->m_p_pct);
  EXPECT_EQ(a->tf_pct, b->tf_pct);
  EXPECT_EQ(a->n_rev, b->n_rev);
  EXPECT_EQ(a->same_family, b->same_family);
}

void ExpectSamePublished(const std::optional<cr3bp::PublishedResult>& a,
                         const std::optional<cr3bp::PublishedResult>& b,
                         std::string_view what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->tf, b->tf);
  EXPECT_EQ(a->m_p, b->m_p);
  EXPECT_EQ(a->n_rev, b->n_rev);
  EXPECT_EQ(a->source, b->source);
}

// Exact: the JSON holds 17 significant digits, which give back every double.
void ExpectSameReport(const Report& a, const Report& b) {
  EXPECT_EQ(a.case_name, b.case_name);
  EXPECT_EQ(a.tu_s, b.tu_s);
  EXPECT_EQ(a.required_min_altitude_km, b.required_min_altitude_km);
  ASSERT_EQ(a.approx.has_value(), b.approx.has_value());
  if (a.approx) {
    EXPECT_EQ(a.approx->tf, b.approx->tf);
    EXPECT_EQ(a.approx->m_p, b.approx->m_p);
    EXPECT_EQ(a.approx->n_rev, b.approx->n_rev);
    EXPECT_EQ(a.approx->max_terminal_error, b.approx->max_terminal_error);
    ExpectSameAltitudes(a.approx->min_altitude, b.approx->min_altitude);
    EXPECT_EQ(a.approx->polished, b.approx->polished);
    EXPECT_EQ(a.approx->seed, b.approx->seed);
    EXPECT_EQ(a.approx->wall_s, b.approx->wall_s);
  }
  ASSERT_EQ(a.indirect.has_value(), b.indirect.has_value());
  if (a.indirect) {
    EXPECT_EQ(a.indirect->tf, b.indirect->tf);
    EXPECT_EQ(a.indirect->m_p, b.indirect->m_p);
    EXPECT_EQ(a.indirect->n_rev, b.indirect->n_rev);
    EXPECT_EQ(a.indirect->status, b.indirect->status);
    EXPECT_EQ(a.indirect->message, b.indirect->message);
    EXPECT_EQ(a.indirect->pos_err, b.indirect->pos_err);
    EXPECT_EQ(a.indirect->vel_err, b.indirect->vel_err);
    EXPECT_EQ(a.indirect->lm_tf, b.indirect->lm_tf);
    EXPECT_EQ(a.indirect->h0, b.indirect->h0);
    EXPECT_EQ(a.indirect->h_drift, b.indirect->h_drift);
    ExpectSameAltitudes(a.indirect->min_altitude, b.indirect->min_altitude);
    EXPECT_EQ(a.indirect->iterations, b.indirect->iterations);
    EXPECT_EQ(a.indirect->wall_s, b.indirect->wall_s);
  }
  ExpectSamePublished(a.published_approx, b.published_approx, "published_approx");
  ExpectSamePublished(a.published_indirect, b.published_indirect, "published_indirect");
  ExpectSameDifference(a.errors.approx_vs_indirect, b.errors.approx_vs_indirect, "a vs i");
  ExpectSameDifference(
      a.errors.approx_vs_published_approx, b.errors.approx_vs_published_approx, "a vs pa");
  ExpectSameDifference(
      a.errors.indirect_vs_published_indirect, b.errors.indirect_vs_published_indirect, "i vs pi");
  ExpectSameDifference(a.errors.published_approx_vs_published_indirect,
                       b.errors.published_approx_vs_published_indirect,
                       "pa vs pi");
  ASSERT_EQ(a.errors.printed.has_value(), b.errors.printed.has_value());
  if (a.errors.printed) {
    EXPECT_EQ(a.errors.printed->m_p_pct, b.errors.printed->m_p_pct);
    EXPECT_EQ(a.errors.printed->tf_pct, b.errors.printed->tf_pct);
    EXPECT_EQ(a.errors.printed->n_rev, b.errors.printed->n_rev);
  }
  ASSERT_EQ(a.thrust_angle.has_value(), b.thrust_angle.has_value());
  if (a.thrust_angle) {
    EXPECT_EQ(a.thrust_angle->rms_deg, b.thrust_angle->rms_deg);
    EXPECT_EQ(a.thrust_angle->max_deg, b.thrust_angle->max_deg);
    EXPECT_EQ(a.thrust_angle->most_deg, b.thrust_angle->most_deg);
  }
  ASSERT_EQ(a.no_extremal.has_value(), b.no_extremal.has_value());
  if (a.no_extremal) {
    EXPECT_EQ(a.no_extremal->status, b.no_extremal->status);
    EXPECT_EQ(a.no_extremal->message, b.no_extremal->message);
    EXPECT_EQ(a.no_extremal->wall_s, b.no_extremal->wall_s);
  }
  EXPECT_EQ(a.notes, b.notes);
}

// Through text, as report.json is written and read.
Report RoundTrip(const Report& r) {
  return ReportFromJson(json_io::Parse(json_io::Dump(ToJson(r)), "report.json"), "report.json");
}

TEST(ReportIoTest, FullReportSurvivesARoundTrip) {
  Report r = FullReport();
  r.thrust_angle = ThrustAngle{33.5, 149.4, 40.3};
  // Every block present, so that the round trip covers every field.
  ASSERT_TRUE(r.errors.approx_vs_indirect && r.errors.approx_vs_published_approx &&
              r.errors.indirect_vs_published_indirect &&
              r.errors.published_approx_vs_published_indirect && r.errors.printed);
  ASSERT_FALSE(r.notes.empty());
  ExpectSameReport(RoundTrip(r), r);
}

TEST(ReportIoTest, EmptyReportSurvivesARoundTrip) {
  cr3bp::Case c = cr3bp::BuiltinCase("5N");
  c.approx.min_altitude_km = std::nullopt;
  const Report r = Compare(c, std::nullopt, std::nullopt);
  ExpectSameReport(RoundTrip(r), r);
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

TEST(ReportIoTest, AReportWithoutAnExtremalSurvivesARoundTrip) {
  const Report r = FailedEstimateReport();
  const Json j = ToJson(r);
  EXPECT_TRUE(j.at("indirect").is_null());
  EXPECT_EQ(j.at("no_extremal").at("status"), "invalid guess");
  const Report back = RoundTrip(r);
  ExpectSameReport(back, r);
  EXPECT_FALSE(back.indirect.has_value());
  EXPECT_THAT(ToText(back),
              HasSubstr("indirect (ours): NOT converged, no extremal: invalid guess (costate "
                        "estimate failed"));
}

TEST(ReportIoTest, AReportWithAnExtremalHasANullNoExtremal) {
  EXPECT_TRUE(ToJson(FullReport()).at("no_extremal").is_null());
  // Reports written before the key existed always had an extremal column, and still read.
  Json j = ToJson(FullReport());
  j.erase("no_extremal");
  EXPECT_FALSE(ReportFromJson(j, "report.json").no_extremal.has_value());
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

void ExpectRejected(const Json& j, std::string_view message) {
  try {
    ReportFromJson(j, "report.json");
    ADD_FAILURE() << "accepted:\n" << j.dump(2);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(ReportIoTest, MissingFieldIsRejectedByName) {
  Json j = ToJson(FullReport());
  j["errors"]["approx_vs_indirect"].erase("tf_pct");
  ExpectRejected(j, "report.json: errors.approx_vs_indirect.tf_pct is missing");
}

TEST(ReportIoTest, MissingColumnIsNotAnAbsentOne) {
  Json j = ToJson(FullReport());
  j["published"].erase("indirect");
  ExpectRejected(j, "report.json: published.indirect is missing");
}

TEST(ReportIoTest, WrongTypeIsRejectedByName) {
  Json j = ToJson(FullReport());
  j["indirect"]["converged"] = "yes";
  ExpectRejected(j, "report.json: indirect.converged must be true or false");
}

TEST(ReportIoTest, ConvergedAgainstItsStatusIsRejected) {
  Json j = ToJson(FullReport());
  j["indirect"]["converged"] = false;
  ExpectRejected(j, "report.json: indirect.converged must be true with status 'converged'");
  j = ToJson(FullReport());
  j["indirect"]["status"] = "timed out";
  ExpectRejected(j, "report.json: indirect.converged must be false with status 'timed out'");
}

// Every status is written as its name and read back as itself, converged only for kConverged.
TEST(ReportIoTest, EveryStatusReadsBack) {
  using shooting::ShootingStatus;
  for (const ShootingStatus s : {ShootingStatus::kNotRun,
                                 ShootingStatus::kConverged,
                                 ShootingStatus::kNotConverged,
                                 ShootingStatus::kInvalidGuess,
                                 ShootingStatus::kBadMultiplier,
                                 ShootingStatus::kInvalidOptions,
                                 ShootingStatus::kTimedOut}) {
    Report r = FullReport();
    r.indirect->status = s;
    const Json j = ToJson(r);
    EXPECT_EQ(j.at("indirect").at("converged"), s == ShootingStatus::kConverged);
    EXPECT_EQ(ReportFromJson(j, "report.json").indirect->status, s) << shooting::ToString(s);
  }
}

TEST(ReportIoTest, UnknownStatusIsRejected) {
  Json j = ToJson(FullReport());
  j["indirect"]["status"] = "almost";
  ExpectRejected(j, "report.json: indirect.status is no shooting status: 'almost'");
}

TEST(ReportIoTest, NegativeSeedIsRejected) {
  Json j = ToJson(FullReport());
  j["approx"]["seed"] = -1;
  ExpectRejected(j, "report.json: approx.seed must be an integer >= 0");
}

TEST(ReportIoTest, DaysInconsistentWithTfAreRejected) {
  Json j = ToJson(FullReport());
  j["published"]["approx"]["tf_days"] = 7.9;
  ExpectRejected(j,
                 "report.json: published.approx.tf_days must be tf tu_s / 86400 = "
                 "7.941828474832176, got 7.9");
}

TEST(ReportIoTest, NonPositiveTfIsRejected) {
  Json j = ToJson(FullReport());
  j["indirect"]["tf"] = 0.0;
  ExpectRejected(j, "report.json: indirect.tf must be > 0, got 0");
}

TEST(ReportIoTest, AnExtremalAndNoExtremalTogetherAreRejected) {
  Json j = ToJson(FullReport());
  j["no_extremal"] = ToJson(FailedEstimateReport()).at("no_extremal");
  ExpectRejected(j,
                 "report.json: no_extremal must be null when indirect is given (a run has an "
                 "extremal or not)");
}

TEST(ReportIoTest, NoExtremalWithoutItsReasonIsRejected) {
  Json j = ToJson(FailedEstimateReport());
  j["no_extremal"].erase("message");
  ExpectRejected(j, "report.json: no_extremal.message is missing");
}

TEST(ReportIoTest, OtherKindOfFileIsRejected) {
  Json j = ToJson(FullReport());
  j["kind"] = "approx";
  ExpectRejected(j, "report.json: kind must be \"report\", got \"approx\"");
}

TEST(ReportIoTest, NotesMustBeStrings) {
  Json j = ToJson(FullReport());
  j["notes"] = {"fine", 3};
  ExpectRejected(j, "report.json: notes must be an array of strings");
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
