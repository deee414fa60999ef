#include "validation/ephemeris_transfer.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "ephemeris/frame.h"
#include "ephemeris/min_time_system.h"
#include "shooting/solution_io.h"

namespace lt3b::validation {
namespace {

using json_io::Json;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

Json Array(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// The lowest altitude over the Earth at the accepted steps of an inertial trajectory, km: an
// upper bound on the perigees' (no event locates them), to say whether the extremal dips below
// the surface, as the unconstrained CR3BP ones of 10 N do.
double LowestStepAltitudeKm(const cr3bp::Trajectory& inertial, double lu_km) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const cr3bp::TrajectorySample& s : inertial.samples) {
    lowest = std::min(lowest, s.state.head<3>().norm() * lu_km - cr3bp::kEarthRadiusKm);
  }
  return lowest;
}

}  // namespace

EphemerisTransfer RunEphemerisTransfer(const json_io::Json& document,
                                       const std::string& source,
                                       const cr3bp::Case& c,
                                       const ephemeris::Epoch& epoch,
                                       const EphemerisTransferOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const json_io::Reader file(document, source);
  const std::string kind = file.String("kind");
  if (kind != "indirect") {
    file.Fail("kind",
              "must be \"indirect\" (a CR3BP minimum-time extremal) to be taken to the "
              "ephemeris model, got \"" +
                  kind + "\"");
  }
  if (file.Has("touches") && !file.Field("touches").empty()) {
    file.Fail("touches",
              "must be empty: the ephemeris shooting has no altitude bound (use the extremal "
              "without it, the file's _unconstrained sibling)");
  }
  if (json_io::ReadArrival(file)) {
    file.Fail("arrival",
              "must be the fixed target: a free insertion phase cannot be taken to the "
              "ephemeris model");
  }
  const shooting::RecordedExtremal extremal =
      shooting::IndirectSolutionFromJson(document, c, source);
  if (!extremal.IsConverged()) file.Fail("converged", "must be true to be taken to the ephemeris");
  const shooting::IndirectSolution& s = extremal.solution;
  EphemerisTransfer out;
  out.source = source;
  out.epoch = epoch;
  out.cr3bp_tf = s.tf;
  out.cr3bp_m_p = s.m_p;
  out.cr3bp_n_rev = s.reintegration.n_rev;
  out.cr3bp_trajectory = s.trajectory;
  out.cr3bp_min_altitude_km = s.reintegration.min_altitude.earth_km;
  const shooting::EphemerisProblem problem = shooting::EphemerisProblem::FromCase(
      c, epoch, s.tf + options.table_margin_tu, options.epoch_field);

  // Open loop: the image's costates from the fixed map's departure, in the full model.
  const shooting::UnitCostate z = shooting::MappedUnitCostate(problem, s.lambda0);
  const shooting::Reintegration open =
      shooting::ReintegrateEphemeris(problem,
                                     options.shooting.reintegration,
                                     shooting::ToMultiplierOne(z),
                                     s.tf,
                                     1.0,
                                     nullptr,
                                     nullptr);
  out.open_loop.status = open.status;
  out.open_loop.position_km = open.pos_err * c.units.lu_km;
  out.open_loop.velocity_mps = open.vel_err * c.units.VelocityUnitMps();

  out.continuation =
      shooting::ContinueToEphemeris(problem, options.shooting, options.arclength, s.lambda0, s.tf);
  out.wall_s = Seconds(start);
  return out;
}

