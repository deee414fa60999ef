#include "cr3bp/case_toml.h"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/halo.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::cr3bp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kLargestTomlInteger = std::numeric_limits<std::int64_t>::max();
// The swarm's sizes, far above any useful run (the cases use 60 x 500, and 100 x 1000 found no
// better basin: approx/README.md) and low enough for its memory: positions, velocities and
// personal bests of swarm_size x (at most 124) doubles, ~30 MB at the bound, and a log of one
// best point per iteration, ~100 MB. A swarm_size of 2^31 - 1 used to abort with bad_alloc.
constexpr std::int64_t kMaxSwarmSize = 10000;
constexpr std::int64_t kMaxIterations = 100000;

// TOML reads "5" as an integer: a float keeps a decimal point so that the file shows its type.
std::string TomlFloat(double x) {
  std::string text = ShortestDecimal(x);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";  // 'n': nan and inf
  return text;
}

// A TOML basic string; control characters become \u escapes because TOML forbids them raw.
std::string TomlString(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto code = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (code < 0x20 || code == 0x7f) {
      out += Format("\\u%04X", code);
    } else {
      out += ch;
    }
  }
  return out + '"';
}

template <typename Container, typename Format>
std::string TomlArray(const Container& values, Format format) {
  std::string out;
  for (const auto& value : values) out += (out.empty() ? "" : ", ") + format(value);
  return "[" + out + "]";
}

std::string IntegerText(std::int64_t i) { return std::to_string(i); }

// A value as the file wrote it, for the "got ..." of a message.
std::string Describe(const toml::node& node) {
  if (const auto* s = node.as_string()) return TomlString(s->get());
  if (const auto* x = node.as_floating_point()) return TomlFloat(x->get());
  if (const auto* a = node.as_array()) {
    return TomlArray(*a, [](const toml::node& element) { return Describe(element); });
  }
  if (node.is_table()) return "a table";
  std::ostringstream out;  // integers, booleans, dates and times: toml++ prints them as written
  node.visit([&out](const auto& value) { out << value; });
  return out.str();
}

// The numbers allowed for a key; an infinite end is no bound.
struct Range {
  double lo = -kInf;
  bool lo_open = false;
  double hi = kInf;
  bool hi_open = false;

  bool Contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  // "in (0, 0.5]", "> 0", ... or "" for any number.
  std::string Text() const {
    const bool has_lo = lo > -kInf;
    const bool has_hi = hi < kInf;
    if (has_lo && has_hi) {
      return std::string("in ") + (lo_open ? "(" : "[") + ShortestDecimal(lo) + ", " +
             ShortestDecimal(hi) + (hi_open ? ")" : "]");
    }
    if (has_lo) return (lo_open ? "> " : ">= ") + ShortestDecimal(lo);
    if (has_hi) return (hi_open ? "< " : "<= ") + ShortestDecimal(hi);
    return "";
  }
};

constexpr Range kAnyNumber;
constexpr Range kPositive{.lo = 0.0, .lo_open = true};
constexpr Range kNonNegative{.lo = 0.0};

// The integers allowed for a key, both ends included.
struct IntRange {
  std::int64_t lo = 0;
  std::int64_t hi = kLargestTomlInteger;

  // No TOML integer exceeds kLargestTomlInteger, so that bound goes unsaid.
  std::string Text() const {
    if (hi == kLargestTomlInteger) return ">= " + IntegerText(lo);
    return "in [" + IntegerText(lo) + ", " + IntegerText(hi) + "]";
  }
};

// The largest Int that a TOML integer can hold: the default upper bound of a key read as an Int.
template <typename Int>
constexpr std::int64_t kLargest = static_cast<std::int64_t>(std::min<std::uint64_t>(
    std::numeric_limits<Int>::max(), static_cast<std::uint64_t>(kLargestTomlInteger)));

// "a finite number > 0", "finite numbers in [0, 1]": noun followed by the range, if any.
std::string Qualified(const std::string& noun, const std::string& range_text) {
  return range_text.empty() ? noun : noun + " " + range_text;
}

std::string NumberRequirement(const Range& range) {
  return Qualified("a finite number", range.Text());
}

