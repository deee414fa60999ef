// lt3b halo: a periodic halo orbit, corrected from a case's target (its z0 held) or from
// Richardson's third-order guess (cr3bp/halo_run.h; the file: docs/formats.md, "halo.json").

#include <cstdio>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/options.h"
#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/halo_run.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::app {
namespace {

std::string StateText(const cr3bp::Vector6& x) {
  return Format("[%.16f, %.16f, %.16f, %.16f, %.16f, %.16f]", x[0], x[1], x[2], x[3], x[4], x[5]);
}

void PrintRun(const cr3bp::HaloRun& run) {
  const cr3bp::Units& u = run.units;
  if (run.richardson) {
    std::printf("Richardson's guess, %s %s, Az %.1f km (Ax %.1f km): %s, period %.9f TU\n",
                std::string(cr3bp::ToString(run.lagrange)).c_str(),
                std::string(cr3bp::ToString(run.richardson->branch)).c_str(),
                run.richardson->az_km,
                run.richardson->guess.ax * u.lu_km,
                StateText(run.start).c_str(),
                run.richardson->guess.period);
  } else {
    std::printf("case %s target: %s\n", run.case_name.c_str(), StateText(run.start).c_str());
  }
  std::printf("mu %.10g (%s), %s held\n",
              run.mu,
              run.mu_from_case ? "the case's" : "--mu",
              std::string(cr3bp::ToString(run.corrector.hold)).c_str());
  std::printf("correction %s\n", run.correction.summary.BriefReport().c_str());
  if (!run.IsSolutionUsable()) {
    if (run.correction.summary.IsSolutionUsable()) std::printf("%s\n", run.failure.c_str());
    return;
  }
  const cr3bp::HaloOrbit& orbit = run.correction.orbit;
  std::printf("%s %s halo: initial %s\n",
              std::string(cr3bp::ToString(run.lagrange)).c_str(),
              std::string(cr3bp::ToString(run.branch)).c_str(),
              StateText(orbit.initial()).c_str());
  std::printf(
      "period %.12f TU (%.6f days), Jacobi constant %.12f, stability index %.6f, max |z| %.1f km\n",
      orbit.period(),
      orbit.period() * u.TimeUnitDays(),
      orbit.jacobi(),
      orbit.stability_index(),
      orbit.max_abs_z() * u.lu_km);
  std::printf(
      "one-period return of the corrected state: %.3e (RKF78, the corrector's), %.3e "
      "(DOPRI5 at 1e-14, independent)\n",
      orbit.return_error().lpNorm<Eigen::Infinity>(),
      run.dopri5_return_error);
  if (!run.target) return;
  const cr3bp::Vector6& offset = run.target_offset;
  std::printf(
      "case target from the orbit: %.3e LU (%.3f km) in position, %.3e LU/TU (%.4f m/s) in "
      "velocity\n",
      offset.head<3>().norm(),
      offset.head<3>().norm() * u.lu_km,
      offset.tail<3>().norm(),
      offset.tail<3>().norm() * u.VelocityUnitMps());
  if (run.target_return) {
    std::printf(
        "the uncorrected target after one period: %.3e LU in position, %.3e LU/TU in velocity "
        "from where it started\n",
        run.target_return->head<3>().norm(),
        run.target_return->tail<3>().norm());
  }
}

}  // namespace

Action AddHaloCommand(CLI::App& app) {
  struct Flags {
    std::string case_name, lagrange, branch, hold = "z0", out;
    std::optional<double> az_km, mu;
    int max_iterations = cr3bp::HaloCorrectorOptions{}.max_iterations;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "halo", "a periodic halo orbit from a case's target or from Richardson's guess");
  AddCaseOption(cmd,
                &flags->case_name,
                "its target is corrected (z0 held); with --az-km it gives only mu and the units "
                "(default: 10N's)");
  cmd->add_option("--lagrange", flags->lagrange, "L1 or L2, with --az-km (default L1)");
  cmd->add_option("--branch", flags->branch, "north or south, with --az-km (default south)");
  cmd->add_option("--az-km", flags->az_km, "out-of-plane amplitude of Richardson's guess, km");
  cmd->add_option("--mu", flags->mu, "mass parameter (default: the case's)");
  cmd->add_option("--hold", flags->hold, "coordinate held by the correction: z0 (default) or x0");
  cmd->add_option("--max-iterations", flags->max_iterations, "Newton corrections (default 25)");
  cmd->add_option("--out", flags->out, "write the halo JSON here");

  return [flags]() {
    const bool from_richardson =
        flags->az_km.has_value() || !flags->lagrange.empty() || !flags->branch.empty();
    if (from_richardson && !flags->az_km) {
      throw InputError("--lagrange and --branch build Richardson's guess and need --az-km");
    }
    if (!from_richardson && flags->case_name.empty()) {
      throw InputError("halo needs --case (to correct its target) or --az-km (Richardson's guess)");
    }
    const cr3bp::Case c = cr3bp::LoadCase(flags->case_name.empty() ? "10N" : flags->case_name);
    cr3bp::HaloRunOptions options;
    options.az_km = flags->az_km;
    if (from_richardson) {
      options.lagrange =
          cr3bp::ParseLagrangePoint(flags->lagrange.empty() ? "L1" : flags->lagrange, "--lagrange");
      options.branch =
          cr3bp::ParseHaloBranch(flags->branch.empty() ? "south" : flags->branch, "--branch");
    }
    options.mu = flags->mu;
    options.hold = cr3bp::ParseHaloHold(flags->hold, "--hold");
    options.max_iterations = flags->max_iterations;
    options.az_km_field = "--az-km";
    options.mu_field = "--mu";
    options.max_iterations_field = "--max-iterations";
    const cr3bp::HaloRun run = cr3bp::RunHalo(c, options);
    PrintRun(run);
    if (!run.IsSolutionUsable()) return kExitRunFailed;
    if (!flags->out.empty()) WriteFileAtomically(flags->out, json_io::Dump(cr3bp::ToJson(run)));
    return 0;
  };
}

}  // namespace lt3b::app
