#ifndef LT3B_APP_OPTIONS_H_
#define LT3B_APP_OPTIONS_H_

// Parsing of command-line values shared by the subcommands; each failure is an InputError naming
// the option.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/case.h"
#include "cr3bp/json_io.h"

namespace lt3b::app {

// "A..B" (0 <= A <= B <= 200) or a single count "A".
std::pair<int, int> ParseNrevRange(const std::string& text);

// The case options of the subcommands, declared and checked here only, so that every subcommand
// reads them and fails on them alike.
struct CaseOptions {
  std::string case_name;
  std::optional<std::uint64_t> seed;
  std::optional<int> nrev;
  std::string order;               // "" = the case's; else cr3bp::SetFourierOrders' text
  std::string order_cap;           // "" = the case's; else cr3bp::SetOrderCap's text
  std::string min_altitude;        // "" = the case's; else cr3bp::SetMinAltitude's text
  std::optional<double> thrust_n;  // cr3bp::CaseAtThrust; nullopt = the case's level as it is
};
// --case alone, for the subcommands whose input files fix the rest. The caller makes it required
// or states its default in default_help (halo, plot). sweep takes no case: each plan names its own.
CLI::Option* AddCaseOption(CLI::App* cmd,
                           std::string* case_name,
                           const std::string& default_help = "");
// For the subcommands that run the approximate solver: --case (required), --seed, --nrev (unless
// with_nrev is false: scan takes a range), --order, --order-cap, --min-altitude-km, --thrust-n.
void AddCaseOptions(CLI::App* cmd, CaseOptions* options, bool with_nrev = true);
// --min-altitude-km and --thrust-n: the problem's overrides, for shoot too, whose input file fixes
// the approximate solver's settings but not the problem it is solved for.
void AddProblemOptions(CLI::App* cmd, CaseOptions* options);
// The case with the command line's overrides applied.
cr3bp::Case ResolveCase(const CaseOptions& options);

// An approx solution file written for case c, re-integrated (approx::ApproxSolutionFromJson);
// InputError names the file and the field.
approx::ApproxSolution ReadApproxSolution(const std::string& path, const cr3bp::Case& c);

// The case --case names when given (case_name not empty), else the built-in case the file names
// in its "case" field; InputError names the file's field and says to pass --case for a case file.
cr3bp::Case CaseOfFile(const std::string& case_name,
                       const json_io::Json& document,
                       const std::string& path);

}  // namespace lt3b::app

#endif  // LT3B_APP_OPTIONS_H_