// Reads one table of a case file and reports every failure as an InputError naming the source and
// the dotted key. path is the table's dotted name ("" for the root).
class TableReader {
 public:
  // Rejects keys outside `keys` before anything is read, so that a misspelt key is reported as
  // such, not as the missing key it was meant to be.
  TableReader(const toml::table& table,
              std::string path,
              const std::string& source,
              const std::vector<std::string_view>& keys)
      : table_(table), path_(std::move(path)), source_(source) {
    for (const auto& [key, value] : table_) {
      if (std::find(keys.begin(), keys.end(), key.str()) == keys.end()) {
        std::string known;
        for (const std::string_view k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
        Throw("unknown key '" + Path(key.str()) + "' (known keys: " + known + ")");
      }
    }
  }

  TableReader Table(std::string_view key, const std::vector<std::string_view>& keys) const {
    const toml::node* node = Get(key);
    if (node == nullptr || !node->is_table()) Mismatch(node, Path(key), "a table");
    return TableReader(*node->as_table(), Path(key), source_, keys);
  }

  std::optional<TableReader> OptionalTable(std::string_view key,
                                           const std::vector<std::string_view>& keys) const {
    if (Get(key) == nullptr) return std::nullopt;
    return Table(key, keys);
  }

  std::string String(std::string_view key) const {
    const toml::node* node = Get(key);
    const auto* s = node != nullptr ? node->as_string() : nullptr;
    if (s == nullptr || s->get().empty()) Mismatch(node, Path(key), "a non-empty string");
    return s->get();
  }

  double Number(std::string_view key, const Range& range) const {
    return NumberAt(Get(key), Path(key), range, NumberRequirement(range));
  }

  std::optional<double> OptionalNumber(std::string_view key, const Range& range) const {
    if (Get(key) == nullptr) return std::nullopt;
    return Number(key, range);
  }

  // A number in range, or the string "off" for none.
  std::optional<double> NumberOrOff(std::string_view key, const Range& range) const {
    const toml::node* node = Get(key);
    const std::string requirement = NumberRequirement(range) + " or \"off\"";
    if (node != nullptr && node->is_string()) {
      if (node->as_string()->get() == "off") return std::nullopt;
      Mismatch(node, Path(key), requirement);
    }
    return NumberAt(node, Path(key), range, requirement);
  }

  template <typename Int>
  Int Integer(std::string_view key, std::int64_t lo, std::int64_t hi = kLargest<Int>) const {
    return static_cast<Int>(IntegerAt(Get(key), Path(key), IntRange{lo, hi}));
  }

  template <std::size_t N>
  std::array<double, N> Numbers(std::string_view key, const Range& range) const {
    return Array<double, N>(key,
                            Qualified("finite numbers", range.Text()),
                            [&](const toml::node& element, const std::string& path) {
                              return NumberAt(&element, path, range, NumberRequirement(range));
                            });
  }

  template <typename Int, std::size_t N>
  std::array<Int, N> Integers(std::string_view key,
                              std::int64_t lo,
                              std::int64_t hi = kLargest<Int>) const {
    const IntRange range{lo, hi};
    return Array<Int, N>(
        key, "integers " + range.Text(), [&](const toml::node& element, const std::string& path) {
          return static_cast<Int>(IntegerAt(&element, path, range));
        });
  }

  // [lo, hi] with lo < hi, each element in range: the box of a swarm variable.
  std::array<double, 2> NumberBounds(std::string_view key, const Range& range) const {
    return Increasing(key, Numbers<2>(key, range));
  }

  std::array<int, 2> IntegerBounds(std::string_view key, std::int64_t lo, std::int64_t hi) const {
    return Increasing(key, Integers<int, 2>(key, lo, hi));
  }

  // True when key holds the string word; any other string is rejected, naming the alternative.
  bool IsWord(std::string_view key, std::string_view word, const std::string& otherwise) const {
    const toml::node* node = Get(key);
    if (node == nullptr || !node->is_string()) return false;
    if (node->as_string()->get() == word) return true;
    Mismatch(node, Path(key), otherwise + " or \"" + std::string(word) + "\"");
  }

  bool Has(std::string_view key) const { return Get(key) != nullptr; }
  // "source: path.key", for messages built elsewhere.
  std::string Name(std::string_view key) const { return source_ + ": " + Path(key); }

  // Throws "source: path.key what".
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const {
    Throw(Path(key) + " " + what);
  }

 private:
  const toml::node* Get(std::string_view key) const { return table_.get(key); }

  std::string Path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  [[noreturn]] void Throw(const std::string& message) const {
    throw InputError(source_ + ": " + message);
  }

  // node is null for a missing key.
  [[noreturn]] void Mismatch(const toml::node* node,
                             const std::string& path,
                             const std::string& requirement) const {
    if (node == nullptr) Throw("missing key '" + path + "' (must be " + requirement + ")");
    Throw(path + " must be " + requirement + ", got " + Describe(*node));
  }

  double NumberAt(const toml::node* node,
                  const std::string& path,
                  const Range& range,
                  const std::string& requirement) const {
    std::optional<double> x;
    if (node != nullptr && node->is_integer()) {
      x = static_cast<double>(node->as_integer()->get());
    } else if (node != nullptr && node->is_floating_point()) {
      x = node->as_floating_point()->get();
    }
    if (!x || !std::isfinite(*x) || !range.Contains(*x)) Mismatch(node, path, requirement);
    return *x;
  }

  std::int64_t IntegerAt(const toml::node* node,
                         const std::string& path,
                         const IntRange& range) const {
    const auto* i = node != nullptr ? node->as_integer() : nullptr;
    if (i == nullptr || i->get() < range.lo || i->get() > range.hi) {
      Mismatch(node, path, "an integer " + range.Text());
    }
    return i->get();
  }

  // elements describes the N elements in the plural ("finite numbers > 0"); read_element reads
  // one, given its path ("approx.order[1]").
  template <typename T, std::size_t N, typename ReadElement>
  std::array<T, N> Array(std::string_view key,
                         const std::string& elements,
                         ReadElement read_element) const {
    const toml::node* node = Get(key);
    const auto* array = node != nullptr ? node->as_array() : nullptr;
    if (array == nullptr || array->size() != N) {
      Mismatch(node, Path(key), "an array of " + std::to_string(N) + " " + elements);
    }
    std::array<T, N> values;
    for (std::size_t i = 0; i < N; ++i) {
      values[i] = read_element((*array)[i], Path(key) + "[" + std::to_string(i) + "]");
    }
    return values;
  }

  template <typename T>
  std::array<T, 2> Increasing(std::string_view key, const std::array<T, 2>& bounds) const {
    if (!(bounds[0] < bounds[1])) Mismatch(Get(key), Path(key), "[lo, hi] with lo < hi");
    return bounds;
  }

  const toml::table& table_;
  std::string path_;
  const std::string& source_;
};

Vector6 State(const TableReader& boundary, std::string_view key) {
  const std::array<double, 6> values = boundary.Numbers<6>(key, kAnyNumber);
  return Vector6(values.data());
}

// A boundary state inside a primary is a mistyped file (an Earth-centred state given as
// barycentric, say), never a transfer to design. The primaries are spheres of their mean radius.
void RequireOutsidePrimaries(const TableReader& boundary,
                             std::string_view key,
                             const Vector6& state,
                             double mu,
                             const Units& units) {
  struct Primary {
    std::string_view name;
    double x;  // LU, on the synodic x axis
    double radius_km;
  };
  for (const Primary& primary :
       {Primary{"the Earth", -mu, kEarthRadiusKm}, Primary{"the Moon", 1.0 - mu, kMoonRadiusKm}}) {
    const double distance_km =
        (state.head<3>() - Vector3(primary.x, 0.0, 0.0)).norm() * units.lu_km;
    if (distance_km < primary.radius_km) {
      boundary.Fail(key,
                    "must not lie inside " + std::string(primary.name) + " (radius " +
                        ShortestDecimal(primary.radius_km) + " km), got a position " +
                        ShortestDecimal(std::round(distance_km * 1e3) / 1e3) +
                        " km from its centre");
    }
  }
}

// [target] halo = { lagrange, branch, az_km, phase }: the target as a point of a halo orbit,
// corrected under the case's mu (cr3bp/halo.h).
std::pair<HaloTarget, Vector6> ReadHaloTarget(const TableReader& target, const Case& c) {
  const TableReader halo = target.Table("halo", {"lagrange", "branch", "az_km", "phase"});
  HaloTarget h;
  h.lagrange = ParseLagrangePoint(halo.String("lagrange"), halo.Name("lagrange"));
  h.branch = ParseHaloBranch(halo.String("branch"), halo.Name("branch"));
  h.az_km = halo.Number("az_km", kPositive);
  const AmplitudeRange range = RichardsonAmplitudeRange(c.mu, h.lagrange);
  const double az = h.az_km / c.units.lu_km;
  if (!(az >= range.lo && az <= range.hi)) {
    halo.Fail("az_km",
              Format("must be in [%.1f, %.1f] km for %s (Richardson's guess: Az / gamma in "
                     "[0.02, 0.4]), got %s",
                     range.lo * c.units.lu_km,
                     range.hi * c.units.lu_km,
                     std::string(ToString(h.lagrange)).c_str(),
                     ShortestDecimal(h.az_km).c_str()));
  }
  h.phase = halo.Number("phase", {.lo = 0.0, .hi = 1.0, .hi_open = true});
  std::string error;
  const std::optional<Vector6> state = HaloTargetState(h, c.mu, c.units.lu_km, &error);
  if (!state) halo.Fail("az_km", "gives no halo orbit: " + error);
  return {h, *state};
}

// engine is the case's: the swarm's times must end before its propellant does.
ApproxSettings ReadApprox(const TableReader& approx, const Engine& engine) {
  ApproxSettings s;
  const std::array<int, 2> order = approx.Integers<int, 2>("order", 0, kMaxFourierOrder);
  s.order_delta = order[0];
  s.order_phi = order[1];
  // Absent or "off": no elevation, as in files written before it existed.
  if (approx.Has("order_cap") && !approx.IsWord("order_cap", "off", "[Nd, Np] integers")) {
    const std::array<int, 2> cap = approx.Integers<int, 2>("order_cap", 0, kMaxFourierOrder);
    if (cap[0] < order[0] || cap[1] < order[1]) {
      approx.Fail("order_cap",
                  Format("must be at least order [%d, %d] in each entry, got [%d, %d]",
                         order[0],
                         order[1],
                         cap[0],
                         cap[1]));
    }
    s.order_cap = cap;
  }
  if (const std::optional<double> gain =
          approx.OptionalNumber("elevation_min_gain", {.lo = 0.0, .hi = 1.0, .hi_open = true})) {
    s.elevation_min_gain = *gain;
  }
  // "spiral": derived from the thrust level (approx::ResolveSearchBounds).
  constexpr std::string_view kDerived = "spiral";
  if (approx.IsWord("tf_bounds", kDerived, "[lo, hi] TU")) {
    s.tf_bounds.reset();
  } else {
    const std::array<double, 2> tf = approx.NumberBounds("tf_bounds", kPositive);
    // m = 1 - (tmax/c) t reaches 0 at c/tmax; beyond it thrust/m has no meaning.
    const double burnout = 1.0 / engine.MassFlow();
    if (!(tf[1] < burnout)) {
      approx.Fail(
          "tf_bounds",
          Format("must end before the propellant runs out at c/tmax = %.6g TU, got [%s, %s]",
                 burnout,
                 ShortestDecimal(tf[0]).c_str(),
                 ShortestDecimal(tf[1]).c_str()));
    }
    s.tf_bounds = tf;
  }
  if (approx.IsWord("nrev_bounds", kDerived, "[lo, hi] integers")) {
    s.nrev_bounds.reset();
  } else {
    // The solution files the run writes hold n_rev <= kMaxNrev, and --nrev asks for no more.
    s.nrev_bounds = approx.IntegerBounds("nrev_bounds", 0, json_io::kMaxNrev);
  }
  s.a0_bounds = approx.NumberBounds("a0_bounds", kAnyNumber);
  s.c0_bounds = approx.NumberBounds("c0_bounds", kAnyNumber);
  s.harmonic_bound = approx.Number("harmonic_bound", kNonNegative);
  const TableReader tolerance = approx.Table(
      "tolerance", std::vector<std::string_view>(kTerminalNames.begin(), kTerminalNames.end()));
  for (std::size_t i = 0; i < kTerminalNames.size(); ++i) {
    s.tolerance[i] = tolerance.Number(kTerminalNames[i], kPositive);
  }
  s.min_altitude_km = approx.NumberOrOff("min_altitude_km", kNonNegative);
  s.swarm_size = approx.Integer<int>("swarm_size", 2, kMaxSwarmSize);
  s.iterations = approx.Integer<int>("iterations", 1, kMaxIterations);
  s.seed = approx.Integer<std::uint64_t>("seed", 0);
  return s;
}

std::optional<PublishedResult> ReadPublished(const TableReader& published, std::string_view key) {
  const std::optional<TableReader> result =
      published.OptionalTable(key, {"tf", "m_p", "n_rev", "source"});
  if (!result) return std::nullopt;
  // Braced initialisation reads the keys in order, so the first bad one is the one reported.
  return PublishedResult{
      result->Number("tf", kPositive),
      result->OptionalNumber("m_p", {.lo = 0.0, .lo_open = true, .hi = 1.0, .hi_open = true}),
      result->Integer<int>("n_rev", 0),
      result->String("source")};
}

// The paper's error column is between its two published results, so it needs both, with m_p.
std::optional<PublishedErrors> ReadPublishedErrors(const TableReader& published, const Case& c) {
  const std::optional<TableReader> errors =
      published.OptionalTable("errors", {"m_p_pct", "tf_pct", "n_rev"});
  if (!errors) return std::nullopt;
  if (!c.published_approx || !c.published_indirect) {
    published.Fail(
        "errors",
        "needs [published.approx] and [published.indirect]: it is the error between them");
  }
  if (!c.published_approx->m_p || !c.published_indirect->m_p) {
    errors->Fail("m_p_pct", "needs published.approx.m_p and published.indirect.m_p");
  }
  return PublishedErrors{errors->Number("m_p_pct", kAnyNumber),
                         errors->Number("tf_pct", kAnyNumber),
                         errors->Integer<int>("n_rev", std::numeric_limits<int>::min())};
}

toml::table ParseToml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
}

