#include "validation/ephemeris_transfer.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "ephemeris/frame.h"
#include "ephemeris/min_time_system.h"
#include "shooting/solution_io.h"
#include "validation/fuel_report.h"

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

// The fields both ephemeris files share: the model at eps, the epoch, the frame, the costates'
// scale and the boundary points at eps and tf.
void WriteSky(const shooting::EphemerisProblem& problem, double eps, double tf, Json* out) {
  Json& j = *out;
  const cr3bp::Units& units = problem.units;
  const shooting::BoundaryPoint departure = problem.Departure(eps);
  const shooting::BoundaryPoint arrival = problem.Target(tf, eps);
  j["model"] = {{"name", "Earth, Moon, Sun point masses"},
                {"moon", "eraMoon98"},
                {"sun", "eraEpv00"},
                {"eps", eps},
                {"earth_gm", 1.0 - problem.mu},
                {"moon_gm", problem.mu},
                {"sun_gm", problem.model.sun_gm()},
                {"sun_gm_km3s2", ephemeris::kSunGmKm3s2},
                {"table_step_s", ephemeris::kTableStepS},
                {"table_stencil", ephemeris::kTableStencil}};
  const ephemeris::Epoch& epoch = problem.model.epoch();
  j["epoch"] = ephemeris::FormatEpoch(epoch, 3);
  j["time_scale"] = "TDB";
  j["frame"] = "EME2000";
  j["center"] = "EARTH";
  j["costate_scale"] = "cost multiplier 1";
  j["departure"] = Array(departure.x);
  j["departure_km"] = Array(problem.InKm(departure.x));
  j["arrival"] = Array(arrival.x);
  j["arrival_km"] = Array(problem.InKm(arrival.x));
  j["arrival_epoch"] = ephemeris::FormatEpoch(epoch.Plus(tf * units.tu_s), 3);
  j["maps"] =
      "departure: the case's initial state by the fixed-LU map at epoch; arrival: the case's "
      "target by the pulsating map at epoch + tf (ephemeris/README.md)";
}

// An inertial trajectory seen in the real Earth-Moon frame through the pulsating map's inverse.
PlotSeries RealFrameSeries(const cr3bp::Trajectory& inertial,
                           const ephemeris::Epoch& epoch,
                           const cr3bp::Case& c) {
  const ephemeris::SynodicMap pulsating(epoch, c.mu, c.units, ephemeris::LengthScale::kPulsating);
  PlotSeries series{"ephemeris (real Earth-Moon frame, pulsating)", {}, {}};
  const double vu_kms = c.units.lu_km / c.units.tu_s;
  for (const cr3bp::TrajectorySample& p : inertial.samples) {
    cr3bp::Vector6 km;
    km << p.state.head<3>() * c.units.lu_km, p.state.tail<3>() * vu_kms;
    const ephemeris::EarthMoonFrame frame = ephemeris::EarthMoonFrameAt(pulsating.InstantAt(p.t));
    series.trajectory.samples.push_back(
        {p.t, pulsating.ToSynodic(km, p.t), p.mass, frame.axes.transpose() * p.thrust});
  }
  return series;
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
  WriteSky(problem, s.eps, s.tf, &j);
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
  PlotSeries ephemeris_series =
      RealFrameSeries(transfer.continuation.solution.trajectory, transfer.epoch, c);
  std::vector<PlotSeries> series;
  series.push_back({"CR3BP", transfer.cr3bp_trajectory, {}});
  series.push_back(std::move(ephemeris_series));
  return PlotSolutions(c, series, out_dir, options);
}

namespace {

// What both kinds of ephemeris file state alike (WriteSky's reader): the kind, the departure
// epoch, tf, lambda0, and the model's eps, which must be 1.
struct SkyFileHead {
  ephemeris::Epoch epoch;
  double tf = 0.0;
  indirect::Costate lambda0 = indirect::Costate::Zero();
};
SkyFileHead ReadSkyHead(const json_io::Reader& file,
                        const std::string& kind,
                        const std::string& source,
                        const cr3bp::Case& c) {
  json_io::CheckSolutionHeader(file, kind, c);
  SkyFileHead head;
  head.epoch = ephemeris::ParseEpoch(file.String("epoch"), source + ": epoch");
  head.tf = json_io::FinalTime(file, c);
  const std::vector<double> lambda = file.Numbers("lambda0", 7);
  for (int i = 0; i < 7; ++i) head.lambda0[i] = lambda[i];
  const json_io::Reader model = file.Object("model");
  if (model.Number("eps") != 1.0) {
    model.Fail("eps", "must be 1 (a transfer re-converged in the ephemeris model)");
  }
  return head;
}

}  // namespace

