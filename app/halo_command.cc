// lt3b halo: a periodic halo orbit, corrected from a case's target (its z0 held) or from
// Richardson's third-order guess (cr3bp/halo.h; the file: docs/formats.md, "halo.json").

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/options.h"
#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/halo.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::app {
namespace {

using cr3bp::Vector6;

json_io::Json Array(const Vector6& v) { return json_io::ToJson(v); }

json_io::Json OffsetJson(const Vector6& d) {
  return {{"pos", d.head<3>().norm()}, {"vel", d.tail<3>().norm()}};
}

// The independent check: one period under the core's DOPRI5 at 1e-14 (the corrector ran RKF78),
// the largest component of the return error.
double Dopri5ReturnError(const cr3bp::HaloOrbit& orbit, double lu_km) {
  cr3bp::IntegratorOptions o = cr3bp::IntegratorOptions::WithTolerance(1e-14);
  o.stepper = cr3bp::StepperKind::kDopri5;
  cr3bp::BallisticState y0;
  for (int i = 0; i < 6; ++i) y0[i] = orbit.initial()[i];
  const cr3bp::Model model{cr3bp::Frame::kSynodic, orbit.mu(), lu_km, 0.0};
  const auto run =
      cr3bp::Propagate(cr3bp::BallisticSystem{orbit.mu()}, model, y0, 0.0, orbit.period(), o);
  if (!run.ok()) return std::nan("");
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(run.y[i] - y0[i]));
  return worst;
}

// The state one period of the corrected orbit after start, minus start (RKF78 at the corrector's
// tolerance); nullopt if the propagation failed.
std::optional<Vector6> OnePeriodReturn(const Vector6& start,
                                       const cr3bp::HaloOrbit& orbit,
                                       const cr3bp::HaloCorrectorOptions& options) {
  cr3bp::BallisticState y0;
  for (int i = 0; i < 6; ++i) y0[i] = start[i];
  const cr3bp::Model model{cr3bp::Frame::kSynodic, orbit.mu(), options.lu_km, 0.0};
  const auto run = cr3bp::Propagate(
      cr3bp::BallisticSystem{orbit.mu()}, model, y0, 0.0, orbit.period(), options.integrator);
  if (!run.ok()) return std::nullopt;
  return Vector6(Eigen::Map<const Vector6>(run.y.data()) - start);
}

