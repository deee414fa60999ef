#include "app/stages.h"

#include <cstdio>
#include <string>
#include <utility>

#include "app/options.h"
#include "approx/solution_io.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/halo.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "validation/compare.h"

namespace lt3b::app {

void AddSwarmOptions(CLI::App* cmd, ApproxOptions* options) {
  // A validator rather than a check in the run, so that a build without pagmo refuses before
  // anything runs, with CLI11's one line.
  const CLI::Validator known(
      [](const std::string& name) -> std::string {
        const std::optional<approx::Optimizer> o = approx::OptimizerFromName(name);
        if (!o) return "must be one of " + approx::OptimizerNameList() + ", got " + name;
        if (!approx::IsBuilt(*o)) {
          return name +
                 " needs pagmo, and this build has none (LT3B_WITH_PAGMO=ON "
                 "scripts/bootstrap builds it)";
        }
        return "";
      },
      "OPTIMIZER");
  cmd->add_option_function<std::string>(
         "--optimizer",
         [options](const std::string& name) {
           options->settings.optimizer = *approx::OptimizerFromName(name);
         },
         "swarm optimiser: " + approx::OptimizerNameList() +
             " (all but dpso need a build with pagmo; default dpso)")
      ->check(known);
  cmd->add_option("--threads", options->settings.threads, "swarm threads (0 = all cores)")
      ->check(CLI::Range(0, 256));
  options->settings.optimizer_field = "--optimizer";
  options->settings.arrival_field = "--arrival";
}

void AddApproxOptions(CLI::App* cmd, ApproxOptions* options) {
  cmd->add_option("--from", options->from, "skip the swarm: polish this approx solution file");
  cmd->add_flag("--no-polish{false}", options->settings.polish, "swarm only, the paper's method");
  AddSwarmOptions(cmd, options);
  cmd->add_flag("--quiet", options->quiet, "no progress on stderr");
}

ApproxRun RunApprox(const cr3bp::Case& c, std::optional<int> nrev, const ApproxOptions& flags) {
  ApproxRun run;
  approx::ApproxSettings settings = flags.settings;
  settings.nrev = nrev;
  run.options = settings.ToOptions(c);
  const approx::ApproxSolver::Options& options = run.options;
  approx::ApproxSolver::Progress progress;
  if (!flags.quiet) {
    progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  }
  if (flags.from.empty()) {
    const approx::ApproxSolver solver(c, options);
    const approx::SearchBounds& box = solver.search_bounds();
    std::string spiral;
    if (box.spiral) {
      spiral = Format(
          " (from the transverse spiral: %.4f TU, %.2f turns)", box.spiral->t, box.spiral->turns);
    }
    const std::string n_rev =
        nrev ? "fixed at " + std::to_string(*nrev)
             : "[" + std::to_string(box.n_rev[0]) + ", " + std::to_string(box.n_rev[1]) + "]";
    std::printf("search box: tf [%.4f, %.4f] TU, N_rev %s%s\n",
                box.tf[0],
                box.tf[1],
                n_rev.c_str(),
                spiral.c_str());
    run.solution = solver.Solve(&run.summary, progress);
  } else {
    run.solution = approx::PolishFile(
        c, ReadApproxSolution(flags.from, c), flags.from, options, &run.summary, progress);
  }
  const approx::ApproxSolution& s = run.solution;
  if (!flags.from.empty() && !options.polish) {
    std::printf("%s, re-integrated as it is: %s\n",
                flags.from.c_str(),
                std::string(approx::ToString(run.summary.termination)).c_str());
  } else {
    std::printf("%s\n", run.summary.FullReport().c_str());
  }
  std::printf("case %s: N_rev %d, tf %.6f TU (%.4f days), m_p %.6f, max terminal error %.3e\n",
              c.name.c_str(),
              s.n_rev,
              s.tf,
              s.tf * c.units.TimeUnitDays(),
              s.m_p,
              s.MaxTerminalError());
  std::printf("minimum altitude: Earth %.1f km, Moon %.1f km; %lld evaluations, %.1f s\n",
              s.min_altitude.earth_km,
              s.min_altitude.moon_km,
              static_cast<long long>(s.evaluations),
              s.wall_s);
  if (s.tau) {
    const double period = options.arrival->orbit.period();
    std::printf(
        "arrival on the halo (period %.9f TU): tau %.9f TU from its reference crossing (%.3f deg "
        "of phase), %.6f TU from the fixed target's\n",
        period,
        *s.tau,
        360.0 * *s.tau / period,
        *s.tau - options.arrival->target_tau);
  }
  return run;
}

nlohmann::json ApproxRun::File(const cr3bp::Case& c) const {
  return approx::ToJson(
      solution, c, options.polish_propagation, options.arrival ? &*options.arrival : nullptr);
}

void AddShootOptions(CLI::App* cmd, ShootOptions* options) {
  options->arrival_field = "--arrival";
  cmd->add_option("--max-iterations", options->max_iterations, "Ceres iteration cap")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--dogleg", options->dogleg, "Powell's dogleg instead of Levenberg-Marquardt");
  cmd->add_option("--solve-tolerance",
                  options->solve_tolerance,
                  "RKF78 tolerance of the propagations inside the solve")
      ->check(CLI::Range(1e-15, 1e-6));
  cmd->add_option("--check-tolerance",
                  options->check_tolerance,
                  "RKF78 tolerance of the re-integration that decides converged")
      ->check(CLI::Range(1e-15, 1e-6));
  cmd->add_option("--segments",
                  options->segments,
                  "multiple shooting over K segments for the direct solve (1: single shooting)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--no-continuation",
                options->no_continuation,
                "stop after the direct solve, without the target-state continuation");
  AddArrivalOption(cmd, &options->arrival);
}

void AddArrivalOption(CLI::App* cmd, cr3bp::Arrival* arrival) {
  // A validator, so that a bad value is refused before any stage runs.
  cmd->add_option_function<std::string>(
         "--arrival",
         [arrival](const std::string& text) { *arrival = cr3bp::ParseArrival(text, "--arrival"); },
         "point (the fixed target, default) or halo (anywhere on the target's halo, the "
         "insertion phase free)")
      ->check(CLI::Validator([](const std::string& text) { return cr3bp::ArrivalError(text); },
                             "point|halo"));
}

namespace {

shooting::PipelineOptions PrintingPipelineOptions(const ShootOptions& flags) {
  shooting::PipelineOptions options = flags.ToPipelineOptions();
  options.progress = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
  return options;
}

void PrintShot(const cr3bp::Case& c, const ShotExtremal& shot);

// What both routes into the pipeline end with: the source named and the result printed.
ShotExtremal Recorded(const cr3bp::Case& c, const std::string& source, ShotExtremal shot) {
  shot.summary.record.source = source;
  PrintShot(c, shot);
  return shot;
}

}  // namespace

nlohmann::json ShotExtremal::File(const cr3bp::Case& c) const {
  nlohmann::json j = shooting::ToJson(solution,
                                      summary.record,
                                      c,
                                      summary.arrival ? &*summary.arrival : nullptr,
                                      summary.fixed_point ? &*summary.fixed_point : nullptr);
  // The extremal is of another family than the one asked for: the file says so beside it.
  if (!summary.family_missed.empty()) j["family_missed"] = summary.family_missed;
  return j;
}

ShotExtremal Shoot(const cr3bp::Case& c,
                   const approx::ApproxSolution& approx,
                   const ShootOptions& flags,
                   const std::string& source) {
  ShotExtremal shot;
  shot.solution = shooting::ShootFromThrustHistory(flags.WithArrival(c),
                                                   approx.trajectory,
                                                   approx.n_rev,
                                                   PrintingPipelineOptions(flags),
                                                   &shot.summary);
  return Recorded(c, source, std::move(shot));
}

ShotExtremal ShootFromGuess(const cr3bp::Case& c,
                            const indirect::CostateGuessFile& file,
                            const ShootOptions& flags,
                            const std::string& source) {
  if (flags.segments > 1) {
    throw InputError("--segments " + std::to_string(flags.segments) +
                     ": multiple shooting splits the approximate solution's path; give it as "
                     "--from instead of --guess");
  }
  ShotExtremal shot;
  shot.solution = shooting::ShootFromGuess(flags.WithArrival(c),
                                           file.ToGuess(),
                                           file.n_rev,
                                           PrintingPipelineOptions(flags),
                                           &shot.summary);
  return Recorded(c, source, std::move(shot));
}

shooting::RecordedExtremal ReadFollowStart(const cr3bp::Case& from_case,
                                           const std::string& path,
                                           const std::string& flag) {
  const shooting::RecordedExtremal start =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(path), path), from_case, path);
  if (!start.IsConverged() || !start.solution.converged) {
    throw InputError(flag + ": " + path + " is not a converged extremal (status " +
                     std::string(shooting::ToString(start.record.status)) + ")");
  }
  if (!start.solution.touches.empty()) {
    throw InputError(flag + ": " + path +
                     " touches the altitude bound; the continuation follows the family "
                     "without it: give its unconstrained file");
  }
  return start;
}

