#include "cr3bp/case_toml.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "cr3bp/case.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/halo.h"
#include "cr3bp/input_error.h"

namespace lt3b::cr3bp {
namespace {

// Exact comparisons throughout: a case file must give back the very doubles it was written from.
void ExpectSamePublished(const std::optional<PublishedResult>& a,
                         const std::optional<PublishedResult>& b,
                         std::string_view what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->tf, b->tf);
  EXPECT_EQ(a->m_p, b->m_p);
  EXPECT_EQ(a->n_rev, b->n_rev);
  EXPECT_EQ(a->source, b->source);
}

void ExpectSamePublishedErrors(const std::optional<PublishedErrors>& a,
                               const std::optional<PublishedErrors>& b) {
  SCOPED_TRACE("published_errors");
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->m_p_pct, b->m_p_pct);
  EXPECT_EQ(a->tf_pct, b->tf_pct);
  EXPECT_EQ(a->n_rev, b->n_rev);
}

void ExpectSameCase(const Case& a, const Case& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mu, b.mu);
  EXPECT_EQ(a.units.lu_km, b.units.lu_km);
  EXPECT_EQ(a.units.tu_s, b.units.tu_s);
  EXPECT_EQ(a.spacecraft.mass_kg, b.spacecraft.mass_kg);
  EXPECT_EQ(a.spacecraft.isp_s, b.spacecraft.isp_s);
  EXPECT_EQ(a.spacecraft.thrust_n, b.spacecraft.thrust_n);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(a.initial[i], b.initial[i]) << "initial[" << i << "]";
    EXPECT_EQ(a.target[i], b.target[i]) << "target[" << i << "]";
  }
  EXPECT_EQ(a.approx.order_delta, b.approx.order_delta);
  EXPECT_EQ(a.approx.order_phi, b.approx.order_phi);
  EXPECT_EQ(a.approx.order_cap, b.approx.order_cap);
  EXPECT_EQ(a.approx.elevation_min_gain, b.approx.elevation_min_gain);
  EXPECT_EQ(a.approx.tf_bounds, b.approx.tf_bounds);
  EXPECT_EQ(a.approx.nrev_bounds, b.approx.nrev_bounds);
  EXPECT_EQ(a.approx.a0_bounds, b.approx.a0_bounds);
  EXPECT_EQ(a.approx.c0_bounds, b.approx.c0_bounds);
  EXPECT_EQ(a.approx.harmonic_bound, b.approx.harmonic_bound);
  EXPECT_EQ(a.approx.tolerance, b.approx.tolerance);
  EXPECT_EQ(a.approx.min_altitude_km, b.approx.min_altitude_km);
  EXPECT_EQ(a.approx.swarm_size, b.approx.swarm_size);
  EXPECT_EQ(a.approx.iterations, b.approx.iterations);
  EXPECT_EQ(a.approx.seed, b.approx.seed);
  ExpectSamePublished(a.published_approx, b.published_approx, "published_approx");
  ExpectSamePublished(a.published_indirect, b.published_indirect, "published_indirect");
  ExpectSamePublishedErrors(a.published_errors, b.published_errors);
}

std::string CaseFile(std::string_view name) {
  return std::string(LT3B_SOURCE_DIR) + "/cases/" + std::string(name) + ".toml";
}

TEST(CaseTomlTest, TheBuiltinCasesAreTheCaseFilesOnDisk) {
  for (const std::string& name : BuiltinCaseNames()) {
    SCOPED_TRACE(name);
    ExpectSameCase(LoadCase(CaseFile(name)), BuiltinCase(name));
  }
}

TEST(CaseTomlTest, LoadCaseByNameGivesTheBuiltinCase) {
  ExpectSameCase(LoadCase("10N"), BuiltinCase("10N"));
}

TEST(CaseTomlTest, UnknownBuiltinNameIsRejected) {
  try {
    LoadCase("7N");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown built-in case '7N' (built-in cases: 10N, 5N, 2N; or give the path of a "
                 ".toml case file)");
  }
}