json_io::Json EphemerisTransferToJson(const EphemerisTransfer& transfer,
                                      const cr3bp::Case& c,
                                      const EphemerisTransferOptions& options) {
  const shooting::EphemerisSolution& s = transfer.continuation.solution;
  const shooting::EphemerisProblem problem = shooting::EphemerisProblem::FromCase(
      c, transfer.epoch, s.tf + options.table_margin_tu, options.epoch_field);
  const shooting::BoundaryPoint departure = problem.Departure(s.eps);
  const shooting::BoundaryPoint arrival = problem.Target(s.tf, s.eps);
  Json j = json_io::SolutionHeader("ephemeris", c);
  j["description"] =
      "A minimum-time extremal in the Earth-Moon-Sun point-mass model: Earth-centred inertial, "
      "EME2000 (GCRS) axes; positions in LU = units.lu_km, velocities in LU/TU, t in TU = "
      "units.tu_s after epoch (TDB). Accelerations: -(1 - mu) r/|r|^3 - sum over Moon, Sun of "
      "gm (d/|d|^3 + r_b/|r_b|^3), d = r - r_b, gm_moon = mu, gm_sun = model.sun_gm (normalised); "
      "Moon by eraMoon98, Sun by -eraEpv00's heliocentric Earth (au = 149597870.7 km, day = "
      "86400 s); thrust engine.tmax / m along -lv/|lv|, m' = -engine.tmax / engine.c. "
      "Integrate y = [departure, 1, lambda0] (costates conjugate to the normalised inertial "
      "state, cost multiplier 1) over [0, tf] with lr' = -G lv, lv' = -lr, lm' = -tmax |lv| / "
      "m^2: it ends at arrival. initial and target are the case's synodic states it was mapped "
      "from.";
  j["model"] = {{"name", "Earth, Moon, Sun point masses"},
                {"moon", "eraMoon98"},
                {"sun", "eraEpv00"},
                {"eps", s.eps},
                {"earth_gm", 1.0 - c.mu},
                {"moon_gm", c.mu},
                {"sun_gm", problem.model.sun_gm()},
                {"sun_gm_km3s2", ephemeris::kSunGmKm3s2},
                {"table_step_s", ephemeris::kTableStepS},
                {"table_stencil", ephemeris::kTableStencil}};
  j["epoch"] = ephemeris::FormatEpoch(transfer.epoch, 3);
  j["time_scale"] = "TDB";
  j["frame"] = "EME2000";
  j["center"] = "EARTH";
  j["costate_scale"] = "cost multiplier 1";
  j["departure"] = Array(departure.x);
  j["departure_km"] = Array(problem.InKm(departure.x));
  j["arrival"] = Array(arrival.x);
  j["arrival_km"] = Array(problem.InKm(arrival.x));
  j["arrival_epoch"] = ephemeris::FormatEpoch(transfer.epoch.Plus(s.tf * c.units.tu_s), 3);
  j["maps"] =
      "departure: the case's initial state by the fixed-LU map at epoch; arrival: the case's "
      "target by the pulsating map at epoch + tf (ephemeris/README.md)";
  j["converged"] = transfer.continuation.IsSolutionUsable();
  j["status"] = std::string(shooting::ToString(transfer.continuation.summary.status));
  j["message"] = transfer.continuation.summary.message;
  j["tf"] = s.tf;
  j["tf_days"] = s.tf * c.units.TimeUnitDays();
  j["m_p"] = s.m_p;
  j["lambda0"] = Array(s.lambda0);
  const shooting::Reintegration& r = s.reintegration;
  j["reintegration"] = {
      {"pos_err", r.pos_err},
      {"vel_err", r.vel_err},
      {"pos_err_km", r.pos_err * c.units.lu_km},
      {"vel_err_mps", r.vel_err * c.units.VelocityUnitMps()},
      {"lm_tf", r.lm_tf},
      {"terminal_condition", s.terminal_condition},
      {"lowest_step_altitude_km", LowestStepAltitudeKm(s.trajectory, c.units.lu_km)}};
  if (transfer.continuation.summary.tolerances) {
    const shooting::SolveTolerances& t = *transfer.continuation.summary.tolerances;
    j["tolerances"] = {{"solve_abs", t.solve_abs},
                       {"solve_rel", t.solve_rel},
                       {"check_abs", t.check_abs},
                       {"check_rel", t.check_rel},
                       {"pos_err_lu", t.position},
                       {"vel_err_vu", t.velocity},
                       {"residual", t.residual}};
  }
  j["cr3bp"] = {{"source", transfer.source},
                {"tf", transfer.cr3bp_tf},
                {"m_p", transfer.cr3bp_m_p},
                {"n_rev", transfer.cr3bp_n_rev}};
  j["open_loop"] = {{"status", std::string(indirect::ToString(transfer.open_loop.status))},
                    {"miss_km", transfer.open_loop.position_km},
                    {"miss_mps", transfer.open_loop.velocity_mps}};
  const shooting::ArclengthSummary& curve = transfer.continuation.curve;
  Json path = Json::array();
  for (const shooting::ArclengthPoint& p : curve.path) {
    path.push_back({{"eps", p.w[shooting::kUnitCostateSize + 1]},
                    {"tf", p.w[shooting::kUnitCostateSize]},
                    {"corrector_iterations", p.corrector_iterations}});
  }
  j["continuation"] = {{"termination", std::string(shooting::ToString(curve.termination))},
                       {"message", curve.message},
                       {"points", static_cast<int>(curve.path.size())},
                       {"rejected_steps", curve.rejected_steps},
                       {"turning_points", curve.turning_points},
                       {"evaluations", curve.evaluations},
                       {"wall_s", curve.wall_s},
                       {"path", path}};
  j["final_solve"] = {{"iterations", transfer.continuation.summary.iterations},
                      {"wall_s", transfer.continuation.summary.wall_s}};
  j["wall_s"] = transfer.wall_s;
  return j;
}

