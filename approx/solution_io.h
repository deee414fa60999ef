#ifndef LT3B_APPROX_SOLUTION_IO_H_
#define LT3B_APPROX_SOLUTION_IO_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"
#include "cr3bp/json_io.h"

namespace lt3b::approx {

// The solution file of `lt3b approx` (README "The approximate solution file"); arrival: the halo
// of a free-phase solution (ApproxSolver::Options::arrival), none for the fixed target.
nlohmann::json ToJson(const ApproxSolution& solution,
                      const cr3bp::Case& c,
                      const cr3bp::IntegratorOptions& integration,
                      const cr3bp::HaloArrival* arrival = nullptr);

// The law and its timing read back from a solution file written for case c; InputError names the
// file and the field of anything missing, malformed or belonging to another case.
struct ApproxSolutionFile {
  int n_rev = 0;
  double tf = 0.0;
  FourierLaw law{0, 0};
  std::optional<json_io::HaloArrivalRecord> arrival;  // a free phase's; none for the fixed target
};
ApproxSolutionFile ApproxSolutionFromJson(const nlohmann::json& j,
                                          const cr3bp::Case& c,
                                          const std::string& source);

// The file's law re-integrated at the approx solver's polish tolerance for case c (its orders
// taken from the file, and its arrival), with its dense trajectory: what the costate estimate and
// plots take.
ApproxSolution Reintegrate(const cr3bp::Case& c, const ApproxSolutionFile& file);

// The file's law polished again under options (Options::polish off: re-integrated as it is), N_rev
// kept; a free-phase file goes on from its phase when options.arrival is set. InputError names the
// file (source) when its Fourier orders differ from options' or its n_rev from
// options.fixed_nrev.
ApproxSolution PolishFile(const cr3bp::Case& c,
                          const ApproxSolutionFile& file,
                          const std::string& source,
                          const ApproxSolver::Options& options,
                          ApproxSolver::Summary* summary,
                          const ApproxSolver::Progress& progress = {});

// t, synodic state, ECRF state, m, delta, phi and the unit thrust vector (synodic), one row per
// trajectory sample.
std::string TrajectoryCsv(const ApproxSolution& solution, double mu);

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_SOLUTION_IO_H_