FollowStart ReadFollowFrom(const cr3bp::Case& c,
                           const std::string& path,
                           const ShootOptions& flags,
                           const std::string& flag) {
  if (flags.arrival != cr3bp::Arrival::kPoint) {
    throw InputError(flag + ": the continuation in thrust is of the fixed target; --arrival " +
                     std::string(cr3bp::ToString(flags.arrival)) + " is not available with it");
  }
  // The file's thrust from its engine: the same mass and exhaust velocity (the header check
  // below holds them to c's), so tmax scales with thrust. Twelve digits: the file's 17 carry the
  // rounding of tmax's normalisation, not a thrust anyone asked for.
  const json_io::Json j = json_io::Parse(ReadFile(path), path);
  const double tmax = json_io::Reader(j, path).Object("engine").Number("tmax");
  FollowStart start;
  start.path = path;
  start.from_thrust_n = std::stod(Format("%.12g", c.spacecraft.thrust_n * tmax / c.engine().tmax));
  if (start.from_thrust_n == c.spacecraft.thrust_n) {
    throw InputError(flag + ": " + path + " is at the case's own thrust (" +
                     Format("%g", start.from_thrust_n) + " N): nothing to follow");
  }
  const cr3bp::Case from_case = cr3bp::CaseAtThrust(c, start.from_thrust_n, flag + " (its engine)");
  start.extremal = ReadFollowStart(from_case, path, flag);
  return start;
}

