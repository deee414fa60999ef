#include "app/options.h"

#include <cstdlib>

#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "cr3bp/input_error.h"

namespace lt3b::app {

std::pair<int, int> ParseNrevRange(const std::string& text) {
  using json_io::kMaxNrev;
  const auto parse = [&](const std::string& part) {
    char* end = nullptr;
    const long value = std::strtol(part.c_str(), &end, 10);
    if (part.empty() || *end != '\0' || value < 0 || value > kMaxNrev) {
      throw InputError("--nrev must be A..B or A with integers in [0, 200], got '" + text + "'");
    }
    return static_cast<int>(value);
  };
  const auto dots = text.find("..");
  if (dots == std::string::npos) {
    const int n = parse(text);
    return {n, n};
  }
  const int first = parse(text.substr(0, dots));
  const int last = parse(text.substr(dots + 2));
  if (first > last) {
    throw InputError("--nrev A..B needs A <= B, got '" + text + "'");
  }
  return {first, last};
}

void AddCaseOptions(CLI::App* cmd, CaseOptions* options, bool with_nrev) {
  cmd->add_option("--case", options->case_name, "built-in case (10N, 5N, 2N) or TOML file")
      ->required();
  // CLI11 would read "-1" into an unsigned seed as 2^64 - 1.
  const CLI::Validator digits(
      [](const std::string& text) {
        return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos
                   ? std::string()
                   : "must be an integer >= 0, got '" + text + "'";
      },
      "UINT");
  cmd->add_option("--seed", options->seed, "swarm seed (default: the case's)")->check(digits);
  if (with_nrev) cmd->add_option("--nrev", options->nrev, "fix the number of revolutions");
  cmd->add_option("--order", options->order, "Fourier orders ND,NP (default: the case's)");
  cmd->add_option("--min-altitude-km",
                  options->min_altitude,
                  "minimum altitude over the Earth in km, or 'off'");
  cmd->add_option("--thrust-n",
                  options->thrust_n,
                  "thrust in N, (0.5, 50]: the case at that level, its search box from the spiral");
}

cr3bp::Case ResolveCase(const CaseOptions& options) {
  cr3bp::Case c = cr3bp::LoadCase(options.case_name);
  if (options.thrust_n) c = cr3bp::CaseAtThrust(c, *options.thrust_n, "--thrust-n");
  if (options.seed) c.approx.seed = *options.seed;
  if (!options.order.empty()) cr3bp::SetFourierOrders(c, options.order, "--order");
  if (!options.min_altitude.empty()) {
    cr3bp::SetMinAltitude(c, options.min_altitude, "--min-altitude-km");
  }
  if (options.nrev && (*options.nrev < 0 || *options.nrev > json_io::kMaxNrev)) {
    throw InputError("--nrev must be an integer in [0, " + std::to_string(json_io::kMaxNrev) +
                     "], got " + std::to_string(*options.nrev));
  }
  return c;
}

approx::ApproxSolutionFile ReadApproxSolution(const std::string& path, const cr3bp::Case& c) {
  return approx::ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
}

}  // namespace lt3b::app
