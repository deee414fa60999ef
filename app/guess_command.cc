// lt3b guess: initial costates for an indirect solver from an approximate solution's thrust
// history (indirect/README.md, "The costate guess file").

#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "indirect/costate_estimate.h"

namespace lt3b::app {
namespace {

json_io::Json FitJson(const indirect::AngleFit& fit) {
  return {{"rms_deg", fit.rms_deg}, {"max_deg", fit.max_deg}, {"most_deg", fit.most_deg}};
}

template <typename Vector>
json_io::Json Array(const Vector& v) {
  return json_io::Json(std::vector<double>(v.data(), v.data() + v.size()));
}

}  // namespace

Action AddGuessCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    std::string from, out;
    bool no_refine = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd =
      app.add_subcommand("guess", "initial costates and tf from an approximate solution");
  cmd->add_option(
         "--case", flags->case_options.case_name, "built-in case (10N, 5N, 2N) or TOML file")
      ->required();
  cmd->add_option("--from", flags->from, "approx solution file (lt3b approx --out)")->required();
  cmd->add_option("--out", flags->out, "write the costate guess JSON here");
  cmd->add_flag("--no-refine", flags->no_refine, "the path fit alone, without the refinement");

  return [flags]() {
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const approx::ApproxSolutionFile file = ReadApproxSolution(flags->from, c);
    const approx::ApproxSolution approx = Reintegrate(c, file);

    indirect::EstimateOptions estimate_options;
    estimate_options.refine = !flags->no_refine;
    const indirect::CostateGuess guess =
        indirect::EstimateCostates(approx.trajectory, c.engine(), c.mu, c.units.lu_km, estimate_options);
    if (guess.status != indirect::EstimateStatus::kSuccess) {
      std::printf("costate estimate failed (%s): %s\n",
                  std::string(indirect::ToString(guess.status)).c_str(),
                  guess.message.c_str());
      return 1;
    }
    std::printf("case %s from %s: N_rev %d, tf %.6f TU, %zu samples\n",
                c.name.c_str(),
                flags->from.c_str(),
                file.n_rev,
                guess.tf,
                approx.trajectory.size());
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
      json_io::Json j = json_io::SolutionHeader("costate_guess", c);
      j["description"] =
          "Initial costates of the minimum-time problem (METHOD.md section 2) in the synodic "
          "frame, cost multiplier 1: H = lr.v + lv.(g(r) + h(v) + (tmax/m) alpha) - lm tmax/c + 1 "
          "with u = 1 and alpha = -lv/|lv|; lambda0 = [lr_x, lr_y, lr_z, lv_x, lv_y, lv_z, lm] at "
          "t = 0 gives H = 0 and lm(tf) = 0 on its own extremal. m is the mass fraction, time in "
          "TU. lambda0_unit = [1, lambda0] / |[1, lambda0]|. fit: angle between the extremal's "
          "thrust and the approximate solution's at its samples: time-weighted RMS, max, and the "
          "angle it stays within for most_fraction of the time.";
      j["source"] = flags->from;
      j["n_rev"] = file.n_rev;
      j["frame"] = "synodic";
      j["tf"] = guess.tf;
      j["lambda0_order"] = {"lr_x", "lr_y", "lr_z", "lv_x", "lv_y", "lv_z", "lm"};
      j["lambda0"] = Array(guess.lambda0);
      j["lambda0_unit"] = Array(guess.UnitForm());
      j["fit"] = FitJson(guess.extremal_fit);
      j["fit"]["most_fraction"] = indirect::kMostOfArc;
      j["path_fit"] = FitJson(guess.path_fit);
      j["refined"] = guess.refined;
      j["integrator"] = {{"method", "RKF78, error per component <= abs + rel |y|"},
                         {"abs_tolerance", estimate_options.propagation.abs_tolerance},
                         {"rel_tolerance", estimate_options.propagation.rel_tolerance}};
      WriteFileAtomically(flags->out, json_io::Dump(j));
    }
    return 0;
  };
}

}  // namespace lt3b::app
