#ifndef LT3B_CR3BP_JSON_IO_H_
#define LT3B_CR3BP_JSON_IO_H_

// Strict readers for the fields of lt3b's JSON files: each failure is an InputError that names the
// file and the dotted field, so a hand-edited or foreign file gets a one-line diagnosis.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/halo.h"
#include "cr3bp/state.h"
#include "cr3bp/units.h"

namespace lt3b::json_io {

using Json = nlohmann::json;

// A field reader bound to one object of one file.
class Reader {
 public:
  Reader(const Json& object, std::string source, std::string prefix = "");

  const Json& Field(const std::string& key) const;  // must exist
  bool Has(const std::string& key) const;
  Reader Object(const std::string& key) const;
  std::vector<Reader> Objects(const std::string& key) const;  // an array of objects
  double Number(const std::string& key) const;                // finite
  int Integer(const std::string& key) const;                  // fits an int
  int Integer(const std::string& key, int lo, int hi) const;  // in [lo, hi]
  bool Boolean(const std::string& key) const;
  std::string String(const std::string& key) const;
  std::vector<double> Numbers(const std::string& key,
                              std::size_t size) const;        // finite, exact size
  std::vector<double> Numbers(const std::string& key) const;  // finite, any size

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  std::string Name(const std::string& key) const;
  const Json& object_;
  std::string source_;
  std::string prefix_;
};

// Parses text as a JSON object; syntax errors name the file.
Json Parse(const std::string& text, const std::string& source);

Json ToJson(const cr3bp::Vector6& v);
Json ToJson(const cr3bp::Engine& engine);

// The "arrival" of every solution file: where its end point must be. Kind "point": the fixed
// target, state. Kind "halo": the insertion phase free on a halo, the end point X_h(tau) with tau
// in TU from halo_initial along the ballistic flow (so that another tool re-derives it from these
// numbers alone), phase_deg = 360 tau / halo_period, and target_tau the fixed target's phase.
Json PointArrivalJson(const cr3bp::Vector6& target);
Json HaloArrivalJson(const cr3bp::HaloArrival& arrival, double tau, const cr3bp::Vector6& state);
// A file's arrival read back: none for kind "point" or a file written before arrivals existed.
struct HaloArrivalRecord {
  double tau = 0.0;
  cr3bp::Vector6 halo_initial = cr3bp::Vector6::Zero();
  double halo_period = 0.0;
  double target_tau = 0.0;

  // The halo of the record, for case c's mu and guard spheres (X_h(tau) is orbit.StateAt(tau)).
  cr3bp::HaloArrival Arrival(const cr3bp::Case& c) const;
};
std::optional<HaloArrivalRecord> ReadArrival(const Reader& file);

// The header every solution file starts with: kind, case, mu, units, engine, initial, target.
Json SolutionHeader(const std::string& kind, const cr3bp::Case& c);
// Checks that a solution file's header belongs to the case (same mu, engine, boundary states).
void CheckSolutionHeader(const Reader& file, const std::string& kind, const cr3bp::Case& c);
// The file's "tf": > 0 and before the propellant runs out at full thrust (m = 1 - (tmax/c) t
// reaches 0 at c/tmax), beyond which the equations of motion divide by a mass <= 0.
double FinalTime(const Reader& file, const cr3bp::Case& c);
// The largest revolution count a file or the command line may ask for: far beyond any transfer
// the propellant allows, small enough that 2 pi N_rev keeps its precision.
inline constexpr int kMaxNrev = 200;
// "A..B" or "A", counts in [0, kMaxNrev], as {A, B} ({A, A} for "A"); A > B is returned as it is,
// for the caller's own message. nullopt for anything else.
std::optional<std::pair<int, int>> NrevRangeFromText(const std::string& text);

// Pretty-printed with full precision (17 significant digits round-trip every double). Invalid
// UTF-8 in a string (a path from the command line, say) is replaced, not an exception.
std::string Dump(const Json& j);

}  // namespace lt3b::json_io

#endif  // LT3B_CR3BP_JSON_IO_H_