void WritePublished(std::ostringstream& out,
                    std::string_view table,
                    const std::optional<PublishedResult>& result) {
  if (!result) return;
  out << "\n[" << table << "]\n";
  out << "tf = " << TomlFloat(result->tf) << "\n";
  if (result->m_p) out << "m_p = " << TomlFloat(*result->m_p) << "\n";
  out << "n_rev = " << result->n_rev << "\n";
  out << "source = " << TomlString(result->source) << "\n";
}

void WritePublishedErrors(std::ostringstream& out, const std::optional<PublishedErrors>& errors) {
  if (!errors) return;
  out << "\n[published.errors]\n";
  out << "m_p_pct = " << TomlFloat(errors->m_p_pct) << "\n";
  out << "tf_pct = " << TomlFloat(errors->tf_pct) << "\n";
  out << "n_rev = " << errors->n_rev << "\n";
}

}  // namespace

Case LoadCase(const std::string& name_or_path) {
  if (name_or_path.find('/') == std::string::npos && !name_or_path.ends_with(".toml")) {
    return BuiltinCase(name_or_path);
  }
  return ParseCaseToml(ReadFile(name_or_path), name_or_path);
}

Case ParseCaseToml(std::string_view text, const std::string& source) {
  const toml::table document = ParseToml(text, source);
  const TableReader root(
      document,
      "",
      source,
      {"name", "mu", "units", "spacecraft", "boundary", "target", "approx", "published"});
  Case c;
  c.name = root.String("name");
  c.mu = root.Number("mu", {.lo = 0.0, .lo_open = true, .hi = 0.5});

  const TableReader units = root.Table("units", {"lu_km", "tu_s"});
  c.units.lu_km = units.Number("lu_km", kPositive);
  c.units.tu_s = units.Number("tu_s", kPositive);

  const TableReader spacecraft = root.Table("spacecraft", {"mass_kg", "isp_s", "thrust_n"});
  c.spacecraft.mass_kg = spacecraft.Number("mass_kg", kPositive);
  c.spacecraft.isp_s = spacecraft.Number("isp_s", kPositive);
  c.spacecraft.thrust_n = spacecraft.Number("thrust_n", kPositive);

  const TableReader boundary = root.Table("boundary", {"initial", "target"});
  c.initial = State(boundary, "initial");
  RequireOutsidePrimaries(boundary, "initial", c.initial, c.mu, c.units);
  if (const std::optional<TableReader> target = root.OptionalTable("target", {"halo"})) {
    if (boundary.Has("target")) {
      boundary.Fail("target", "and target.halo both name the target: give one of them");
    }
    std::tie(c.target_halo, c.target) = ReadHaloTarget(*target, c);
  } else {
    c.target = State(boundary, "target");
    RequireOutsidePrimaries(boundary, "target", c.target, c.mu, c.units);
  }

  c.approx = ReadApprox(root.Table("approx",
                                   {"order",
                                    "order_cap",
                                    "elevation_min_gain",
                                    "tf_bounds",
                                    "nrev_bounds",
                                    "a0_bounds",
                                    "c0_bounds",
                                    "harmonic_bound",
                                    "tolerance",
                                    "min_altitude_km",
                                    "swarm_size",
                                    "iterations",
                                    "seed"}),
                        c.engine());

  if (const std::optional<TableReader> published =
          root.OptionalTable("published", {"approx", "indirect", "errors"})) {
    c.published_approx = ReadPublished(*published, "approx");
    c.published_indirect = ReadPublished(*published, "indirect");
    c.published_errors = ReadPublishedErrors(*published, c);
  }
  return c;
}