TEST(CaseTomlTest, BuiltinCasesSurviveARoundTrip) {
  for (const std::string& name : BuiltinCaseNames()) {
    SCOPED_TRACE(name);
    const Case c = BuiltinCase(name);
    ExpectSameCase(ParseCaseToml(CaseToToml(c), "round trip"), c);
  }
}

// Every optional left out, doubles that need all 17 digits, and a name and source that need TOML
// escapes.
TEST(CaseTomlTest, UnusualCaseSurvivesARoundTrip) {
  Case c = BuiltinCase("2N");
  c.name = "say \"hi\"\\\ttab";
  c.mu = 0.1 + 0.2;
  c.units.tu_s = 1.0 / 3.0;
  c.initial[2] = -0.0;
  c.target[5] = 1e-300;
  c.approx.order_delta = 0;
  c.approx.a0_bounds = {-1e21, 5e-324};
  c.approx.min_altitude_km = std::nullopt;
  c.approx.seed = std::numeric_limits<std::int64_t>::max();
  c.published_approx = std::nullopt;
  c.published_indirect = PublishedResult{2.0, std::nullopt, 0, "ünïcode"};
  ExpectSameCase(ParseCaseToml(CaseToToml(c), "round trip"), c);
}

// Table 5's column as printed (METHOD.md §4), not as its rounded values would give it.
TEST(CaseTomlTest, BuiltinTenNewtonCaseHoldsThePrintedErrors) {
  const Case c = BuiltinCase("10N");
  ASSERT_TRUE(c.published_errors.has_value());
  EXPECT_EQ(c.published_errors->m_p_pct, 1.1016);
  EXPECT_EQ(c.published_errors->tf_pct, 1.1097);
  EXPECT_EQ(c.published_errors->n_rev, 0);
  EXPECT_FALSE(BuiltinCase("5N").published_errors.has_value());
}

// Signed errors, doubles that need all 17 digits, and an N_rev difference below zero.
TEST(CaseTomlTest, PublishedErrorsSurviveARoundTrip) {
  Case c = BuiltinCase("10N");
  c.published_errors = PublishedErrors{-(0.1 + 0.2), 1e-300, -3};
  ExpectSameCase(ParseCaseToml(CaseToToml(c), "round trip"), c);
}

TEST(CaseTomlTest, SeedBeyondTomlIntegersCannotBeWritten) {
  Case c = BuiltinCase("10N");
  c.approx.seed = std::numeric_limits<std::uint64_t>::max();
  try {
    CaseToToml(c);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "cannot write case '10N' as TOML: approx.seed must be <= 9223372036854775807, got "
                 "18446744073709551615");
  }
}

// A valid case written compactly, with integers where numbers are expected (allowed) and without
// [published.indirect] or published.approx.m_p (optional). Each rejection test changes one line.
constexpr std::string_view kValid = R"(name = "test"
mu = 0.012150582
[units]
lu_km = 384405
tu_s = 375676.967
[spacecraft]
mass_kg = 1500
isp_s = 3000
thrust_n = 10
[boundary]
initial = [-0.0194885114586668, -0.0160334798120511, 0, 8.918881923678198, -4.081793688818725, 0]
target = [0.823385182067467, 0, -0.0222775562732323, 0, 0.134184170262437, 0]
[approx]
order = [5, 8]
tf_bounds = [1.2, 2.4]
nrev_bounds = [3, 8]
a0_bounds = [-2, 2]
c0_bounds = [2, 4.3]
harmonic_bound = 0
tolerance = { r = 5e-3, theta = 5e-3, z = 5e-3, rdot = 2e-2, thetadot = 2e-2, zdot = 2e-2 }
min_altitude_km = "off"
swarm_size = 2
iterations = 1
seed = 0
[published.approx]
tf = 3.02396
n_rev = 10
source = "paper, Table 6"
)";

