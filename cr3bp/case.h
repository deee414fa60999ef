#ifndef LT3B_CR3BP_CASE_H_
#define LT3B_CR3BP_CASE_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cr3bp/lagrange.h"
#include "cr3bp/state.h"
#include "cr3bp/units.h"

namespace lt3b::cr3bp {

// Names of the six ECRF terminal quantities, in the order of every six-vector of terminal errors
// and tolerances: [rE, thE, z, rE', thE', z'].
inline constexpr std::array<std::string_view, 6> kTerminalNames = {
    "r", "theta", "z", "rdot", "thetadot", "zdot"};

// Settings of the approximate (Fourier/DPSO) solver that belong to the case; approx/README.md
// explains how they were chosen.
struct ApproxSettings {
  int order_delta = 5;  // Nd of eq. 24
  int order_phi = 8;    // Np of eq. 24
  // Order elevation (approx/README.md, "Order elevation"): after the polish at the orders above,
  // the polish raises them toward this cap, each at least as large as its order, while tf falls
  // by more than elevation_min_gain (relative) per raise; nullopt polishes at the orders alone.
  std::optional<std::array<int, 2>> order_cap;
  double elevation_min_gain = 1e-3;
  // The swarm's box in tf (TU) and N_rev; nullopt derives it from the thrust level
  // (approx::ResolveSearchBounds).
  std::optional<std::array<double, 2>> tf_bounds = std::array{1.2, 2.4};
  std::optional<std::array<int, 2>> nrev_bounds = std::array{4, 6};
  // Swarm box of the Fourier coefficients, radians. a0 and c0 are twice the mean angles (eq. 24).
  std::array<double, 2> a0_bounds = {-2.0, 2.0};
  std::array<double, 2> c0_bounds = {2.0, 4.3};
  double harmonic_bound = 0.6;  // |a_n|, |b_n|, |c_n|, |d_n| for n >= 1
  // zeta of eq. 33, normalised units, in the order of kTerminalNames.
  std::array<double, 6> tolerance = {5e-2, 5e-2, 5e-2, 1e-1, 1e-1, 1e-1};
  // Minimum altitude over the Earth; nullopt is the paper's unconstrained problem.
  std::optional<double> min_altitude_km = 200.0;
  int swarm_size = 60;
  int iterations = 500;
  std::uint64_t seed = 1;
};

// A published result; m_p is absent where the paper printed none.
struct PublishedResult {
  double tf = 0.0;  // TU
  std::optional<double> m_p;
  int n_rev = 0;
  std::string source;
};

// The error column a paper printed beside its approximate and indirect results (Table 5):
// 100 (a - b) / b for m_p and tf and a - b for N_rev, a the approximate and b the indirect value.
// Kept as printed, to set beside the column recomputed from the printed values: for Table 5 the
// two differ, and the printed m_p and tf errors differ where always-on thrust makes them equal
// (METHOD.md §2).
struct PublishedErrors {
  double m_p_pct = 0.0;
  double tf_pct = 0.0;
  int n_rev = 0;
};

// A target named as a point of a halo orbit rather than by its state (a case file's
// [target] halo = {...}, cr3bp/case_toml.h): Case::target is then that point (HaloTargetState).
struct HaloTarget {
  LagrangePoint lagrange = LagrangePoint::kL1;
  HaloBranch branch = HaloBranch::kSouthern;
  double az_km = 0.0;  // out-of-plane amplitude of Richardson's guess
  double phase = 0.0;  // fraction of the period from the reference crossing, in [0, 1)
};

struct Case {
  std::string name;
  double mu = 0.0;
  Units units;
  Spacecraft spacecraft;
  Vector6 initial = Vector6::Zero();      // synodic
  Vector6 target = Vector6::Zero();       // synodic
  std::optional<HaloTarget> target_halo;  // how the file named the target, if as a halo
  ApproxSettings approx;
  std::optional<PublishedResult> published_approx;
  std::optional<PublishedResult> published_indirect;
  // Only with both published results, and m_p in both.
  std::optional<PublishedErrors> published_errors;

  Engine engine() const { return MakeEngine(spacecraft, units); }
};

// The thrust levels a case can be derived at, in N: (kMinThrustN, kMaxThrustN]. The issue that
// asked for them (21) sets the range; below 0.5 N a transfer takes hours per solve here and
// hundreds of revolutions, above 50 N the spiral of the search box turns less than once.
inline constexpr double kMinThrustN = 0.5;  // excluded
inline constexpr double kMaxThrustN = 50.0;

// The name of the case derived at thrust_n: "%gN" ("7N", "2.5N"), as the built-in names read.
std::string ThrustCaseName(double thrust_n);

// The case c at another thrust level, with nothing set by hand that belongs to the old one: the
// thrust (so Engine's tmax), the name (ThrustCaseName), the swarm's tf and N_rev boxes derived
// from the transverse spiral of the new level (approx::ResolveSearchBounds), and the published
// results dropped unless thrust_n is c's own. Orders, swarm and tolerances stay c's
// (approx/README.md says why they carry over). field names the input in the InputError thrown for
// a thrust outside (kMinThrustN, kMaxThrustN] ("--thrust-n", "plan.toml: axes.thrust_n").
Case CaseAtThrust(const Case& c, double thrust_n, const std::string& field);

// The overrides of a case's approximate-solver settings that the front ends offer: the command
// line's --order, --order-cap and --min-altitude-km, the Python module's order=, order_cap= and
// min_altitude_km=. One check for both, so that both print one message; field names the input in
// the InputError ("--order", "order").
//
// The Fourier orders (Nd, Np of eq. 24), each an integer in [0, kMaxFourierOrder], as the pair or
// as the command line's text "ND,NP". The bound keeps the polish's sensitivity state (7 x (3 + 2 Nd
// + 2 Np) components) within what a 2-core machine propagates in seconds.
inline constexpr int kMaxFourierOrder = 60;
using FourierOrders = std::variant<std::array<long long, 2>, std::string>;
// The orders must not exceed the case's order cap, if it has one.
void SetFourierOrders(Case& c, const FourierOrders& orders, const std::string& field);
// The order cap: orders as for SetFourierOrders, each at least the case's order, or "off" (the
// text, or the string alternative) for no elevation.
void SetOrderCap(Case& c, const FourierOrders& cap, const std::string& field);
// The minimum altitude over the Earth, km: a finite number >= 0 below the initial state's altitude
// (the transfer starts at a perigee, which no thrust law can raise), or "off" for the paper's
// unconstrained problem; as the number or as text ("200", "off").
using MinAltitude = std::variant<double, std::string>;
void SetMinAltitude(Case& c, const MinAltitude& km, const std::string& field);

// The paper's cases "10N", "5N", "2N" (METHOD.md §1 and §4).
std::vector<std::string> BuiltinCaseNames();
// Throws InputError naming the known cases for an unknown name.
Case BuiltinCase(std::string_view name);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_CASE_H_
