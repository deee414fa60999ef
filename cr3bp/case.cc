#include "cr3bp/case.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cr3bp/builtin_cases.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"

namespace lt3b::cr3bp {

std::string ThrustCaseName(double thrust_n) { return Format("%gN", thrust_n); }

Case CaseAtThrust(const Case& c, double thrust_n, const std::string& field) {
  if (!std::isfinite(thrust_n) || thrust_n <= kMinThrustN || thrust_n > kMaxThrustN) {
    throw InputError(Format("%s must be a thrust in (%g, %g] N, got %g",
                            field.c_str(),
                            kMinThrustN,
                            kMaxThrustN,
                            thrust_n));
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

std::vector<std::string> BuiltinCaseNames() {
  std::vector<std::string> names;
  for (const BuiltinCaseText& c : BuiltinCaseTexts()) names.emplace_back(c.name);
  return names;
}

Case BuiltinCase(std::string_view name) {
  for (const BuiltinCaseText& c : BuiltinCaseTexts()) {
    if (c.name == name) return ParseCaseToml(c.toml, "cases/" + std::string(name) + ".toml");
  }
  std::string names;
  for (const BuiltinCaseText& c : BuiltinCaseTexts()) {
    names += (names.empty() ? "" : ", ") + std::string(c.name);
  }
  throw InputError("unknown built-in case '" + std::string(name) + "' (built-in cases: " + names +
                   "; or give the path of a .toml case file)");
}

namespace {

std::string OrdersText(int nd, int np) {
  return "(" + std::to_string(nd) + ", " + std::to_string(np) + ")";
}

std::array<int, 2> ParseOrders(const FourierOrders& orders, const std::string& field) {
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
  return values;
}

}  // namespace

void SetFourierOrders(Case& c, const FourierOrders& orders, const std::string& field) {
  const std::array<int, 2> values = ParseOrders(orders, field);
  if (const std::optional<std::array<int, 2>>& cap = c.approx.order_cap;
      cap && (values[0] > (*cap)[0] || values[1] > (*cap)[1])) {
    throw InputError(field + ": orders " + OrdersText(values[0], values[1]) +
                     " exceed the case's order cap " + OrdersText((*cap)[0], (*cap)[1]) +
                     "; raise the cap with them");
  }
  c.approx.order_delta = values[0];
  c.approx.order_phi = values[1];
}

void SetOrderCap(Case& c, const FourierOrders& cap, const std::string& field) {
  if (const auto* text = std::get_if<std::string>(&cap); text != nullptr && *text == "off") {
    c.approx.order_cap.reset();
    return;
  }
  const std::array<int, 2> values = ParseOrders(cap, field);
  if (values[0] < c.approx.order_delta || values[1] < c.approx.order_phi) {
    throw InputError(field + ": the cap " + OrdersText(values[0], values[1]) +
                     " is below the orders " +
                     OrdersText(c.approx.order_delta, c.approx.order_phi) +
                     " (each must be at least its order)");
  }
  c.approx.order_cap = values;
}

void SetMinAltitude(Case& c, const MinAltitude& km, const std::string& field) {
  std::optional<double> value;
  std::string shown;
  if (const double* number = std::get_if<double>(&km)) {
    value = *number;
    // Shortest round trip, so that the message shows exactly the value given.
    shown = ShortestDecimal(*number);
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
    throw InputError(
        Format("%s: %g km is above the initial state's altitude (%.1f km), which no "
               "thrust law can change",
               field.c_str(),
               *value,
               start_km));
  }
  c.approx.min_altitude_km = value;
}

}  // namespace lt3b::cr3bp