EphemerisFile ReadEphemerisFile(const json_io::Json& document,
                                const std::string& source,
                                const cr3bp::Case& c,
                                std::span<const double> stop_times) {
  const SkyFileHead head = ReadSkyHead(json_io::Reader(document, source), "ephemeris", source, c);
  EphemerisFile out;
  out.epoch = head.epoch;
  out.tf = head.tf;
  out.lambda0 = head.lambda0;
  const shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(c, out.epoch, out.tf, source + ": epoch");
  const ephemeris::EphemerisMinTimeSystem system(c.engine(), problem.model, 1.0, 1.0);
  const ephemeris::EphemerisPropagator propagator(
      system, shooting::ShootingSolver::Options{}.reintegration, c.units.lu_km);
  indirect::StateCostate y0;
  y0 << problem.Departure(1.0).x, 1.0, out.lambda0;
  out.status = propagator.Propagate(y0, 0.0, out.tf, &out.trajectory, stop_times).status;
  return out;
}

EphemerisFuelFile ReadEphemerisFuelFile(const json_io::Json& document,
                                        const std::string& source,
                                        const cr3bp::Case& c) {
  const json_io::Reader file(document, source);
  const SkyFileHead head = ReadSkyHead(file, "ephemeris_fuel", source, c);
  const double smoothing = file.Number("smoothing");
  if (smoothing < 0.0) {
    file.Fail("smoothing", Format("must be >= 0 (0: bang-bang), got %g", smoothing));
  }
  shooting::EphemerisProblem problem =
      shooting::EphemerisProblem::FromCase(c, head.epoch, head.tf, source + ": epoch");
  shooting::EphemerisFuelReintegration reintegration = shooting::ReintegrateEphemerisFuel(
      problem, shooting::FuelOptions{}.reintegration, head.lambda0, head.tf, 1.0, smoothing);
  return {std::move(problem), head.tf, smoothing, head.lambda0, std::move(reintegration)};
}

namespace {

Json SwitchesJson(const std::vector<indirect::FuelSwitch>& switches) {
  Json out = Json::array();
  for (const indirect::FuelSwitch& s : switches) {
    out.push_back({{"t", s.t}, {"to", s.to_on ? "on" : "off"}, {"S", s.s}, {"dS_dt", s.rate}});
  }
  return out;
}

}  // namespace

EphemerisFuelTransfer RunEphemerisFuelTransfer(const json_io::Json& document,
                                               const std::string& source,
                                               const cr3bp::Case& c,
                                               const ephemeris::Epoch& epoch,
                                               const EphemerisTransferOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const json_io::Reader file(document, source);
  const FuelFile read = ReadFuelFile(document, source, c, options.fuel.reintegration);
  const double smoothing = read.eps;
  if (smoothing != 0.0) {
    file.Fail("eps",
              Format("must be 0, the bang-bang extremal a converged `lt3b fuel` writes (a "
                     "smoothed one is an unfinished homotopy, which cannot be continued), got %g",
                     smoothing));
  }
  if (!read.converged) file.Fail("converged", "must be true to be taken to the ephemeris");
  EphemerisFuelTransfer out;
  out.source = source;
  out.epoch = epoch;
  out.tf = read.tf;
  out.smoothing = smoothing;
  const indirect::Costate& lambda = read.lambda0;
  const shooting::FuelReintegration& cr3bp = read.reintegration;
  out.cr3bp_m_p = 1.0 - cr3bp.m_final;
  out.cr3bp_n_rev = cr3bp.n_rev;
  out.cr3bp_switches = static_cast<int>(cr3bp.switches.size());
  out.cr3bp_trajectory = FuelTrajectory(cr3bp.samples);
  // The fuel problem's time is fixed: the table needs the transfer's span and its stencil only,
  // the margin is kept for one rule with the minimum-time runner.
  const shooting::EphemerisProblem problem = shooting::EphemerisProblem::FromCase(
      c, epoch, out.tf + options.table_margin_tu, options.epoch_field);

  const shooting::EphemerisFuelReintegration open =
      shooting::ReintegrateEphemerisFuel(problem,
                                         options.fuel.reintegration,
                                         shooting::MappedCostate(problem, lambda),
                                         out.tf,
                                         1.0,
                                         smoothing);
  out.open_loop.status = open.status;
  out.open_loop.position_km = open.pos_err * c.units.lu_km;
  out.open_loop.velocity_mps = open.vel_err * c.units.VelocityUnitMps();

  out.continuation = shooting::ContinueFuelToEphemeris(
      problem, options.fuel, options.arclength, lambda, out.tf, smoothing);
  out.wall_s = Seconds(start);
  return out;
}

