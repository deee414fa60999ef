#include "cr3bp/json_io.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "cr3bp/format.h"
#include "cr3bp/input_error.h"

namespace lt3b::json_io {

Reader::Reader(const Json& object, std::string source, std::string prefix)
    : object_(object), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (!object_.is_object()) {
    throw InputError(source_ + ": " + (prefix_.empty() ? "the file" : prefix_) +
                     " must be a JSON object");
  }
}

std::string Reader::Name(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void Reader::Fail(const std::string& key, const std::string& what) const {
  throw InputError(source_ + ": " + Name(key) + " " + what);
}

bool Reader::Has(const std::string& key) const { return object_.contains(key); }

const Json& Reader::Field(const std::string& key) const {
  const auto it = object_.find(key);
  if (it == object_.end()) Fail(key, "is missing");
  return *it;
}

Reader Reader::Object(const std::string& key) const {
  const Json& j = Field(key);
  if (!j.is_object()) Fail(key, "must be an object");
  return Reader(j, source_, Name(key));
}

std::vector<Reader> Reader::Objects(const std::string& key) const {
  const Json& j = Field(key);
  if (!j.is_array()) Fail(key, "must be an array of objects");
  std::vector<Reader> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    out.emplace_back(j[k], source_, Name(key) + "[" + std::to_string(k) + "]");
  }
  return out;
}

double Reader::Number(const std::string& key) const {
  const Json& j = Field(key);
  if (!j.is_number()) Fail(key, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(key, "must be finite");
  return v;
}

int Reader::Integer(const std::string& key) const {
  return Integer(key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
}

int Reader::Integer(const std::string& key, int lo, int hi) const {
  const Json& j = Field(key);
  if (!j.is_number_integer()) Fail(key, "must be an integer");
  // JSON integers may exceed an int: compare in their own type before converting.
  const bool in_range = j.is_number_unsigned()
                            ? hi >= 0 && j.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                            : j.get<std::int64_t>() >= lo && j.get<std::int64_t>() <= hi;
  if (!in_range) {
    Fail(key,
         "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
             j.dump());
  }
  return j.get<int>();
}

bool Reader::Boolean(const std::string& key) const {
  const Json& j = Field(key);
  if (!j.is_boolean()) Fail(key, "must be true or false");
  return j.get<bool>();
}

std::string Reader::String(const std::string& key) const {
  const Json& j = Field(key);
  if (!j.is_string()) Fail(key, "must be a string");
  return j.get<std::string>();
}

std::vector<double> Reader::Numbers(const std::string& key) const {
  const Json& j = Field(key);
  if (!j.is_array()) Fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const Json& e : j) {
    if (!e.is_number()) Fail(key, "must be an array of numbers");
    out.push_back(e.get<double>());
    if (!std::isfinite(out.back())) Fail(key, "must hold finite numbers");
  }
  return out;
}

std::vector<double> Reader::Numbers(const std::string& key, std::size_t size) const {
  std::vector<double> out = Numbers(key);
  if (out.size() != size) {
    Fail(key, "must hold " + std::to_string(size) + " numbers, got " + std::to_string(out.size()));
  }
  return out;
}

Json Parse(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e999).
    throw InputError(source + ": not valid JSON (" + e.what() + ")");
  }
}

Json ToJson(const cr3bp::Vector6& v) { return Json(std::vector<double>(v.data(), v.data() + 6)); }

Json ToJson(const cr3bp::Engine& engine) { return {{"tmax", engine.tmax}, {"c", engine.c}}; }

Json PointArrivalJson(const cr3bp::Vector6& target) {
  return {{"kind", "point"},
          {"tau", nullptr},
          {"state", ToJson(target)},
          {"halo_initial", nullptr},
          {"halo_period", nullptr}};
}

Json HaloArrivalJson(const cr3bp::HaloArrival& arrival, double tau, const cr3bp::Vector6& state) {
  return {{"kind", "halo"},
          {"tau", tau},
          {"phase_deg", 360.0 * tau / arrival.orbit.period()},
          {"state", ToJson(state)},
          {"halo_initial", ToJson(arrival.orbit.initial())},
          {"halo_period", arrival.orbit.period()},
          {"target_tau", arrival.target_tau}};
}

