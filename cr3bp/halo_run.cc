#include "cr3bp/halo_run.h"

#include <cmath>
#include <string>

#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/integrator.h"
#include "cr3bp/json_io.h"

namespace lt3b::cr3bp {
namespace {

using json_io::Json;

// The state one period of orbit after start, minus start, under integrator; none if the
// propagation failed.
std::optional<Vector6> OnePeriodReturn(const Vector6& start,
                                       const HaloOrbit& orbit,
                                       double lu_km,
                                       const IntegratorOptions& integrator) {
  BallisticState y0;
  for (int i = 0; i < 6; ++i) y0[i] = start[i];
  const Model model{Frame::kSynodic, orbit.mu(), lu_km, 0.0};
  const auto run =
      Propagate(BallisticSystem{orbit.mu()}, model, y0, 0.0, orbit.period(), integrator);
  if (!run.ok()) return std::nullopt;
  return Vector6(Eigen::Map<const Vector6>(run.y.data()) - start);
}

Json OffsetJson(const Vector6& d) {
  return {{"pos", d.head<3>().norm()}, {"vel", d.tail<3>().norm()}};
}

}  // namespace

HaloRun RunHalo(const Case& c, const HaloRunOptions& o) {
  HaloRun run;
  run.case_name = c.name;
  run.units = c.units;
  run.mu = o.mu.value_or(c.mu);
  run.mu_from_case = !o.mu.has_value();
  if (!(run.mu > 0.0 && run.mu <= 0.5)) {
    throw InputError(Format("%s must be in (0, 0.5], got %g", o.mu_field.c_str(), run.mu));
  }
  if (o.max_iterations < 0 || o.max_iterations > 1000) {
    throw InputError(Format(
        "%s must be in [0, 1000], got %d", o.max_iterations_field.c_str(), o.max_iterations));
  }
  run.corrector.hold = o.hold;
  run.corrector.max_iterations = o.max_iterations;
  run.corrector.lu_km = c.units.lu_km;
  CaseHalo from_case;
  if (o.az_km) {
    const AmplitudeRange range = RichardsonAmplitudeRange(run.mu, o.lagrange);
    const double az = *o.az_km / c.units.lu_km;
    if (!(az >= range.lo && az <= range.hi)) {
      throw InputError(
          Format("%s must be in [%.1f, %.1f] km for %s (Richardson's guess: Az / gamma in "
                 "[0.02, 0.4]), got %g",
                 o.az_km_field.c_str(),
                 range.lo * c.units.lu_km,
                 range.hi * c.units.lu_km,
                 std::string(ToString(o.lagrange)).c_str(),
                 *o.az_km));
    }
    run.richardson =
        HaloRun::Richardson{RichardsonGuess(run.mu, o.lagrange, o.branch, az), *o.az_km, o.branch};
    run.start = run.richardson->guess.initial;
    run.lagrange = o.lagrange;
    run.correction = CorrectHalo(run.start, run.mu, run.corrector);
  } else {
    run.start = c.target;
    // The target's side of the Moon names the point.
    run.lagrange = run.start[0] < 1.0 - run.mu ? LagrangePoint::kL1 : LagrangePoint::kL2;
    from_case = CorrectCaseTarget(c, run.corrector, run.mu);
    run.correction = from_case.correction;
  }
  if (run.correction.summary.status == HaloStatus::kNotAPerpendicularCrossing) {
    throw InputError("case " + c.name +
                     ": boundary.target is not a perpendicular y = 0 crossing: " +
                     run.correction.summary.message);
  }
  if (!run.correction.summary.IsSolutionUsable()) {
    run.failure = "correction " + run.correction.summary.BriefReport();
    return run;
  }
  const HaloOrbit& orbit = run.correction.orbit;
  std::string error;
  const std::optional<Vector6> half = orbit.StateAt(0.5 * orbit.period(), &error);
  if (!half) {
    run.failure = "the orbit's half-period state: " + error;
    return run;
  }
  const double z_big =
      std::abs(orbit.initial()[2]) >= std::abs((*half)[2]) ? orbit.initial()[2] : (*half)[2];
  run.branch = z_big < 0.0 ? HaloBranch::kSouthern : HaloBranch::kNorthern;
  // The independent check: DOPRI5 at 1e-14, where the corrector ran RKF78.
  IntegratorOptions dopri5 = IntegratorOptions::WithTolerance(1e-14);
  dopri5.stepper = StepperKind::kDopri5;
  const std::optional<Vector6> back =
      OnePeriodReturn(orbit.initial(), orbit, c.units.lu_km, dopri5);
  run.dopri5_return_error = back ? back->lpNorm<Eigen::Infinity>() : std::nan("");
  if (!o.az_km) {
    const std::optional<Vector6> on_orbit = orbit.StateAt(from_case.target_tau, &error);
    if (!on_orbit) {
      run.failure = "the target's phase on the orbit: " + error;
      return run;
    }
    run.target = c.target;
    run.target_tau = from_case.target_tau;
    run.target_offset = c.target - *on_orbit;
    run.target_return =
        OnePeriodReturn(c.target, orbit, run.corrector.lu_km, run.corrector.integrator);
  }
  return run;
}

Json ToJson(const HaloRun& run) {
  const HaloOrbit& orbit = run.correction.orbit;
  Json j = {{"kind", "halo"}, {"case", run.case_name}};
  if (run.richardson) {
    const RichardsonHalo& guess = run.richardson->guess;
    j["richardson"] = {{"az_km", run.richardson->az_km},
                       {"ax_km", guess.ax * run.units.lu_km},
                       {"initial", json_io::ToJson(guess.initial)},
                       {"period", guess.period}};
  }
  j["mu"] = run.mu;
  j["mu_source"] = run.mu_from_case ? "case" : "given";
  j["units"] = {{"lu_km", run.units.lu_km}, {"tu_s", run.units.tu_s}};
  j["lagrange"] = std::string(ToString(run.lagrange));
  j["branch"] = std::string(ToString(run.branch));
  j["hold"] = std::string(ToString(run.corrector.hold));
  j["initial"] = json_io::ToJson(orbit.initial());
  j["period"] = orbit.period();
  j["period_days"] = orbit.period() * run.units.TimeUnitDays();
  j["jacobi"] = orbit.jacobi();
  j["stability_index"] = orbit.stability_index();
  j["az_km"] = orbit.max_abs_z() * run.units.lu_km;
  Json monodromy = Json::array();
  for (int i = 0; i < 6; ++i) {
    Json row = Json::array();
    for (int k = 0; k < 6; ++k) row.push_back(orbit.monodromy()(i, k));
    monodromy.push_back(row);
  }
  j["monodromy"] = monodromy;
  j["correction"] = {{"iterations", run.correction.summary.iterations},
                     {"residuals", run.correction.summary.residuals},
                     {"tolerance", run.corrector.tolerance}};
  j["return_error"] = {{"rkf78", orbit.return_error().lpNorm<Eigen::Infinity>()},
                       {"dopri5", run.dopri5_return_error}};
  j["target"] = run.target ? json_io::ToJson(*run.target) : Json();
  j["target_offset"] = run.target ? OffsetJson(run.target_offset) : Json();
  j["target_return_error"] = run.target_return ? OffsetJson(*run.target_return) : Json();
  if (run.target) j["target_tau"] = run.target_tau;
  j["integrator"] = {{"method", "RKF78, error per component <= abs + rel |y|"},
                     {"abs_tolerance", run.corrector.integrator.abs_tolerance},
                     {"rel_tolerance", run.corrector.integrator.rel_tolerance}};
  j["description"] =
      "A symmetric halo orbit of the ballistic CR3BP (synodic frame, normalised units, Earth at "
      "(-mu, 0, 0)). initial = [x, 0, z, 0, vy, 0] is its y = 0 crossing (tau = 0), period in "
      "TU: X_h(tau) is the ballistic flow of initial over tau. az_km: the largest |z| on the "
      "orbit. stability_index: (|l| + 1/|l|)/2 of the monodromy's largest eigenvalue l. "
      "target_offset: |case target - X_h(target_tau)| in position (LU) and velocity (LU/TU), "
      "target_tau the target's phase (0 unless the case names its target as a halo); "
      "target_return_error: how far the uncorrected target is from itself after one period. "
      "mu_source: case (the case's mu) or given (set for this run).";
  return j;
}

HaloOrbit HaloOrbitFromJson(const Json& j, const std::string& source) {
  const json_io::Reader file(j, source);
  if (file.String("kind") != "halo") {
    file.Fail("kind", "must be \"halo\", got \"" + file.String("kind") + "\"");
  }
  const double mu = file.Number("mu");
  if (!(mu > 0.0 && mu <= 0.5)) file.Fail("mu", Format("must be in (0, 0.5], got %g", mu));
  const std::vector<double> x = file.Numbers("initial", 6);
  const Vector6 initial = Eigen::Map<const Vector6>(x.data());
  if (initial[1] != 0.0 || initial[3] != 0.0 || initial[5] != 0.0) {
    file.Fail("initial", "must be a y = 0 crossing [x, 0, z, 0, vy, 0]");
  }
  const double period = file.Number("period");
  if (!(period > 0.0)) file.Fail("period", Format("must be positive, got %g", period));
  HaloCorrectorOptions options;
  options.lu_km = file.Object("units").Number("lu_km");
  if (!(options.lu_km > 0.0)) file.Fail("units.lu_km", "must be positive");
  const json_io::Reader integrator = file.Object("integrator");
  options.integrator.abs_tolerance = integrator.Number("abs_tolerance");
  options.integrator.rel_tolerance = integrator.Number("rel_tolerance");
  std::string error;
  if (!options.IsValid(&error)) file.Fail("integrator", error);
  HaloOrbit orbit(mu, initial, period, options);
  if (!orbit.Characterize(&error)) file.Fail("initial", "one period does not propagate: " + error);
  return orbit;
}

}  // namespace lt3b::cr3bp