// kValid with its only occurrence of `from` replaced by `to`.
std::string Edited(std::string_view from, std::string_view to) {
  std::string text(kValid);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void ExpectRejected(const std::string& text, std::string_view message) {
  try {
    ParseCaseToml(text, "bad.toml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(CaseTomlTest, ValidTextIsAccepted) {
  const Case c = ParseCaseToml(kValid, "valid.toml");
  EXPECT_EQ(c.name, "test");
  EXPECT_EQ(c.spacecraft.mass_kg, 1500.0);
  EXPECT_EQ(c.approx.min_altitude_km, std::nullopt);
  ASSERT_TRUE(c.published_approx.has_value());
  EXPECT_EQ(c.published_approx->m_p, std::nullopt);
  EXPECT_FALSE(c.published_indirect.has_value());
}

TEST(CaseTomlTest, MissingSectionIsRejected) {
  ExpectRejected(Edited("[spacecraft]\nmass_kg = 1500\nisp_s = 3000\nthrust_n = 10\n", ""),
                 "bad.toml: missing key 'spacecraft' (must be a table)");
}

TEST(CaseTomlTest, MissingApproxSectionIsRejected) {
  std::string text(kValid);
  text.erase(text.find("[approx]"), text.find("[published.approx]") - text.find("[approx]"));
  ExpectRejected(text, "bad.toml: missing key 'approx' (must be a table)");
}

TEST(CaseTomlTest, MissingKeyIsRejected) {
  ExpectRejected(Edited("isp_s = 3000\n", ""),
                 "bad.toml: missing key 'spacecraft.isp_s' (must be a finite number > 0)");
}

TEST(CaseTomlTest, MissingKeyInPublishedIsRejected) {
  ExpectRejected(Edited("n_rev = 10\n", ""),
                 "bad.toml: missing key 'published.approx.n_rev' (must be an integer in [0, "
                 "2147483647])");
}

TEST(CaseTomlTest, WrongTypeIsRejected) {
  ExpectRejected(Edited("thrust_n = 10", "thrust_n = \"10 N\""),
                 "bad.toml: spacecraft.thrust_n must be a finite number > 0, got \"10 N\"");
}

TEST(CaseTomlTest, TableWhereNumberExpectedIsRejected) {
  ExpectRejected(Edited("mu = 0.012150582", "mu = { value = 0.012150582 }"),
                 "bad.toml: mu must be a finite number in (0, 0.5], got a table");
}

TEST(CaseTomlTest, NegativeThrustIsRejected) {
  ExpectRejected(Edited("thrust_n = 10", "thrust_n = -1"),
                 "bad.toml: spacecraft.thrust_n must be a finite number > 0, got -1");
}

TEST(CaseTomlTest, ZeroIspIsRejected) {
  ExpectRejected(Edited("isp_s = 3000", "isp_s = 0.0"),
                 "bad.toml: spacecraft.isp_s must be a finite number > 0, got 0.0");
}

TEST(CaseTomlTest, MuAboveOneHalfIsRejected) {
  ExpectRejected(Edited("mu = 0.012150582", "mu = 0.6"),
                 "bad.toml: mu must be a finite number in (0, 0.5], got 0.6");
}

TEST(CaseTomlTest, NanIsRejected) {
  ExpectRejected(Edited("mu = 0.012150582", "mu = nan"),
                 "bad.toml: mu must be a finite number in (0, 0.5], got nan");
}

TEST(CaseTomlTest, InfIsRejected) {
  ExpectRejected(Edited("lu_km = 384405", "lu_km = inf"),
                 "bad.toml: units.lu_km must be a finite number > 0, got inf");
}

TEST(CaseTomlTest, InfInAnUnboundedArrayIsRejected) {
  ExpectRejected(Edited("a0_bounds = [-2, 2]", "a0_bounds = [-inf, 2]"),
                 "bad.toml: approx.a0_bounds[0] must be a finite number, got -inf");
}

TEST(CaseTomlTest, UnknownTopLevelKeyIsRejected) {
  ExpectRejected(Edited("name = \"test\"", "name = \"test\"\ntitle = \"x\""),
                 "bad.toml: unknown key 'title' (known keys: name, mu, units, spacecraft, "
                 "boundary, target, approx, published)");
}

// The misspelt key is reported, not the required key it hides.
TEST(CaseTomlTest, UnknownKeyInTableIsRejected) {
  ExpectRejected(Edited("tolerance =", "tolerence ="),
                 "bad.toml: unknown key 'approx.tolerence' (known keys: order, order_cap, "
                 "elevation_min_gain, tf_bounds, nrev_bounds, a0_bounds, c0_bounds, "
                 "harmonic_bound, tolerance, min_altitude_km, "
                 "swarm_size, iterations, seed)");
}

TEST(CaseTomlTest, UnknownKeyInInlineTableIsRejected) {
  ExpectRejected(Edited("zdot = 2e-2", "zdot = 2e-2, vz = 1"),
                 "bad.toml: unknown key 'approx.tolerance.vz' (known keys: r, theta, z, rdot, "
                 "thetadot, zdot)");
}

TEST(CaseTomlTest, UnknownPublishedTableIsRejected) {
  ExpectRejected(Edited("[published.approx]", "[published.direct]"),
                 "bad.toml: unknown key 'published.direct' (known keys: approx, indirect, "
                 "errors)");
}

// kValid with m_p in [published.approx], a [published.indirect] with m_p, and a
// [published.errors] table holding `errors`.
std::string WithPublishedErrors(std::string_view errors) {
  return std::string(kValid) +
         "m_p = 0.3\n[published.indirect]\ntf = 3\nm_p = 0.29\nn_rev = 10\nsource = \"x\"\n"
         "[published.errors]\n" +
         std::string(errors);
}

TEST(CaseTomlTest, PublishedErrorsAreRead) {
  const Case c =
      ParseCaseToml(WithPublishedErrors("m_p_pct = -1.5\ntf_pct = 2\nn_rev = -1\n"), "ok.toml");
  ASSERT_TRUE(c.published_errors.has_value());
  EXPECT_EQ(c.published_errors->m_p_pct, -1.5);
  EXPECT_EQ(c.published_errors->tf_pct, 2.0);
  EXPECT_EQ(c.published_errors->n_rev, -1);
}

TEST(CaseTomlTest, PublishedErrorsWithoutTheIndirectResultAreRejected) {
  ExpectRejected(std::string(kValid) + "[published.errors]\nm_p_pct = 1\ntf_pct = 1\nn_rev = 0\n",
                 "bad.toml: published.errors needs [published.approx] and [published.indirect]: "
                 "it is the error between them");
}

TEST(CaseTomlTest, PublishedErrorsWithoutMassFractionsAreRejected) {
  ExpectRejected(std::string(kValid) +
                     "[published.indirect]\ntf = 3\nn_rev = 10\nsource = \"x\"\n"
                     "[published.errors]\nm_p_pct = 1\ntf_pct = 1\nn_rev = 0\n",
                 "bad.toml: published.errors.m_p_pct needs published.approx.m_p and "
                 "published.indirect.m_p");
}

TEST(CaseTomlTest, MissingKeyInPublishedErrorsIsRejected) {
  ExpectRejected(WithPublishedErrors("m_p_pct = 1\nn_rev = 0\n"),
                 "bad.toml: missing key 'published.errors.tf_pct' (must be a finite number)");
}

TEST(CaseTomlTest, FractionalNrevDifferenceIsRejected) {
  ExpectRejected(WithPublishedErrors("m_p_pct = 1\ntf_pct = 1\nn_rev = 0.5\n"),
                 "bad.toml: published.errors.n_rev must be an integer in [-2147483648, "
                 "2147483647], got 0.5");
}

TEST(CaseTomlTest, UnknownKeyInPublishedErrorsIsRejected) {
  ExpectRejected(WithPublishedErrors("m_p_pct = 1\ntf_pct = 1\nn_rev = 0\ntf = 1\n"),
                 "bad.toml: unknown key 'published.errors.tf' (known keys: m_p_pct, tf_pct, "
                 "n_rev)");
}

TEST(CaseTomlTest, NanPublishedErrorIsRejected) {
  ExpectRejected(WithPublishedErrors("m_p_pct = nan\ntf_pct = 1\nn_rev = 0\n"),
                 "bad.toml: published.errors.m_p_pct must be a finite number, got nan");
}

TEST(CaseTomlTest, WrongVectorLengthIsRejected) {
  ExpectRejected(Edited("0.134184170262437, 0]", "0.134184170262437]"),
                 "bad.toml: boundary.target must be an array of 6 finite numbers, got "
                 "[0.823385182067467, 0, -0.0222775562732323, 0, 0.134184170262437]");
}

TEST(CaseTomlTest, WrongElementTypeIsRejected) {
  ExpectRejected(Edited("initial = [-0.0194885114586668,", "initial = [\"x\","),
                 "bad.toml: boundary.initial[0] must be a finite number, got \"x\"");
}

TEST(CaseTomlTest, BoundsFromTheSpiralAreTheWordSpiralAndNoOther) {
  std::string text = Edited("tf_bounds = [1.2, 2.4]", "tf_bounds = \"spiral\"");
  text = text.replace(text.find("nrev_bounds = [3, 8]"), 20, "nrev_bounds = \"spiral\"");
  const Case c = ParseCaseToml(text, "spiral.toml");
  EXPECT_FALSE(c.approx.tf_bounds);
  EXPECT_FALSE(c.approx.nrev_bounds);
  EXPECT_EQ(ParseCaseToml(CaseToToml(c), "again.toml").approx.tf_bounds, std::nullopt);
  ExpectRejected(Edited("tf_bounds = [1.2, 2.4]", "tf_bounds = \"auto\""),
                 "bad.toml: approx.tf_bounds must be [lo, hi] TU or \"spiral\", got \"auto\"");
  ExpectRejected(Edited("nrev_bounds = [3, 8]", "nrev_bounds = \"Spiral\""),
                 "bad.toml: approx.nrev_bounds must be [lo, hi] integers or \"spiral\", got "
                 "\"Spiral\"");
}

TEST(CaseTomlTest, BoundsNotIncreasingAreRejected) {
  ExpectRejected(Edited("tf_bounds = [1.2, 2.4]", "tf_bounds = [2.4, 1.2]"),
                 "bad.toml: approx.tf_bounds must be [lo, hi] with lo < hi, got [2.4, 1.2]");
}

TEST(CaseTomlTest, EqualIntegerBoundsAreRejected) {
  ExpectRejected(Edited("nrev_bounds = [3, 8]", "nrev_bounds = [5, 5]"),
                 "bad.toml: approx.nrev_bounds must be [lo, hi] with lo < hi, got [5, 5]");
}

TEST(CaseTomlTest, NegativeNrevIsRejected) {
  ExpectRejected(Edited("nrev_bounds = [3, 8]", "nrev_bounds = [-1, 8]"),
                 "bad.toml: approx.nrev_bounds[0] must be an integer in [0, 200], got -1");
}

TEST(CaseTomlTest, NonPositiveTfBoundIsRejected) {
  ExpectRejected(Edited("tf_bounds = [1.2, 2.4]", "tf_bounds = [0, 2.4]"),
                 "bad.toml: approx.tf_bounds[0] must be a finite number > 0, got 0");
}

TEST(CaseTomlTest, OrderAboveLimitIsRejected) {
  ExpectRejected(Edited("order = [5, 8]", "order = [5, 61]"),
                 "bad.toml: approx.order[1] must be an integer in [0, 60], got 61");
}

TEST(CaseTomlTest, FloatOrderIsRejected) {
  ExpectRejected(Edited("order = [5, 8]", "order = [5.0, 8]"),
                 "bad.toml: approx.order[0] must be an integer in [0, 60], got 5.0");
}

TEST(CaseTomlTest, OrderNotAnArrayIsRejected) {
  ExpectRejected(Edited("order = [5, 8]", "order = 5"),
                 "bad.toml: approx.order must be an array of 2 integers in [0, 60], got 5");
}

TEST(CaseTomlTest, OrderCapBelowTheOrdersIsRejected) {
  ExpectRejected(Edited("order = [5, 8]", "order = [5, 8]\norder_cap = [20, 7]"),
                 "bad.toml: approx.order_cap must be at least order [5, 8] in each entry, got "
                 "[20, 7]");
}

TEST(CaseTomlTest, OrderCapThatIsNotIntegersIsRejected) {
  ExpectRejected(Edited("order = [5, 8]", "order = [5, 8]\norder_cap = [20, 30.5]"),
                 "bad.toml: approx.order_cap[1] must be an integer in [0, 60], got 30.5");
  ExpectRejected(Edited("order = [5, 8]", "order = [5, 8]\norder_cap = \"none\""),
                 "bad.toml: approx.order_cap must be [Nd, Np] integers or \"off\", got \"none\"");
}

// --order and order= may not pass the case's cap; a cap set with them is checked against them.
TEST(CaseTomlTest, OrdersAboveTheCaseCapAreRejected) {
  cr3bp::Case c = cr3bp::BuiltinCase("10N");
  cr3bp::SetOrderCap(c, std::string("30,45"), "--order-cap");
  EXPECT_EQ(c.approx.order_cap, (std::array{30, 45}));
  try {
    cr3bp::SetFourierOrders(c, std::string("40,40"), "--order");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "--order: orders (40, 40) exceed the case's order cap (30, 45); raise the cap with "
        "them");
  }
  cr3bp::SetOrderCap(c, std::string("off"), "--order-cap");
  EXPECT_FALSE(c.approx.order_cap);
}

TEST(CaseTomlTest, ElevationGainOutsideItsRangeIsRejected) {
  ExpectRejected(Edited("order = [5, 8]", "order = [5, 8]\nelevation_min_gain = 1"),
                 "bad.toml: approx.elevation_min_gain must be a finite number in [0, 1), got 1");
}

TEST(CaseTomlTest, NegativeToleranceIsRejected) {
  ExpectRejected(Edited("theta = 5e-3", "theta = -5e-3"),
                 "bad.toml: approx.tolerance.theta must be a finite number > 0, got -0.005");
}

TEST(CaseTomlTest, TooSmallSwarmIsRejected) {
  ExpectRejected(Edited("swarm_size = 2", "swarm_size = 1"),
                 "bad.toml: approx.swarm_size must be an integer in [2, 10000], got 1");
}

TEST(CaseTomlTest, IterationsBeyondIntAreRejected) {
  ExpectRejected(Edited("iterations = 1", "iterations = 3000000000"),
                 "bad.toml: approx.iterations must be an integer in [1, 100000], got 3000000000");
}

// Beyond the revolution counts a solution file may hold (json_io::kMaxNrev).
TEST(CaseTomlTest, NrevBeyondTheSolutionFilesIsRejected) {
  ExpectRejected(Edited("nrev_bounds = [3, 8]", "nrev_bounds = [3, 201]"),
                 "bad.toml: approx.nrev_bounds[1] must be an integer in [0, 200], got 201");
}

// A swarm of 2^31 - 1 particles used to abort with bad_alloc.
TEST(CaseTomlTest, TooLargeSwarmIsRejected) {
  ExpectRejected(Edited("swarm_size = 2", "swarm_size = 10001"),
                 "bad.toml: approx.swarm_size must be an integer in [2, 10000], got 10001");
}

TEST(CaseTomlTest, TooManyIterationsAreRejected) {
  ExpectRejected(Edited("iterations = 1", "iterations = 100001"),
                 "bad.toml: approx.iterations must be an integer in [1, 100000], got 100001");
}

TEST(CaseTomlTest, NegativeSeedIsRejected) {
  ExpectRejected(Edited("seed = 0", "seed = -1"),
                 "bad.toml: approx.seed must be an integer >= 0, got -1");
}

TEST(CaseTomlTest, BadMinAltitudeStringIsRejected) {
  ExpectRejected(Edited("min_altitude_km = \"off\"", "min_altitude_km = \"none\""),
                 "bad.toml: approx.min_altitude_km must be a finite number >= 0 or \"off\", got "
                 "\"none\"");
}

TEST(CaseTomlTest, NegativeMinAltitudeIsRejected) {
  ExpectRejected(Edited("min_altitude_km = \"off\"", "min_altitude_km = -200"),
                 "bad.toml: approx.min_altitude_km must be a finite number >= 0 or \"off\", got "
                 "-200");
}

TEST(CaseTomlTest, PublishedMassFractionOfOneIsRejected) {
  ExpectRejected(Edited("n_rev = 10", "n_rev = 10\nm_p = 1"),
                 "bad.toml: published.approx.m_p must be a finite number in (0, 1), got 1");
}

TEST(CaseTomlTest, EmptyNameIsRejected) {
  ExpectRejected(Edited("name = \"test\"", "name = \"\""),
                 "bad.toml: name must be a non-empty string, got \"\"");
}

// 0.988 LU from the barycentre is 0.000150582 LU = 57.884 km from the Moon's centre.
TEST(CaseTomlTest, TargetInsideTheMoonIsRejected) {
  ExpectRejected(
      Edited("target = [0.823385182067467, 0, -0.0222775562732323,", "target = [0.988, 0, 0,"),
      "bad.toml: boundary.target must not lie inside the Moon (radius 1737.4 km), got a "
      "position 57.884 km from its centre");
}

// A slipped digit in y (0.0016 for 0.016) puts the GTO perigee 2887 km from the Earth's centre.
TEST(CaseTomlTest, InitialInsideTheEarthIsRejected) {
  ExpectRejected(Edited("-0.0160334798120511,", "-0.00160334798120511,"),
                 "bad.toml: boundary.initial must not lie inside the Earth (radius 6378.137 km), "
                 "got a position 2887.287 km from its centre");
}

TEST(CaseTomlTest, SyntaxErrorGivesLineAndColumn) {
  ExpectRejected(Edited("seed = 0", "seed = = 0"),
                 "bad.toml:24:8: Error while parsing value: could not determine value type");
}

TEST(CaseTomlTest, DuplicateKeyIsASyntaxError) {
  ExpectRejected(Edited("seed = 0", "seed = 0\nseed = 1"),
                 "bad.toml:25:8: Error while parsing key-value pair: cannot redefine existing "
                 "integer 'seed'");
}

TEST(CaseTomlTest, MissingFileIsRejected) {
  const std::string path = CaseFile("no_such_case");
  try {
    LoadCase(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), "cannot read " + path + ": No such file or directory");
  }
}

TEST(CaseTomlTest, DirectoryIsRejected) {
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/cases";
  try {
    LoadCase(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), "cannot read " + path + ": Is a directory");
  }
}