json_io::Json EphemerisFuelTransferToJson(const EphemerisFuelTransfer& transfer,
                                          const cr3bp::Case& c,
                                          const EphemerisTransferOptions& options) {
  const shooting::EphemerisFuelSolution& s = transfer.continuation.solution;
  const shooting::EphemerisFuelReintegration& r = s.reintegration;
  const shooting::EphemerisProblem problem = shooting::EphemerisProblem::FromCase(
      c, transfer.epoch, s.tf + options.table_margin_tu, options.epoch_field);
  Json j = json_io::SolutionHeader("ephemeris_fuel", c);
  j["description"] =
      "A minimum-fuel extremal at fixed tf in the Earth-Moon-Sun point-mass model: Earth-centred "
      "inertial, EME2000 (GCRS) axes; positions in LU = units.lu_km, velocities in LU/TU, t in "
      "TU = units.tu_s after epoch (TDB). Accelerations: -(1 - mu) r/|r|^3 - sum over Moon, Sun "
      "of gm (d/|d|^3 + r_b/|r_b|^3), d = r - r_b, gm_moon = mu, gm_sun = model.sun_gm "
      "(normalised); Moon by eraMoon98, Sun by -eraEpv00's heliocentric Earth (au = "
      "149597870.7 km, day = 86400 s). Switching function S = 1 - engine.c |lv| / m - lm; "
      "throttle u = 1 where S <= 0, u = 0 where S > 0 (smoothing 0: bang-bang; for smoothing s > "
      "0, u = clamp((s - S) / (2 s), 0, 1)); thrust u engine.tmax / m along -lv/|lv|, m' = -u "
      "engine.tmax / engine.c. Integrate y = [departure, 1, lambda0] (costates conjugate to the "
      "normalised inertial state, cost multiplier 1) over [0, tf] with lr' = -G lv, lv' = -lr, "
      "lm' = -u tmax |lv| / m^2, switching where S crosses 0 (switches lists them): it ends at "
      "arrival with lm(tf) = 0. initial and target are the case's synodic states it was mapped "
      "from.";
  WriteSky(problem, s.eps, s.tf, &j);
  j["smoothing"] = s.smoothing;
  j["switching_rule"] = s.smoothing == 0.0 ? "u = 1 where S <= 0, u = 0 where S > 0"
                                           : "u = clamp((s - S) / (2 s), 0, 1)";
  j["converged"] = transfer.continuation.IsSolutionUsable();
  j["status"] = transfer.continuation.IsSolutionUsable() ? "converged" : "not converged";
  j["tf"] = s.tf;
  j["tf_days"] = s.tf * c.units.TimeUnitDays();
  j["m_p"] = s.m_p;
  j["m_final_kg"] = r.m_final * c.spacecraft.mass_kg;
  j["lambda0"] = Array(s.lambda0);
  j["switches"] = SwitchesJson(r.switches);
  j["reintegration"] = {
      {"status", std::string(indirect::ToString(r.status))},
      {"pos_err", r.pos_err},
      {"vel_err", r.vel_err},
      {"pos_err_km", r.pos_err * c.units.lu_km},
      {"vel_err_mps", r.vel_err * c.units.VelocityUnitMps()},
      {"lm_tf", r.lm_tf},
      {"max_switch_S", r.max_switch_s},
      {"min_switch_rate", r.min_switch_rate},
      {"lowest_step_altitude_km", LowestStepAltitudeKm(FuelTrajectory(r.samples), c.units.lu_km)}};
  j["tolerances"] = {{"propagation", options.fuel.propagation.rel_tolerance},
                     {"newton_propagation", options.fuel.newton_propagation.rel_tolerance},
                     {"reintegration", options.fuel.reintegration.rel_tolerance},
                     {"pos_err_lu", options.fuel.position_tolerance},
                     {"vel_err_vu", options.fuel.velocity_tolerance},
                     {"lm_tf", options.fuel.lm_tolerance}};
  j["cr3bp"] = {{"source", transfer.source},
                {"tf", transfer.tf},
                {"m_p", transfer.cr3bp_m_p},
                {"n_rev", transfer.cr3bp_n_rev},
                {"switches", transfer.cr3bp_switches}};
  j["open_loop"] = {{"status", std::string(indirect::ToString(transfer.open_loop.status))},
                    {"miss_km", transfer.open_loop.position_km},
                    {"miss_mps", transfer.open_loop.velocity_mps}};
  const shooting::ArclengthSummary& curve = transfer.continuation.curve;
  Json path = Json::array();
  for (const shooting::ArclengthPoint& p : curve.path) {
    path.push_back({{"eps", p.w[7]}, {"corrector_iterations", p.corrector_iterations}});
  }
  j["continuation"] = {{"termination", std::string(shooting::ToString(curve.termination))},
                       {"message", curve.message},
                       {"points", static_cast<int>(curve.path.size())},
                       {"rejected_steps", curve.rejected_steps},
                       {"turning_points", curve.turning_points},
                       {"evaluations", curve.evaluations},
                       {"wall_s", curve.wall_s},
                       {"path", path}};
  const shooting::FuelStage& newton = transfer.continuation.newton;
  j["final_solve"] = {{"name", newton.name},
                      {"termination", newton.termination},
                      {"iterations", newton.points},
                      {"evaluations", newton.evaluations},
                      {"wall_s", newton.wall_s}};
  j["wall_s"] = transfer.wall_s;
  return j;
}

