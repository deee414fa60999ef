// lt3b shoot: the minimum-time extremal by Ceres shooting from a costate guess file (lt3b guess)
// or from an approximate solution (the file: docs/formats.md, "indirect.json").

#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "approx/solution_io.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "indirect/guess_io.h"
#include "shooting/solution_io.h"

namespace lt3b::app {
namespace {

// The file given to flag, parsed; a file that the other flag takes is refused with a line that
// names that flag: `--guess approx.json` is the mistake this catches.
json_io::Json ReadFor(const std::string& path, const std::string& flag) {
  json_io::Json j = json_io::Parse(ReadFile(path), path);
  const std::string kind = indirect::FileKind(j);
  if (flag == "--guess" && kind == "approx") {
    throw InputError(path + ": an approximate solution (kind approx) goes to --from, not --guess");
  }
  if (flag == "--from" && kind == indirect::kGuessKind) {
    throw InputError(path + ": a costate guess (kind costate_guess) goes to --guess, not --from");
  }
  return j;
}

}  // namespace

Action AddShootCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    std::string guess, from, out, csv;
    ShootOptions shoot;
    std::optional<double> max_wall_s;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "shoot", "minimum-time extremal by shooting from a costate guess or an approx file");
  AddCaseOption(cmd, &flags->case_options.case_name)->required();
  AddProblemOptions(cmd, &flags->case_options);
  CLI::Option* guess =
      cmd->add_option("--guess", flags->guess, "costate guess file (lt3b guess --out)");
  CLI::Option* from = cmd->add_option(
      "--from", flags->from, "approx solution file (lt3b approx --out): estimate, then shoot");
  guess->excludes(from);
  from->excludes(guess);
  cmd->add_option("--out", flags->out, "write the indirect solution JSON here");
  cmd->add_option("--csv", flags->csv, "write the extremal's samples as CSV here");
  AddShootOptions(cmd, &flags->shoot);
  cmd->add_option("--nrev",
                  flags->case_options.nrev,
                  "the family asked for: an extremal of another count is rotated to it");
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    WallBudget budget(flags->max_wall_s);
    const cr3bp::Case c = ResolveCase(flags->case_options);
    flags->shoot.family = flags->case_options.nrev;
    ShotExtremal shot;
    if (!flags->guess.empty()) {
      const indirect::CostateGuessFile file =
          indirect::GuessFromJson(ReadFor(flags->guess, "--guess"), c, flags->guess);
      std::printf("case %s from %s: N_rev %d, tf %.6f TU\n",
                  c.name.c_str(),
                  flags->guess.c_str(),
                  file.n_rev,
                  file.tf);
      shot = ShootFromGuess(c, file, flags->shoot, flags->guess);
    } else if (!flags->from.empty()) {
      const approx::ApproxSolution solution =
          approx::ApproxSolutionFromJson(ReadFor(flags->from, "--from"), c, flags->from);
      std::printf("case %s from %s: N_rev %d, tf %.6f TU\n",
                  c.name.c_str(),
                  flags->from.c_str(),
                  solution.n_rev,
                  solution.tf);
      shot = Shoot(c, solution, flags->shoot, flags->from);
    } else {
      throw InputError("shoot needs --guess (a costate guess file) or --from (an approx file)");
    }
    budget.Disarm();
    if (!flags->out.empty()) WriteFileAtomically(flags->out, json_io::Dump(shot.File(c)));
    if (!flags->csv.empty()) {
      WriteFileAtomically(flags->csv, shooting::TrajectoryCsv(shot.solution.trajectory));
    }
    return shot.Succeeded() ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
