// lt3b scan: one minimum-time extremal per revolution count (METHOD.md §5: the families), the
// fastest that clears the case's minimum altitude, and the published results against them; the
// work is validation/scan.h's.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "validation/scan.h"

namespace lt3b::app {

Action AddScanCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    ShootOptions shoot;
    std::string nrev_range, out;
    std::optional<double> max_wall_s;
    bool no_rotation = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "scan", "one extremal per revolution count, each seeded by approx with N_rev fixed");
  // The shared --case, --seed, --order and --min-altitude-km (the altitude the extremals are
  // judged against), with their checks; --nrev is a range here.
  AddCaseOptions(cmd, &flags->case_options, /*with_nrev=*/false);
  cmd->add_option("--nrev", flags->nrev_range, "revolution counts A..B (or one count)")->required();
  cmd->add_option("--out",
                  flags->out,
                  "write the scan JSON here and each family's approx and indirect files beside it");
  AddSwarmOptions(cmd, &flags->approx);
  cmd->add_flag("--quiet", flags->approx.quiet, "no progress (swarm, curves) on stderr");
  AddShootOptions(cmd, &flags->shoot);
  cmd->add_flag("--no-rotation",
                flags->no_rotation,
                "do not reach the counts the guides missed by rotation from their neighbours");
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    const auto [first, last] = ParseNrevRange(flags->nrev_range);
    const cr3bp::Case judged = ResolveCase(flags->case_options);
    std::filesystem::path stem;
    if (!flags->out.empty()) {
      const std::filesystem::path out(flags->out);
      // The markdown report goes beside it under the same stem.
      if (out.extension() != ".json") {
        throw InputError("--out must name a .json file, got '" + flags->out + "'");
      }
      stem = out.parent_path() / out.stem();
    }
    validation::ScanOptions options;
    options.first_n_rev = first;
    options.last_n_rev = last;
    options.threads = flags->approx.settings.threads;
    options.optimizer = flags->approx.settings.optimizer;
    options.shoot = flags->shoot;
    options.out_field = "--out";
    options.rotation = !flags->no_rotation;
    // The rows' files as each row ends, beside --out: a run cut short (--max-wall-s, a kill)
    // keeps them, and a rerun reads them back instead of running those rows again.
    if (!stem.empty()) {
      options.file_stem = stem.filename().string();
      const std::filesystem::path dir = stem.parent_path();
      options.write = [dir](const std::string& name, const std::string& text) {
        WriteFileAtomically((dir / name).string(), text);
      };
      options.read = [dir](const std::string& name) -> std::optional<std::string> {
        const std::filesystem::path path = dir / name;
        if (!std::filesystem::exists(path)) return std::nullopt;
        return ReadFile(path.string());
      };
    }
    WallBudget budget(flags->max_wall_s,
                      stem.empty() ? "nothing written"
                                   : "the rows finished are beside " + flags->out +
                                         " (<stem>_nN_row.json and their files); the same "
                                         "command resumes from them");
    options.report = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    if (!flags->approx.quiet) {
      options.progress = [](const std::string& line) {
        std::fprintf(stderr, "%s\n", line.c_str());
      };
    }
    options.shoot.WithArrival(judged);  // a target off any halo fails before the first guide
    const validation::ScanResult scan = validation::Scan(judged, options);
    budget.Disarm();
    std::printf("%s", validation::ToText(judged, scan).c_str());
    if (!stem.empty()) {
      for (const auto& [name, text] : scan.files) {
        WriteFileAtomically((stem.parent_path() / name).string(), text);
      }
      WriteFileAtomically(stem.string() + ".md", validation::ToMarkdown(judged, scan));
      WriteFileAtomically(flags->out, json_io::Dump(validation::ToJson(judged, scan)));
    }
    return scan.fastest_feasible_n_rev ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