std::string StateText(const Vector6& x) {
  return Format("[%.16f, %.16f, %.16f, %.16f, %.16f, %.16f]", x[0], x[1], x[2], x[3], x[4], x[5]);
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
    const double mu = flags->mu.value_or(c.mu);
    if (!(mu > 0.0 && mu <= 0.5)) {
      throw InputError(Format("--mu must be in (0, 0.5], got %g", mu));
    }
    cr3bp::HaloCorrectorOptions options;
    if (flags->hold == "z0") {
      options.hold = cr3bp::HaloHold::kZ0;
    } else if (flags->hold == "x0") {
      options.hold = cr3bp::HaloHold::kX0;
    } else {
      throw InputError("--hold must be z0 or x0, got '" + flags->hold + "'");
    }
    if (flags->max_iterations < 0 || flags->max_iterations > 1000) {
      throw InputError(
          Format("--max-iterations must be in [0, 1000], got %d", flags->max_iterations));
    }
    options.max_iterations = flags->max_iterations;
    options.lu_km = c.units.lu_km;

    json_io::Json j = {{"kind", "halo"}, {"case", c.name}};
    Vector6 start;
    // The case's own halo is the one that --arrival halo arrives on (cr3bp::CorrectCaseTarget).
    cr3bp::CaseHalo from_case;
    cr3bp::LagrangePoint point = cr3bp::LagrangePoint::kL1;
    cr3bp::HaloBranch branch = cr3bp::HaloBranch::kSouthern;
    if (from_richardson) {
      point =
          cr3bp::ParseLagrangePoint(flags->lagrange.empty() ? "L1" : flags->lagrange, "--lagrange");
      branch = cr3bp::ParseHaloBranch(flags->branch.empty() ? "south" : flags->branch, "--branch");
      const cr3bp::AmplitudeRange range = cr3bp::RichardsonAmplitudeRange(mu, point);
      const double az = *flags->az_km / c.units.lu_km;
      if (!(az >= range.lo && az <= range.hi)) {
        throw InputError(
            Format("--az-km must be in [%.1f, %.1f] km for %s (Richardson's guess: Az / gamma in "
                   "[0.02, 0.4]), got %g",
                   range.lo * c.units.lu_km,
                   range.hi * c.units.lu_km,
                   std::string(cr3bp::ToString(point)).c_str(),
                   *flags->az_km));
      }
      const cr3bp::RichardsonHalo guess = cr3bp::RichardsonGuess(mu, point, branch, az);
      start = guess.initial;
      std::printf("Richardson's guess, %s %s, Az %.1f km (Ax %.1f km): %s, period %.9f TU\n",
                  std::string(cr3bp::ToString(point)).c_str(),
                  std::string(cr3bp::ToString(branch)).c_str(),
                  *flags->az_km,
                  guess.ax * c.units.lu_km,
                  StateText(start).c_str(),
                  guess.period);
      j["richardson"] = {{"az_km", *flags->az_km},
                         {"ax_km", guess.ax * c.units.lu_km},
                         {"initial", Array(guess.initial)},
                         {"period", guess.period}};
    } else {
      start = c.target;
      // The target's side of the Moon names the point.
      point = start[0] < 1.0 - mu ? cr3bp::LagrangePoint::kL1 : cr3bp::LagrangePoint::kL2;
      std::printf("case %s target: %s\n", c.name.c_str(), StateText(start).c_str());
    }
    std::printf("mu %.10g (%s), %s held\n",
                mu,
                flags->mu ? "--mu" : "the case's",
                std::string(cr3bp::ToString(options.hold)).c_str());

    if (!from_richardson) from_case = cr3bp::CorrectCaseTarget(c, options, mu);
    const cr3bp::HaloCorrection correction =
        from_richardson ? cr3bp::CorrectHalo(start, mu, options) : from_case.correction;
    if (correction.summary.status == cr3bp::HaloStatus::kNotAPerpendicularCrossing) {
      throw InputError(
          "case " + c.name +
          ": boundary.target is not a perpendicular y = 0 crossing: " + correction.summary.message);
    }
    std::printf("correction %s\n", correction.summary.BriefReport().c_str());
    if (!correction.summary.IsSolutionUsable()) return kExitRunFailed;
    const cr3bp::HaloOrbit& orbit = correction.orbit;
    // The branch is the sign of z at the crossing with the larger |z| (Richardson's classes).
    const std::optional<Vector6> half = orbit.StateAt(0.5 * orbit.period());
    if (!half) return kExitRunFailed;
    const double z_big =
        std::abs(orbit.initial()[2]) >= std::abs((*half)[2]) ? orbit.initial()[2] : (*half)[2];
    branch = z_big < 0.0 ? cr3bp::HaloBranch::kSouthern : cr3bp::HaloBranch::kNorthern;
    const double dopri5 = Dopri5ReturnError(orbit, c.units.lu_km);
    const double days = orbit.period() * c.units.TimeUnitDays();
    std::printf("%s %s halo: initial %s\n",
                std::string(cr3bp::ToString(point)).c_str(),
                std::string(cr3bp::ToString(branch)).c_str(),
                StateText(orbit.initial()).c_str());
    std::printf(
        "period %.12f TU (%.6f days), Jacobi constant %.12f, stability index %.6f, "
        "max |z| %.1f km\n",
        orbit.period(),
        days,
        orbit.jacobi(),
        orbit.stability_index(),
        orbit.max_abs_z() * c.units.lu_km);
    std::printf(
        "one-period return of the corrected state: %.3e (RKF78, the corrector's), %.3e "
        "(DOPRI5 at 1e-14, independent)\n",
        orbit.return_error().lpNorm<Eigen::Infinity>(),
        dopri5);

    j["mu"] = mu;
    j["mu_source"] = flags->mu ? "--mu" : "case";
    j["units"] = {{"lu_km", c.units.lu_km}, {"tu_s", c.units.tu_s}};
    j["lagrange"] = std::string(cr3bp::ToString(point));
    j["branch"] = std::string(cr3bp::ToString(branch));
    j["hold"] = std::string(cr3bp::ToString(options.hold));
    j["initial"] = Array(orbit.initial());
    j["period"] = orbit.period();
    j["period_days"] = days;
    j["jacobi"] = orbit.jacobi();
    j["stability_index"] = orbit.stability_index();
    j["az_km"] = orbit.max_abs_z() * c.units.lu_km;
    json_io::Json monodromy = json_io::Json::array();
    for (int i = 0; i < 6; ++i) {
      monodromy.push_back(std::vector<double>{orbit.monodromy()(i, 0),
                                              orbit.monodromy()(i, 1),
                                              orbit.monodromy()(i, 2),
                                              orbit.monodromy()(i, 3),
                                              orbit.monodromy()(i, 4),
                                              orbit.monodromy()(i, 5)});
    }
    j["monodromy"] = monodromy;
    j["correction"] = {{"iterations", correction.summary.iterations},
                       {"residuals", correction.summary.residuals},
                       {"tolerance", options.tolerance}};
    j["return_error"] = {{"rkf78", orbit.return_error().lpNorm<Eigen::Infinity>()},
                         {"dopri5", dopri5}};
    j["target"] = nullptr;
    j["target_offset"] = nullptr;
    j["target_return_error"] = nullptr;
    if (!from_richardson) {
      const std::optional<Vector6> on_orbit = orbit.StateAt(from_case.target_tau);
      if (!on_orbit) return kExitRunFailed;
      const Vector6 offset = c.target - *on_orbit;
      const std::optional<Vector6> back = OnePeriodReturn(c.target, orbit, options);
      std::printf(
          "case target from the orbit: %.3e LU (%.3f km) in position, %.3e LU/TU "
          "(%.4f m/s) in velocity\n",
          offset.head<3>().norm(),
          offset.head<3>().norm() * c.units.lu_km,
          offset.tail<3>().norm(),
          offset.tail<3>().norm() * c.units.VelocityUnitMps());
      j["target"] = Array(c.target);
      j["target_offset"] = OffsetJson(offset);
      j["target_tau"] = from_case.target_tau;
      if (back) {
        std::printf(
            "the uncorrected target after one period: %.3e LU in position, %.3e LU/TU in "
            "velocity from where it started\n",
            back->head<3>().norm(),
            back->tail<3>().norm());
        j["target_return_error"] = OffsetJson(*back);
      }
    }
    j["integrator"] = {{"method", "RKF78, error per component <= abs + rel |y|"},
                       {"abs_tolerance", options.integrator.abs_tolerance},
                       {"rel_tolerance", options.integrator.rel_tolerance}};
    j["description"] =
        "A symmetric halo orbit of the ballistic CR3BP (synodic frame, normalised units, Earth at "
        "(-mu, 0, 0)). initial = [x, 0, z, 0, vy, 0] is its y = 0 crossing (tau = 0), period in "
        "TU: X_h(tau) is the ballistic flow of initial over tau. az_km: the largest |z| on the "
        "orbit. stability_index: (|l| + 1/|l|)/2 of the monodromy's largest eigenvalue l. "
        "target_offset: |case target - X_h(target_tau)| in position (LU) and velocity (LU/TU), "
        "target_tau the target's phase (0 unless the case names its target as a halo); "
        "target_return_error: how far the uncorrected target is from itself after one period.";
    if (!flags->out.empty()) WriteFileAtomically(flags->out, json_io::Dump(j));
    return 0;
  };
}

}  // namespace lt3b::app
