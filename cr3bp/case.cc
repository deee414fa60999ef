#include "cr3bp/case.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cr3bp/dynamics.h"
#include "cr3bp/input_error.h"

namespace lt3b::cr3bp {
namespace {

constexpr double kEarthMoonMu = 0.012150582;

// Tables 2 and 3 of the paper (METHOD.md §1): a GTO perigee and a southern L1 halo y = 0 crossing.
Vector6 InitialState() {
  Vector6 s;
  s << -0.0194885114586668, -0.0160334798120511, 0.0, 8.9188819236781980, -4.0817936888187250, 0.0;
  return s;
}

Vector6 TargetState() {
  Vector6 s;
  s << 0.8233851820674670, 0.0, -0.0222775562732323, 0.0, 0.1341841702624370, 0.0;
  return s;
}

Case PaperCase(std::string name, double thrust_n) {
  Case c;
  c.name = std::move(name);
  c.mu = kEarthMoonMu;
  c.spacecraft.thrust_n = thrust_n;
  c.initial = InitialState();
  c.target = TargetState();
  return c;
}

}  // namespace

std::string ThrustCaseName(double thrust_n) {
  char name[64];
  std::snprintf(name, sizeof name, "%gN", thrust_n);
  return name;
}

Case CaseAtThrust(const Case& c, double thrust_n, const std::string& field) {
  if (!std::isfinite(thrust_n) || thrust_n <= kMinThrustN || thrust_n > kMaxThrustN) {
    char message[200];
    std::snprintf(message,
                  sizeof message,
                  "%s must be a thrust in (%g, %g] N, got %g",
                  field.c_str(),
                  kMinThrustN,
                  kMaxThrustN,
                  thrust_n);
    throw InputError(message);
  }
  Case out = c;
  out.name = ThrustCaseName(thrust_n);
  out.spacecraft.thrust_n = thrust_n;
  // Always from the spiral, also at c's own level: one rule across a sweep (at 10 N the spiral's
  // box, [1.19, 2.38] TU and N_rev [4, 6], is the built-in hand-set one to 1 %).
  out.approx.tf_bounds.reset();
  out.approx.nrev_bounds.reset();
  if (thrust_n != c.spacecraft.thrust_n) {
    out.published_approx.reset();
    out.published_indirect.reset();
    out.published_errors.reset();
  }
  return out;
}

std::vector<std::string> BuiltinCaseNames() { return {"10N", "5N", "2N"}; }

Case BuiltinCase(std::string_view name) {
  if (name == "10N") {
    Case c = PaperCase("10N", 10.0);
    c.approx.order_delta = 5;
    c.approx.order_phi = 8;
    c.published_approx = PublishedResult{1.8265, 0.1554, 5, "paper, Table 5"};
    c.published_indirect = PublishedResult{1.8065, 0.1538, 5, "Zhang et al. 2015 (paper's ref. [36])"};
    c.published_errors = PublishedErrors{1.1016, 1.1097, 0};
    return c;
  }
  if (name == "5N") {
    Case c = PaperCase("5N", 5.0);
    c.approx.order_delta = 5;
    c.approx.order_phi = 9;
    c.approx.tf_bounds.reset();  // from the thrust level: approx::ResolveSearchBounds
    c.approx.nrev_bounds.reset();
    c.published_approx = PublishedResult{3.02396, std::nullopt, 10, "paper, Table 6"};
    return c;
  }
  if (name == "2N") {
    Case c = PaperCase("2N", 2.0);
    c.approx.order_delta = 5;
    c.approx.order_phi = 9;
    c.approx.tf_bounds.reset();
    c.approx.nrev_bounds.reset();
    c.published_approx = PublishedResult{6.8730, std::nullopt, 25, "paper, Table 6"};
    return c;
  }
  throw InputError("unknown built-in case '" + std::string(name) +
                   "' (built-in cases: 10N, 5N, 2N; or give the path of a .toml case file)");
}

void SetFourierOrders(Case& c, const FourierOrders& orders, const std::string& field) {
  const auto checked = [&field](std::optional<long long> order, const std::string& shown) {
    if (!order || *order < 0 || *order > kMaxFourierOrder) {
      throw InputError(field + ": each order must be an integer in [0, " +
                       std::to_string(kMaxFourierOrder) + "], got '" + shown + "'");
    }
    return static_cast<int>(*order);
  };
  std::array<int, 2> values{};
  if (const auto* pair = std::get_if<std::array<long long, 2>>(&orders)) {
    for (int k = 0; k < 2; ++k) values[k] = checked((*pair)[k], std::to_string((*pair)[k]));
  } else {
    const std::string& text = std::get<std::string>(orders);
    const auto comma = text.find(',');
    if (comma == std::string::npos) {
      throw InputError(field + " must be ND,NP (two integers in [0, " +
                       std::to_string(kMaxFourierOrder) + "]), got '" + text + "'");
    }
    const std::array<std::string, 2> parts = {text.substr(0, comma), text.substr(comma + 1)};
    for (int k = 0; k < 2; ++k) {
      char* end = nullptr;
      const long long value = std::strtoll(parts[k].c_str(), &end, 10);
      const bool integer = !parts[k].empty() && *end == '\0';
      values[k] = checked(integer ? std::optional(value) : std::nullopt, parts[k]);
    }
  }
  c.approx.order_delta = values[0];
  c.approx.order_phi = values[1];
}

void SetMinAltitude(Case& c, const MinAltitude& km, const std::string& field) {
  std::optional<double> value;
  std::string shown;
  if (const double* number = std::get_if<double>(&km)) {
    value = *number;
    // Shortest round trip, so that the message shows exactly the value given.
    char text[32];
    shown.assign(text, std::to_chars(text, text + sizeof text, *number).ptr);
  } else {
    shown = std::get<std::string>(km);
    if (shown == "off") {
      c.approx.min_altitude_km.reset();
      return;
    }
    char* end = nullptr;
    const double parsed = std::strtod(shown.c_str(), &end);
    if (!shown.empty() && *end == '\0') value = parsed;
  }
  if (!value || !std::isfinite(*value) || *value < 0.0) {
    throw InputError(field + " must be a finite number >= 0 or 'off', got '" + shown + "'");
  }
  // The transfer starts at a perigee: a requirement above it can never be met.
  const double start_km = EarthDistance(c.initial.head<3>(), c.mu) * c.units.lu_km - kEarthRadiusKm;
  if (*value >= start_km) {
    char message[200];
    std::snprintf(message,
                  sizeof message,
                  "%s: %g km is above the initial state's altitude (%.1f km), which no thrust law "
                  "can change",
                  field.c_str(),
                  *value,
                  start_km);
    throw InputError(message);
  }
  c.approx.min_altitude_km = value;
}

}  // namespace lt3b::cr3bp
