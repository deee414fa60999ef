#ifndef LT3B_APPROX_SOLUTION_IO_H_
#define LT3B_APPROX_SOLUTION_IO_H_

#include <nlohmann/json.hpp>
#include <string>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"

namespace lt3b::approx {

// The solution file of `lt3b approx` (README "The approximate solution file"); arrival: the halo
// of a free-phase solution (ApproxSolver::Options::arrival), none for the fixed target.
nlohmann::json ToJson(const ApproxSolution& solution,
                      const cr3bp::Case& c,
                      const cr3bp::IntegratorOptions& integration,
                      const cr3bp::HaloArrival* arrival = nullptr);

// The solution a file written for case c states, re-derived from its numbers: its law, N_rev and
// tf (and tau, on the halo of its arrival) re-integrated at the approx solver's polish tolerance
// with the file's Fourier orders, so that every figure and the dense trajectory the costate
// estimate and plots take are recomputed, not trusted. InputError names the file and the field of
// anything missing, malformed or belonging to another case.
ApproxSolution ApproxSolutionFromJson(const nlohmann::json& j,
                                      const cr3bp::Case& c,
                                      const std::string& source);

// A solution read from its file (file) polished again under options (Options::polish off:
// re-integrated as it is), N_rev kept; a free-phase one goes on from its phase when
// options.arrival is set. The file's law is padded with zero harmonics up to options' orders and
// then elevated as options say; InputError names the file (source) when its Fourier orders exceed
// options' orders and cap, or its n_rev differs from options.fixed_nrev.
ApproxSolution PolishFile(const cr3bp::Case& c,
                          const ApproxSolution& file,
                          const std::string& source,
                          const ApproxSolver::Options& options,
                          ApproxSolver::Summary* summary,
                          const ApproxSolver::Progress& progress = {});

// t, synodic state, ECRF state, m, delta, phi and the unit thrust vector (synodic), one row per
// trajectory sample.
std::string TrajectoryCsv(const ApproxSolution& solution, double mu);

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_SOLUTION_IO_H_