namespace {

// Going down from 3 N to 2 N the fastest count grows from 14 to 21 (docs/ladder).
constexpr int kMaxWalkRotations = 12;

}  // namespace

ShotExtremal FollowFrom(const cr3bp::Case& c, const FollowStart& start, const ShootOptions& flags) {
  std::printf("continuation in thrust from %s: N_rev %d, tf %.9f TU at %g N\n",
              start.path.c_str(),
              start.extremal.solution.reintegration.n_rev,
              start.extremal.solution.tf,
              start.from_thrust_n);
  shooting::ThrustFollowSummary follow;
  ShotExtremal shot;
  // A family asked for (--nrev) is followed alone; otherwise, where it ends short of the
  // case's thrust, the next counts take over by rotation.
  shot.solution = shooting::WalkInThrust(shooting::ShootingProblem::FromCase(c),
                                         start.extremal.solution,
                                         start.from_thrust_n,
                                         c.spacecraft.thrust_n,
                                         PrintingPipelineOptions(flags),
                                         shooting::ThrustContinuationOptions{},
                                         flags.family ? 0 : kMaxWalkRotations,
                                         &follow);
  const shooting::ThrustContinuationTermination end = follow.thrust.termination;
  shot.summary.has_solution = end == shooting::ThrustContinuationTermination::kConverged ||
                              end == shooting::ThrustContinuationTermination::kNotConverged;
  shot.summary.record = follow.record;
  shot.summary.unconstrained = follow.unconstrained;
  shot.summary.altitude = follow.altitude;
  // The curve keeps the count (shooting/thrust_continuation.h), so a family asked for is the
  // source's: a source of another count is named, as the direct route names one.
  if (flags.family && shot.summary.has_solution &&
      shot.solution.reintegration.n_rev != *flags.family) {
    shot.summary.family_missed = Format("the continuation from %s keeps its N_rev %d, not %d",
                                        start.path.c_str(),
                                        shot.solution.reintegration.n_rev,
                                        *flags.family);
  }
  return Recorded(c, start.path, std::move(shot));
}

