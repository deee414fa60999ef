#ifndef LT3B_CR3BP_CASE_TOML_H_
#define LT3B_CR3BP_CASE_TOML_H_

#include <string>
#include <string_view>

#include "cr3bp/case.h"

namespace lt3b::cr3bp {

// Case files in TOML. A case file says exactly what it means: every table and key below is
// required unless marked optional, there are no silent defaults, and unknown keys are errors at
// every level (so a typo cannot fall back to a default). An integer is accepted where a number is
// expected; nan and inf, legal in TOML, are rejected everywhere. Integers read into int fields
// must also fit an int (<= 2147483647).
//
//   name = "10N"                       non-empty string
//   mu = 0.012150582                   in (0, 0.5]
//   [units]                            Units
//   lu_km = 384405.0                   > 0
//   tu_s = 375676.967                  > 0
//   [spacecraft]                       Spacecraft
//   mass_kg = 1500.0                   > 0, initial mass
//   isp_s = 3000.0                     > 0
//   thrust_n = 10.0                    > 0
//   [boundary]                         synodic [x, y, z, vx, vy, vz] in LU and LU/TU; neither
//   initial = [6 numbers]              position may lie inside the Earth at (-mu, 0, 0) or the Moon
//   target = [6 numbers]               at (1 - mu, 0, 0) (mean radii of cr3bp/units.h);
//                                      target is left out when [target] names a halo
//   [target]                           optional: the target as a point of a halo orbit
//   halo = { lagrange = "L1", branch = "south", az_km = 8000.0, phase = 0.0 }
//                                      HaloTarget: "L1" or "L2", "north" or "south", az_km the
//                                      amplitude of Richardson's guess (in the range of
//                                      cr3bp/halo.h), phase in [0, 1) of the period from the
//                                      reference crossing; the guess is corrected (z0 held)
//                                      under mu, and boundary.target must then be absent
//   [approx]                           ApproxSettings
//   order = [5, 8]                     [Nd, Np], integers in [0, 30]
//   tf_bounds = [1.2, 2.4]             TU, 0 < lo < hi < c/tmax, or "spiral" (from the thrust
//   level,
//                                      approx::ResolveSearchBounds)
//   nrev_bounds = [3, 8]               integers in [0, 200], lo < hi, or "spiral"
//   a0_bounds = [-2.0, 2.0]            rad, lo < hi
//   c0_bounds = [2.0, 4.3]             rad, lo < hi
//   harmonic_bound = 0.6               rad, >= 0
//   tolerance = { r = 5e-3, theta = 5e-3, z = 5e-3, rdot = 2e-2, thetadot = 2e-2, zdot = 2e-2 }
//                                      each > 0, normalised units (keys: kTerminalNames)
//   min_altitude_km = 200.0            >= 0, or "off" for the paper's unconstrained problem
//   swarm_size = 40                    integer in [2, 10000]
//   iterations = 300                   integer in [1, 100000]
//   seed = 1                           integer >= 0
//   [published.approx]                 optional PublishedResult
//   tf = 1.8265                        TU, > 0
//   m_p = 0.1554                       optional, in (0, 1)
//   n_rev = 5                          integer >= 0
//   source = "paper, Table 5"          non-empty string
//   [published.indirect]               optional, the same keys as [published.approx]
//   [published.errors]                 optional PublishedErrors, the paper's printed error column;
//                                      needs both tables above, each with m_p
//   m_p_pct = 1.1016                   finite number, percent
//   tf_pct = 1.1097                    finite number, percent
//   n_rev = 0                          integer (approximate minus indirect)
//
// Every failure is an InputError with one line that names the source, the dotted key, what is
// allowed and the bad value, e.g. "cases/bad.toml: spacecraft.thrust_n must be a finite number
// > 0, got -1"; TOML syntax errors read "source:line:column: <toml++'s description>".

// name_or_path is a built-in name ("10N", see BuiltinCaseNames) or, if it contains '/' or ends in
// ".toml", the path of a case file.
Case LoadCase(const std::string& name_or_path);

// source names the text in error messages (normally its path).
Case ParseCaseToml(std::string_view text, const std::string& source);

// Writes every field with the shortest decimals that read back exactly, so that
// ParseCaseToml(CaseToToml(c), ...) equals c field by field. Throws InputError if a field cannot
// be written as TOML (a seed above the largest TOML integer, 2^63 - 1).
std::string CaseToToml(const Case& c);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_CASE_TOML_H_
