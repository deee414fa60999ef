// lt3b approx: the paper's Fourier/DPSO method, then the polish that makes the terminal state
// exact.

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "approx/solution_io.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"

namespace lt3b::app {

Action AddApproxCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    std::string out, csv;
    std::optional<double> max_wall_s;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand("approx", "Fourier/DPSO approximate solution, then polish");
  AddCaseOptions(cmd, &flags->case_options);
  AddApproxOptions(cmd, &flags->approx);
  AddArrivalOption(cmd, &flags->approx.settings.arrival);
  cmd->add_option("--out", flags->out, "write the solution JSON here");
  cmd->add_option("--csv", flags->csv, "write the trajectory CSV here");
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    WallBudget budget(flags->max_wall_s);
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const ApproxRun run = RunApprox(c, flags->case_options.nrev, flags->approx);
    budget.Disarm();
    if (!flags->out.empty()) WriteFileAtomically(flags->out, json_io::Dump(run.File(c)));
    if (!flags->csv.empty()) {
      WriteFileAtomically(flags->csv, approx::TrajectoryCsv(run.solution, c.mu));
    }
    // A polish that did not reach feasibility is a numerical failure; swarm-only runs make no
    // claim of exactness.
    return (run.options.polish && !run.summary.IsSolutionUsable()) ? kExitRunFailed : 0;
  };
}

}  // namespace lt3b::app
