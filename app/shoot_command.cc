// lt3b shoot: the minimum-time extremal by Ceres shooting from an approximate solution
// (shooting/README.md, "The solution file").

#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"

namespace lt3b::app {

Action AddShootCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    std::string guess, out, csv;
    ShootOptions shoot;
    std::optional<double> max_wall_s;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd =
      app.add_subcommand("shoot", "minimum-time extremal by shooting from an approx file");
  cmd->add_option(
         "--case", flags->case_options.case_name, "built-in case (10N, 5N, 2N) or TOML file")
      ->required();
  cmd->add_option("--guess", flags->guess, "approx solution file (lt3b approx --out)")->required();
  cmd->add_option("--out", flags->out, "write the indirect solution JSON here");
  cmd->add_option("--csv", flags->csv, "write the extremal's samples as CSV here");
  AddShootOptions(cmd, &flags->shoot);
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    WallBudget budget(flags->max_wall_s);
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const approx::ApproxSolutionFile file = ReadApproxSolution(flags->guess, c);
    const approx::ApproxSolution approx = Reintegrate(c, file);
    std::printf("case %s from %s: N_rev %d, tf %.6f TU\n",
                c.name.c_str(),
                flags->guess.c_str(),
                file.n_rev,
                file.tf);
    const ShotExtremal shot = Shoot(c, approx, flags->shoot, flags->guess);
    budget.Disarm();
    if (!flags->out.empty()) WriteFileAtomically(flags->out, json_io::Dump(shot.json));
    if (!flags->csv.empty()) {
      WriteFileAtomically(flags->csv, shooting::TrajectoryCsv(shot.solution.trajectory));
    }
    return shot.solution.converged ? 0 : 1;
  };
}

}  // namespace lt3b::app