// A name ending in ".toml" is a path (relative to the working directory), never a built-in name.
TEST(CaseTomlTest, NameEndingInTomlIsAPath) {
  try {
    LoadCase("10N.toml");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "cannot read 10N.toml: No such file or directory");
  }
}

// ---- a target named as a halo ----

constexpr std::string_view kStateTarget =
    "target = [0.823385182067467, 0, -0.0222775562732323, 0, 0.134184170262437, 0]\n";

// kValid with its target state replaced by a [target] halo table.
std::string WithHaloTarget(std::string_view halo) {
  std::string text = Edited(kStateTarget, "");
  return text + "[target]\nhalo = { " + std::string(halo) + " }\n";
}

TEST(CaseTomlTest, TargetNamedAsAHaloIsAPointOfThatHalo) {
  // The corrector's own tolerance (|(vx, vz)| <= 1e-11 at the half period) and RKF78 at 1e-13
  // over half a period amplified ~30-fold.
  constexpr double kOnTheSymmetryPlane = 1e-10;
  constexpr double kJacobiAlongTheOrbit = 1e-11;
  const Case start = ParseCaseToml(
      WithHaloTarget("lagrange = \"L1\", branch = \"south\", az_km = 8000, phase = 0"), "h.toml");
  ASSERT_TRUE(start.target_halo.has_value());
  EXPECT_EQ(start.target_halo->lagrange, LagrangePoint::kL1);
  EXPECT_EQ(start.target_halo->branch, HaloBranch::kSouthern);
  EXPECT_EQ(start.target_halo->az_km, 8000.0);
  // Phase 0 is the reference crossing: z0 of Richardson's guess, held by the correction, and a
  // perpendicular crossing of y = 0 on the Earth's side of L1, below the plane.
  const RichardsonHalo guess = RichardsonGuess(
      start.mu, LagrangePoint::kL1, HaloBranch::kSouthern, 8000.0 / start.units.lu_km);
  EXPECT_EQ(start.target[2], guess.initial[2]);
  EXPECT_LT(start.target[2], 0.0);
  EXPECT_EQ(start.target[1], 0.0);
  EXPECT_EQ(start.target[3], 0.0);
  EXPECT_LT(start.target[0], LagrangeL1(start.mu));
  // Half a period on: the other perpendicular crossing, beyond L1, on the same Jacobi level.
  const Case half = ParseCaseToml(
      WithHaloTarget("lagrange = \"L1\", branch = \"south\", az_km = 8000, phase = 0.5"), "h.toml");
  EXPECT_NEAR(half.target[1], 0.0, kOnTheSymmetryPlane);
  EXPECT_NEAR(half.target[3], 0.0, kOnTheSymmetryPlane);
  EXPECT_NEAR(half.target[5], 0.0, kOnTheSymmetryPlane);
  EXPECT_GT(half.target[0], LagrangeL1(start.mu));
  EXPECT_NEAR(JacobiConstant(half.target, half.mu),
              JacobiConstant(start.target, start.mu),
              kJacobiAlongTheOrbit);
}