namespace {

void PrintShot(const cr3bp::Case& c, const ShotExtremal& shot) {
  const shooting::IndirectSolution& s = shot.solution;
  if (shot.summary.has_solution) {
    const shooting::Reintegration& r = s.reintegration;
    std::printf(
        "%s: tf %.8f TU, m_p %.6f, N_rev %d; re-integration: pos_err %.3e LU, vel_err %.3e VU, "
        "lm(tf) %.3e, H(0) %.3e, H drift %.3e; min altitude Earth %.1f km, Moon %.1f km\n",
        s.converged ? "converged" : "not converged",
        s.tf,
        s.m_p,
        r.n_rev,
        r.pos_err,
        r.vel_err,
        r.lm_tf,
        r.h0,
        r.h_drift,
        r.min_altitude.earth_km,
        r.min_altitude.moon_km);
    if (s.tau && shot.summary.arrival) {
      const double period = shot.summary.arrival->orbit.period();
      std::printf(
          "arrival on the halo (period %.9f TU): tau %.9f TU from its reference "
          "crossing (%.3f deg of phase), state [%.12f, %.12f, %.12f, %.12f, %.12f, "
          "%.12f]; |lambda(tf) . dX_h/dtau| %.3e\n",
          period,
          *s.tau,
          360.0 * *s.tau / period,
          r.arrival[0],
          r.arrival[1],
          r.arrival[2],
          r.arrival[3],
          r.arrival[4],
          r.arrival[5],
          std::abs(r.transversality));
    }
    if (const auto& fixed = shot.summary.fixed_point) {
      std::printf(
          "fixed point of the same family: tf %.8f TU, m_p %.6f, N_rev %d (%s); the free "
          "phase saves %.6e TU (%.1f s)\n",
          fixed->tf,
          fixed->m_p,
          fixed->reintegration.n_rev,
          fixed->converged ? "converged" : "not converged",
          fixed->tf - s.tf,
          (fixed->tf - s.tf) * c.units.tu_s);
    }
    switch (validation::CheckAltitudes(r.min_altitude, c.approx.min_altitude_km)) {
      case validation::AltitudeStatus::kHeld:
        break;
      case validation::AltitudeStatus::kBelowRequired:
        std::printf(
            "flag: the extremal's minimum altitude over the Earth, %.1f km, is below the "
            "case's %.1f km\n",
            r.min_altitude.earth_km,
            *c.approx.min_altitude_km);
        break;
      case validation::AltitudeStatus::kBelowSurface: {
        const bool earth = r.min_altitude.earth_km < 0.0;
        std::printf("flag: the extremal passes through the %s (minimum altitude %.1f km)\n",
                    earth ? "Earth" : "Moon",
                    earth ? r.min_altitude.earth_km : r.min_altitude.moon_km);
        break;
      }
    }
  }
  if (!shot.summary.family_missed.empty()) {
    std::printf("family not reached: %s\n", shot.summary.family_missed.c_str());
  }
}

}  // namespace

}  // namespace lt3b::app
