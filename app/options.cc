#include "app/options.h"

#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <system_error>

#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::app {

std::pair<int, int> ParseNrevRange(const std::string& text) {
  const std::optional<std::pair<int, int>> range = json_io::NrevRangeFromText(text);
  if (!range) {
    throw InputError("--nrev must be A..B or A with integers in [0, 200], got '" + text + "'");
  }
  if (range->first > range->second) {
    throw InputError("--nrev A..B needs A <= B, got '" + text + "'");
  }
  return *range;
}

CLI::Option* AddCaseOption(CLI::App* cmd, std::string* case_name, const std::string& default_help) {
  const std::string help = "built-in case (10N, 5N, 2N) or TOML file";
  return cmd->add_option(
      "--case", *case_name, default_help.empty() ? help : help + "; " + default_help);
}

void AddCaseOptions(CLI::App* cmd, CaseOptions* options, bool with_nrev) {
  AddCaseOption(cmd, &options->case_name)->required();
  // CLI11 would read "-1" into an unsigned seed as 2^64 - 1 and accept 2^64 and beyond; the seed
  // is the whole text as one std::uint64_t, or bad input.
  const CLI::Validator seed(
      [](const std::string& text) {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        return error == std::errc() && stop == end
                   ? std::string()
                   : "must be an integer in [0, 2^64 - 1], got '" + text + "'";
      },
      "UINT");
  cmd->add_option("--seed", options->seed, "swarm seed (default: the case's)")->check(seed);
  if (with_nrev) cmd->add_option("--nrev", options->nrev, "fix the number of revolutions");
  cmd->add_option("--order", options->order, "Fourier orders ND,NP (default: the case's)");
  cmd->add_option("--order-cap",
                  options->order_cap,
                  "order elevation's cap ND,NP, or 'off' (default: the case's)");
  AddProblemOptions(cmd, options);
}

void AddProblemOptions(CLI::App* cmd, CaseOptions* options) {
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
  // A cap given with the orders is checked against them, not the case's cap against them.
  if (!options.order_cap.empty()) c.approx.order_cap.reset();
  if (!options.order.empty()) cr3bp::SetFourierOrders(c, options.order, "--order");
  if (!options.order_cap.empty()) cr3bp::SetOrderCap(c, options.order_cap, "--order-cap");
  if (!options.min_altitude.empty()) {
    cr3bp::SetMinAltitude(c, options.min_altitude, "--min-altitude-km");
  }
  if (options.nrev && (*options.nrev < 0 || *options.nrev > json_io::kMaxNrev)) {
    throw InputError("--nrev must be an integer in [0, " + std::to_string(json_io::kMaxNrev) +
                     "], got " + std::to_string(*options.nrev));
  }
  return c;
}

approx::ApproxSolution ReadApproxSolution(const std::string& path, const cr3bp::Case& c) {
  return approx::ApproxSolutionFromJson(json_io::Parse(ReadFile(path), path), c, path);
}

namespace {

cr3bp::Case FileCase(const json_io::Json& document, const std::string& path) {
  const json_io::Reader file(document, path);
  const std::string name = file.String("case");
  try {
    return cr3bp::BuiltinCase(name);
  } catch (const InputError& e) {
    file.Fail("case", std::string(e.what()) + "; pass --case for a case file");
  }
}

}  // namespace

cr3bp::Case CaseOfFile(const std::string& case_name,
                       const json_io::Json& document,
                       const std::string& path) {
  return case_name.empty() ? FileCase(document, path) : cr3bp::LoadCase(case_name);
}

}  // namespace lt3b::app
