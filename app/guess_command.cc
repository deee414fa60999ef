// lt3b guess: initial costates for an indirect solver from an approximate solution's thrust
// history (indirect/README.md, "EstimateCostates"; the file: docs/formats.md, "guess.json").

#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "indirect/costate_estimate.h"
#include "indirect/guess_io.h"

namespace lt3b::app {
Action AddGuessCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    std::string from, out;
    bool no_refine = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd =
      app.add_subcommand("guess", "initial costates and tf from an approximate solution");
  AddCaseOption(cmd, &flags->case_options.case_name)->required();
  cmd->add_option("--from", flags->from, "approx solution file (lt3b approx --out)")->required();
  cmd->add_option("--out", flags->out, "write the costate guess JSON here");
  cmd->add_flag("--no-refine", flags->no_refine, "the path fit alone, without the refinement");

  return [flags]() {
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const approx::ApproxSolution solution = ReadApproxSolution(flags->from, c);

    indirect::EstimateOptions estimate_options;
    estimate_options.refine = !flags->no_refine;
    const indirect::CostateGuess guess = indirect::EstimateCostates(
        solution.trajectory, c.engine(), c.mu, c.units.lu_km, estimate_options);
    if (guess.status != indirect::EstimateStatus::kSuccess) {
      std::printf("costate estimate failed (%s): %s\n",
                  std::string(indirect::ToString(guess.status)).c_str(),
                  guess.message.c_str());
      return kExitRunFailed;
    }
    std::printf("case %s from %s: N_rev %d, tf %.6f TU, %zu samples\n",
                c.name.c_str(),
                flags->from.c_str(),
                solution.n_rev,
                guess.tf,
                solution.trajectory.size());
    const double most_pct = 100 * indirect::kMostOfArc;
    std::printf(
        "-lv along the approx path vs its thrust: %.3f deg RMS, %.3f deg max, within "
        "%.3f deg for %.0f%% of the time (closed-form fit: mean sin^2 %.3e, next %.3e)\n",
        guess.path_fit.rms_deg,
        guess.path_fit.max_deg,
        guess.path_fit.most_deg,
        most_pct,
        guess.fit_eigenvalue,
        guess.second_eigenvalue);
    std::printf(
        "extremal thrust vs approx: %.3f deg RMS, %.3f deg max, within %.3f deg for %.0f%% "
        "of the time; refinement %s after %d iterations\n",
        guess.extremal_fit.rms_deg,
        guess.extremal_fit.max_deg,
        guess.extremal_fit.most_deg,
        most_pct,
        guess.refined ? "kept" : "not kept",
        guess.refinement_iterations);
    std::printf("lambda0 [lr, lv, lm] = [%.10g, %.10g, %.10g, %.10g, %.10g, %.10g, %.10g]\n",
                guess.lambda0[0],
                guess.lambda0[1],
                guess.lambda0[2],
                guess.lambda0[3],
                guess.lambda0[4],
                guess.lambda0[5],
                guess.lambda0[6]);
    if (!flags->out.empty()) {
      WriteFileAtomically(flags->out,
                          json_io::Dump(indirect::GuessToJson(
                              guess, c, solution.n_rev, flags->from, estimate_options)));
    }
    return 0;
  };
}

}  // namespace lt3b::app