std::string CaseToToml(const Case& c) {
  if (c.approx.seed > static_cast<std::uint64_t>(kLargestTomlInteger)) {
    throw InputError("cannot write case '" + c.name + "' as TOML: approx.seed must be <= " +
                     IntegerText(kLargestTomlInteger) + ", got " + std::to_string(c.approx.seed));
  }
  const ApproxSettings& a = c.approx;
  std::ostringstream out;
  out << "name = " << TomlString(c.name) << "\n";
  out << "mu = " << TomlFloat(c.mu) << "\n";

  out << "\n[units]\n";
  out << "lu_km = " << TomlFloat(c.units.lu_km) << "\n";
  out << "tu_s = " << TomlFloat(c.units.tu_s) << "\n";

  out << "\n[spacecraft]\n";
  out << "mass_kg = " << TomlFloat(c.spacecraft.mass_kg) << "\n";
  out << "isp_s = " << TomlFloat(c.spacecraft.isp_s) << "\n";
  out << "thrust_n = " << TomlFloat(c.spacecraft.thrust_n) << "\n";

  out << "\n[boundary]\n";
  out << "initial = " << TomlArray(c.initial, TomlFloat) << "\n";
  if (c.target_halo) {
    const HaloTarget& h = *c.target_halo;
    out << "\n[target]\n";
    out << "halo = { lagrange = " << TomlString(ToString(h.lagrange))
        << ", branch = " << TomlString(ToString(h.branch)) << ", az_km = " << TomlFloat(h.az_km)
        << ", phase = " << TomlFloat(h.phase) << " }\n";
  } else {
    out << "target = " << TomlArray(c.target, TomlFloat) << "\n";
  }

  out << "\n[approx]\n";
  out << "order = " << TomlArray(std::array{a.order_delta, a.order_phi}, IntegerText) << "\n";
  out << "order_cap = " << (a.order_cap ? TomlArray(*a.order_cap, IntegerText) : TomlString("off"))
      << "\n";
  out << "elevation_min_gain = " << TomlFloat(a.elevation_min_gain) << "\n";
  out << "tf_bounds = " << (a.tf_bounds ? TomlArray(*a.tf_bounds, TomlFloat) : TomlString("spiral"))
      << "\n";
  out << "nrev_bounds = "
      << (a.nrev_bounds ? TomlArray(*a.nrev_bounds, IntegerText) : TomlString("spiral")) << "\n";
  out << "a0_bounds = " << TomlArray(a.a0_bounds, TomlFloat) << "\n";
  out << "c0_bounds = " << TomlArray(a.c0_bounds, TomlFloat) << "\n";
  out << "harmonic_bound = " << TomlFloat(a.harmonic_bound) << "\n";
  out << "tolerance = {";
  for (std::size_t i = 0; i < kTerminalNames.size(); ++i) {
    out << (i == 0 ? " " : ", ") << kTerminalNames[i] << " = " << TomlFloat(a.tolerance[i]);
  }
  out << " }\n";
  out << "min_altitude_km = "
      << (a.min_altitude_km ? TomlFloat(*a.min_altitude_km) : TomlString("off")) << "\n";
  out << "swarm_size = " << a.swarm_size << "\n";
  out << "iterations = " << a.iterations << "\n";
  out << "seed = " << a.seed << "\n";

  WritePublished(out, "published.approx", c.published_approx);
  WritePublished(out, "published.indirect", c.published_indirect);
  WritePublishedErrors(out, c.published_errors);
  return out.str();
}

}  // namespace lt3b::cr3bp