std::string EphemerisTransferReport(const EphemerisTransfer& transfer, const cr3bp::Case& c) {
  const shooting::EphemerisSolution& s = transfer.continuation.solution;
  const shooting::ArclengthSummary& curve = transfer.continuation.curve;
  const double day = c.units.TimeUnitDays();
  std::string text = "# " + c.name + " in the ephemeris model from " +
                     ephemeris::FormatEpoch(transfer.epoch, 0) + " TDB\n\n";
  text += "From `" + transfer.source + "` (N_rev " + std::to_string(transfer.cr3bp_n_rev) +
          "). Earth, Moon (eraMoon98) and Sun (eraEpv00) point masses, Earth-centred EME2000.\n\n";
  text += Format(
      "Open loop (the CR3BP extremal's image flown in the ephemeris model for its tf): misses "
      "the mapped target by %.3f km and %.4f m/s (%s).\n\n",
      transfer.open_loop.position_km,
      transfer.open_loop.velocity_mps,
      std::string(indirect::ToString(transfer.open_loop.status)).c_str());
  text += "| | tf (TU) | tf (days) | m_p |\n|---|---:|---:|---:|\n";
  text += Format("| CR3BP | %.8f | %.5f | %.6f |\n",
                 transfer.cr3bp_tf,
                 transfer.cr3bp_tf * day,
                 transfer.cr3bp_m_p);
  text += Format("| ephemeris | %.8f | %.5f | %.6f |\n", s.tf, s.tf * day, s.m_p);
  text += Format("| difference | %+.8f | %+.5f | %+.6f |\n\n",
                 s.tf - transfer.cr3bp_tf,
                 (s.tf - transfer.cr3bp_tf) * day,
                 s.m_p - transfer.cr3bp_m_p);
  text += Format("Re-converged: %s at eps = %g; %s\n\n",
                 transfer.continuation.IsSolutionUsable() ? "yes" : "no",
                 s.eps,
                 transfer.continuation.summary.BriefReport().c_str());
  text += Format(
      "Lowest altitude over the Earth at the accepted steps: %.1f km (CR3BP: %.1f km at its "
      "located perigees); the ephemeris shooting has no altitude bound.\n\n",
      LowestStepAltitudeKm(s.trajectory, c.units.lu_km),
      transfer.cr3bp_min_altitude_km);
  text += "Continuation in eps: " + curve.BriefReport() + "\n\n";
  text += "| point | eps | tf (TU) | corrector iterations |\n|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < curve.path.size(); ++k) {
    const shooting::ArclengthPoint& p = curve.path[k];
    text += Format("| %zu | %.6f | %.8f | %d |\n",
                   k,
                   p.w[shooting::kUnitCostateSize + 1],
                   p.w[shooting::kUnitCostateSize],
                   p.corrector_iterations);
  }
  text += Format("\nWall: %.1f s in all.\n", transfer.wall_s);
  return text;
}

PlotResult PlotEphemerisTransfer(const EphemerisTransfer& transfer,
                                 const cr3bp::Case& c,
                                 const std::string& out_dir,
                                 const PlotOptions& options) {
  const ephemeris::SynodicMap pulsating(
      transfer.epoch, c.mu, c.units, ephemeris::LengthScale::kPulsating);
  const cr3bp::Trajectory& inertial = transfer.continuation.solution.trajectory;
  PlotSeries ephemeris_series{"ephemeris (real Earth-Moon frame, pulsating)", {}, {}};
  const double vu_kms = c.units.lu_km / c.units.tu_s;
  for (const cr3bp::TrajectorySample& p : inertial.samples) {
    cr3bp::Vector6 km;
    km << p.state.head<3>() * c.units.lu_km, p.state.tail<3>() * vu_kms;
    const ephemeris::EarthMoonFrame frame = ephemeris::EarthMoonFrameAt(pulsating.InstantAt(p.t));
    ephemeris_series.trajectory.samples.push_back(
        {p.t, pulsating.ToSynodic(km, p.t), p.mass, frame.axes.transpose() * p.thrust});
  }
  std::vector<PlotSeries> series;
  series.push_back({"CR3BP", transfer.cr3bp_trajectory, {}});
  series.push_back(std::move(ephemeris_series));
  return PlotSolutions(c, series, out_dir, options);
}

EphemerisFile ReadEphemerisFile(const json_io::Json& document,
                                const std::string& source,
                                const cr3bp::Case& c,
                                std::span<const double> stop_times) {
  const json_io::Reader file(document, source);
  json_io::CheckSolutionHeader(file, "ephemeris", c);
  EphemerisFile out;
  out.epoch = ephemeris::ParseEpoch(file.String("epoch"), source + ": epoch");
  out.tf = json_io::FinalTime(file, c);
  const std::vector<double> lambda = file.Numbers("lambda0", 7);
  for (int i = 0; i < 7; ++i) out.lambda0[i] = lambda[i];
  const json_io::Reader model = file.Object("model");
  const double eps = model.Number("eps");
  if (eps != 1.0) model.Fail("eps", "must be 1 (a transfer re-converged in the ephemeris model)");
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(c, out.epoch, out.tf, source + ": epoch");
  const ephemeris::EphemerisMinTimeSystem system(c.engine(), problem.model, eps, 1.0);
  const ephemeris::EphemerisPropagator propagator(
      system, shooting::ShootingSolver::Options{}.reintegration, c.units.lu_km);
  indirect::StateCostate y0;
  y0 << problem.Departure(eps).x, 1.0, out.lambda0;
  out.status = propagator.Propagate(y0, 0.0, out.tf, &out.trajectory, stop_times).status;
  return out;
}

}  // namespace lt3b::validation