TEST(CaseTomlTest, HaloTargetSurvivesARoundTrip) {
  const Case c = ParseCaseToml(
      WithHaloTarget("lagrange = \"L2\", branch = \"north\", az_km = 12000.5, phase = 0.25"),
      "h.toml");
  const std::string text = CaseToToml(c);
  EXPECT_NE(text.find("[target]\nhalo = { lagrange = \"L2\", branch = \"north\", az_km = 12000.5, "
                      "phase = 0.25 }\n"),
            std::string::npos)
      << text;
  const Case back = ParseCaseToml(text, "round-trip.toml");
  ExpectSameCase(c, back);
  ASSERT_TRUE(back.target_halo.has_value());
  EXPECT_EQ(back.target_halo->phase, 0.25);
  EXPECT_EQ(back.target_halo->branch, HaloBranch::kNorthern);
}

TEST(CaseTomlTest, TargetThatIsBothAStateAndAHaloIsRejected) {
  ExpectRejected(std::string(kValid) +
                     "[target]\nhalo = { lagrange = \"L1\", branch = \"south\", az_km = 8000, "
                     "phase = 0 }\n",
                 "bad.toml: boundary.target and target.halo both name the target: give one of "
                 "them");
}

TEST(CaseTomlTest, HaloTargetAboutAnotherPointIsRejected) {
  ExpectRejected(
      WithHaloTarget("lagrange = \"L3\", branch = \"south\", az_km = 8000, phase = 0"),
      "bad.toml: target.halo.lagrange must be L1 or L2 (the collinear points with halo families "
      "that lt3b builds), got 'L3'");
  ExpectRejected(WithHaloTarget("lagrange = \"L1\", branch = \"up\", az_km = 8000, phase = 0"),
                 "bad.toml: target.halo.branch must be north or south, got 'up'");
}

TEST(CaseTomlTest, HaloTargetOutsideTheFamilysRangeIsRejected) {
  ExpectRejected(
      WithHaloTarget("lagrange = \"L1\", branch = \"south\", az_km = 40000, phase = 0"),
      "bad.toml: target.halo.az_km must be in [1160.4, 23208.0] km for L1 (Richardson's guess: "
      "Az / gamma in [0.02, 0.4]), got 40000");
  ExpectRejected(WithHaloTarget("lagrange = \"L1\", branch = \"south\", az_km = 8000, phase = 1"),
                 "bad.toml: target.halo.phase must be a finite number in [0, 1), got 1");
  ExpectRejected(WithHaloTarget("lagrange = \"L1\", branch = \"south\", az_km = 8000"),
                 "bad.toml: missing key 'target.halo.phase' (must be a finite number in [0, 1))");
}

}  // namespace
}  // namespace lt3b::cr3bp