cr3bp::HaloArrival HaloArrivalRecord::Arrival(const cr3bp::Case& c) const {
  cr3bp::HaloCorrectorOptions options;
  options.lu_km = c.units.lu_km;
  return {cr3bp::HaloOrbit(c.mu, halo_initial, halo_period, options), target_tau};
}

std::optional<HaloArrivalRecord> ReadArrival(const Reader& file) {
  if (!file.Has("arrival")) return std::nullopt;
  const Reader arrival = file.Object("arrival");
  const std::string kind = arrival.String("kind");
  if (kind == "point") return std::nullopt;
  if (kind != "halo") arrival.Fail("kind", "must be \"point\" or \"halo\", got \"" + kind + "\"");
  HaloArrivalRecord halo;
  halo.tau = arrival.Number("tau");
  const std::vector<double> x = arrival.Numbers("halo_initial", 6);
  halo.halo_initial = Eigen::Map<const cr3bp::Vector6>(x.data());
  halo.halo_period = arrival.Number("halo_period");
  if (!(halo.halo_period > 0.0)) arrival.Fail("halo_period", "must be > 0");
  halo.target_tau = arrival.Number("target_tau");
  return halo;
}

Json SolutionHeader(const std::string& kind, const cr3bp::Case& c) {
  Json j;
  j["kind"] = kind;
  j["case"] = c.name;
  j["mu"] = c.mu;
  j["units"] = {{"lu_km", c.units.lu_km}, {"tu_s", c.units.tu_s}};
  j["engine"] = ToJson(c.engine());
  j["initial"] = ToJson(c.initial);
  j["target"] = ToJson(c.target);
  return j;
}

void CheckSolutionHeader(const Reader& file, const std::string& kind, const cr3bp::Case& c) {
  const std::string found = file.String("kind");
  if (found != kind) file.Fail("kind", "must be \"" + kind + "\", got \"" + found + "\"");
  // Relative agreement to 1e-12: the numbers were written with 17 digits from the same data.
  auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b));
  };
  if (!same(file.Number("mu"), c.mu)) file.Fail("mu", "does not match case " + c.name);
  const cr3bp::Engine engine = c.engine();
  const Reader e = file.Object("engine");
  if (!same(e.Number("tmax"), engine.tmax) || !same(e.Number("c"), engine.c)) {
    file.Fail("engine", "does not match case " + c.name);
  }
  const std::vector<double> initial = file.Numbers("initial", 6);
  const std::vector<double> target = file.Numbers("target", 6);
  for (int i = 0; i < 6; ++i) {
    if (!same(initial[i], c.initial[i])) file.Fail("initial", "does not match case " + c.name);
    if (!same(target[i], c.target[i])) file.Fail("target", "does not match case " + c.name);
  }
}

double FinalTime(const Reader& file, const cr3bp::Case& c) {
  const double tf = file.Number("tf");
  if (!(tf > 0.0)) file.Fail("tf", "must be > 0, got " + std::to_string(tf));
  const double burnout = 1.0 / c.engine().MassFlow();
  if (!(tf < burnout)) {
    file.Fail("tf",
              Format("must be < %.6g TU, when the propellant of case %s runs out (c/tmax), got "
                     "%.6g",
                     burnout,
                     c.name.c_str(),
                     tf));
  }
  return tf;
}

std::optional<std::pair<int, int>> NrevRangeFromText(const std::string& text) {
  const auto count = [](const std::string& part) -> std::optional<int> {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos ||
        part.size() > 3) {
      return std::nullopt;
    }
    const int value = std::stoi(part);
    if (value > kMaxNrev) return std::nullopt;
    return value;
  };
  const auto dots = text.find("..");
  const std::optional<int> first = count(text.substr(0, dots));
  if (dots == std::string::npos) {
    if (!first) return std::nullopt;
    return std::pair<int, int>{*first, *first};
  }
  const std::optional<int> last = count(text.substr(dots + 2));
  if (!first || !last) return std::nullopt;
  return std::pair<int, int>{*first, *last};
}

std::string Dump(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace lt3b::json_io