std::string EphemerisFuelTransferReport(const EphemerisFuelTransfer& transfer,
                                        const cr3bp::Case& c) {
  const shooting::EphemerisFuelSolution& s = transfer.continuation.solution;
  const shooting::EphemerisFuelReintegration& r = s.reintegration;
  const shooting::ArclengthSummary& curve = transfer.continuation.curve;
  std::string text = "# " + c.name + " minimum fuel in the ephemeris model from " +
                     ephemeris::FormatEpoch(transfer.epoch, 0) + " TDB\n\n";
  text += Format(
      "From `%s` (N_rev %d, %d switches), at its tf %.8f TU (%.5f days). Earth, Moon "
      "(eraMoon98) and Sun (eraEpv00) point masses, Earth-centred EME2000.\n\n",
      transfer.source.c_str(),
      transfer.cr3bp_n_rev,
      transfer.cr3bp_switches,
      transfer.tf,
      transfer.tf * c.units.TimeUnitDays());
  text += Format(
      "Open loop (the CR3BP extremal's image flown in the ephemeris model, bang-bang): misses "
      "the mapped target by %.3f km and %.4f m/s (%s).\n\n",
      transfer.open_loop.position_km,
      transfer.open_loop.velocity_mps,
      std::string(indirect::ToString(transfer.open_loop.status)).c_str());
  text += "| | m_p | switches |\n|---|---:|---:|\n";
  text += Format("| CR3BP | %.6f | %d |\n", transfer.cr3bp_m_p, transfer.cr3bp_switches);
  text += Format("| ephemeris | %.6f | %zu |\n", s.m_p, r.switches.size());
  text += Format("| difference | %+.6f | %+d |\n\n",
                 s.m_p - transfer.cr3bp_m_p,
                 static_cast<int>(r.switches.size()) - transfer.cr3bp_switches);
  text += Format(
      "Re-converged: %s at eps = %g, smoothing %g; the re-integration misses the target by "
      "%.2e LU and %.2e VU, lm(tf) %.1e; shallowest switch |dS/dt| %.3g.\n\n",
      transfer.continuation.IsSolutionUsable() ? "yes" : "no",
      s.eps,
      s.smoothing,
      r.pos_err,
      r.vel_err,
      r.lm_tf,
      r.min_switch_rate);
  text += "Continuation in eps: " + curve.BriefReport() + "\n\n";
  text += Format("Final Newton at eps = %g: %s, %d iterations, %d evaluations.\n\n",
                 s.eps,
                 transfer.continuation.newton.termination.c_str(),
                 transfer.continuation.newton.points,
                 transfer.continuation.newton.evaluations);
  text += "| point | eps | corrector iterations |\n|---:|---:|---:|\n";
  for (std::size_t k = 0; k < curve.path.size(); ++k) {
    const shooting::ArclengthPoint& p = curve.path[k];
    text += Format("| %zu | %.6f | %d |\n", k, p.w[7], p.corrector_iterations);
  }
  text += Format("\nWall: %.1f s in all.\n", transfer.wall_s);
  return text;
}

PlotResult PlotEphemerisFuelTransfer(const EphemerisFuelTransfer& transfer,
                                     const cr3bp::Case& c,
                                     const std::string& out_dir,
                                     const PlotOptions& options) {
  std::vector<PlotSeries> series;
  series.push_back({"CR3BP", transfer.cr3bp_trajectory, {}});
  series.push_back(RealFrameSeries(
      FuelTrajectory(transfer.continuation.solution.reintegration.samples), transfer.epoch, c));
  return PlotSolutions(c, series, out_dir, options);
}

}  // namespace lt3b::validation
