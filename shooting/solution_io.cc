#include "shooting/solution_io.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cr3bp/format.h"
#include "cr3bp/json_io.h"

namespace lt3b::shooting {
namespace {

using json_io::Json;

template <typename Vector>
Json Array(const Vector& v) {
  return Json(std::vector<double>(v.data(), v.data() + v.size()));
}

// The description's sentence on the re-integration and the rule that decides converged, with the
// numbers of the solve that decided it.
std::string ConvergenceText(const std::optional<SolveTolerances>& tolerances) {
  if (!tolerances) {
    return "reintegration: the extremal integrated again from lambda0 over [0, tf]; no solve ran "
           "(tolerances null), so converged is false.";
  }
  const SolveTolerances& t = *tolerances;
  const auto n = [](double x) { return ShortestDecimal(x); };
  return "reintegration: the extremal integrated again from lambda0 over [0, tf] by RKF78 at abs " +
         n(t.check_abs) + ", rel " + n(t.check_rel) + " (the solve's own propagations: abs " +
         n(t.solve_abs) + ", rel " + n(t.solve_rel) + "); converged means pos_err < " +
         n(t.position) + " LU and vel_err < " + n(t.velocity) +
         " VU there, at each touch |altitude - bound| < " + n(t.touch_altitude_km) +
         " km and radial speed < " + n(t.velocity) + " VU, and with a free phase " +
         "|reintegration.transversality| < " + n(t.transversality) +
         "; lm(tf) and H(0) are residuals of the solve, which stops at |residual| <= " +
         n(t.residual) + ". tolerances: the same numbers.";
}

Json TolerancesJson(const SolveTolerances& t) {
  return {{"integrator", "rkf78"},
          {"solve_abs", t.solve_abs},
          {"solve_rel", t.solve_rel},
          {"check_abs", t.check_abs},
          {"check_rel", t.check_rel},
          {"pos_err_lu", t.position},
          {"vel_err_vu", t.velocity},
          {"touch_altitude_km", t.touch_altitude_km},
          {"touch_radial_speed_vu", t.velocity},
          {"transversality", t.transversality},
          {"residual", t.residual}};
}

// What ToJson writes of a record beside its status and tolerances, read back when present (files
// of older versions lack some), so that a file read and written again keeps how it was reached.
void ReadRecordRest(const json_io::Reader& file, SolveRecord* record) {
  if (file.Has("method")) record->method = file.String("method");
  if (file.Has("message")) record->message = file.String("message");
  if (file.Has("source")) record->source = file.String("source");
  if (file.Has("iterations")) record->iterations = file.Integer("iterations");
  if (file.Has("wall_s")) record->wall_s = file.Number("wall_s");
  if (file.Has("altitude_continuation") && !file.Field("altitude_continuation").is_null()) {
    const json_io::Reader a = file.Object("altitude_continuation");
    SolveRecord::Altitude altitude;
    altitude.termination = a.String("termination");
    altitude.start_bound_km = a.Number("start_bound_km");
    altitude.reached_bound_km = a.Number("reached_bound_km");
    const Json& changes = a.Field("changes");
    if (!changes.is_array()) a.Fail("changes", "must be an array of strings");
    for (const Json& change : changes) {
      if (!change.is_string()) a.Fail("changes", "must be an array of strings");
      altitude.changes.push_back(change.get<std::string>());
    }
    for (const json_io::Reader& point : a.Objects("path")) {
      AltitudePathPoint p{point.Number("bound_km"), point.Number("tf"), {}};
      for (const json_io::Reader& t : point.Objects("touches")) {
        p.touches.push_back(Touch{t.Number("t"), t.Number("nu")});
      }
      altitude.path.push_back(std::move(p));
    }
    record->altitude = std::move(altitude);
  }
  if (file.Has("thrust_continuation") && !file.Field("thrust_continuation").is_null()) {
    const json_io::Reader t = file.Object("thrust_continuation");
    SolveRecord::Thrust thrust;
    thrust.from_thrust_n = t.Number("from_thrust_n");
    thrust.termination = t.String("termination");
    for (const json_io::Reader& point : t.Objects("path")) {
      ThrustPathPoint p;
      p.thrust_n = point.Number("thrust_n");
      p.tf = point.Number("tf");
      // JSON has no infinity: the writer's null is a fold's infinite slope.
      p.dtf_dthrust = point.Field("dtf_dthrust").is_null() ? std::numeric_limits<double>::infinity()
                                                           : point.Number("dtf_dthrust");
      thrust.path.push_back(p);
    }
    record->thrust = std::move(thrust);
  }
}

// s re-integrated from its lambda0, tf, touches and phase with options' re-integration, and judged
// by CheckConvergence: what a reader trusts of a solution, and what it recomputes.
ConvergenceCheck Rejudge(const ShootingProblem& problem,
                         const ShootingSolver::Options& options,
                         IndirectSolution* s) {
  s->reintegration = ShootingSolver(problem, options)
                         .Reintegrate(s->lambda0, s->tf, &s->trajectory, s->touches, s->tau);
  const ConvergenceCheck check = CheckConvergence(
      problem, options, s->reintegration, static_cast<int>(s->touches.size()), s->tau);
  s->converged = check.converged;
  return check;
}

}  // namespace

Json ToJson(const IndirectSolution& s,
            const SolveRecord& record,
            const cr3bp::Case& c,
            const HaloArrival* arrival,
            const IndirectSolution* fixed_point) {
  Json j = json_io::SolutionHeader("indirect", c);
  j["description"] =
      std::string(
          "Minimum-time extremal (METHOD.md section 2) by shooting. lambda0 = [lr_x, lr_y, lr_z, "
          "lv_x, lv_y, lv_z, lm] at t = 0 in the synodic frame with cost multiplier 1 (H = 0), "
          "thrust always on along -lv/|lv| at tmax, m(0) = 1. residual: [r(tf) - rf (3), "
          "v(tf) - vf (3), lm(tf), H(0)] at the solver's last point, in its unit-norm form. ") +
      ConvergenceText(record.tolerances) +
      " min_altitude_km at the located periapses over each primary (negative: below the surface). "
      "n_rev "
      "counted as in METHOD.md section 3.3. min_altitude_bound_km: the bound h_min over the Earth "
      "(null: none). touches: the points where the extremal meets the bound (a perigee at "
      "R = 6378.137 km + h_min, in the case's LU), in time order; integrate from lambda0 to each "
      "touch t, add jump = 2 nu (r(t) - r_E) (r_E = [-mu, 0, 0], nu with the cost multiplier 1) "
      "to [lr_x, lr_y, lr_z] there, every other component continuous, and go on to the next "
      "(shooting/README.md, 'The altitude bound'). arrival: where the end point must be. kind "
      "point: state is the target. kind halo (the insertion phase free): state = X_h(tau), the "
      "ballistic flow of halo_initial over tau TU (backward for tau < 0), halo_period its period; "
      "the end point is compared with state, and reintegration.transversality = [lr, lv](tf) . "
      "f(state) (f the ballistic vector field, cost multiplier 1) is 0 at the optimal phase. "
      "fixed_point: the extremal of the same family to the fixed target the phase was freed from.";
  if (record.thrust) {
    j["description"] = j["description"].get<std::string>() +
                       " thrust_continuation: the family followed from from_thrust_n (N) to this "
                       "file's thrust without the bound (shooting/thrust_continuation.h), each "
                       "accepted point's thrust (N), tf (TU) and dtf/dT (TU/N, from the curve's "
                       "tangent; -lm(0) / T at a converged extremal with cost multiplier 1).";
  }
  j["tolerances"] = record.tolerances ? TolerancesJson(*record.tolerances) : Json();
  j["min_altitude_bound_km"] = c.approx.min_altitude_km ? Json(*c.approx.min_altitude_km) : Json();
  Json touches = Json::array();
  for (std::size_t k = 0; k < s.touches.size(); ++k) {
    Json touch = {{"t", s.touches[k].t}, {"nu", s.touches[k].nu}, {"body", "earth"}};
    if (k < s.reintegration.touches.size()) {
      touch["jump"] = Array(s.reintegration.touches[k].jump);
      touch["altitude_km"] = s.reintegration.touches[k].altitude_km;
    }
    touches.push_back(touch);
  }
  j["touches"] = touches;
  if (record.altitude) {
    const SolveRecord::Altitude& a = *record.altitude;
    Json path = Json::array();
    for (const AltitudePathPoint& point : a.path) {
      Json point_touches = Json::array();
      for (const Touch& t : point.touches) point_touches.push_back({{"t", t.t}, {"nu", t.nu}});
      path.push_back({{"bound_km", point.bound_km}, {"tf", point.tf}, {"touches", point_touches}});
    }
    j["altitude_continuation"] = {{"termination", a.termination},
                                  {"start_bound_km", a.start_bound_km},
                                  {"reached_bound_km", a.reached_bound_km},
                                  {"changes", a.changes},
                                  {"path", path}};
  }
  if (record.thrust) {
    Json path = Json::array();
    for (const ThrustPathPoint& point : record.thrust->path) {
      path.push_back(
          {{"thrust_n", point.thrust_n}, {"tf", point.tf}, {"dtf_dthrust", point.dtf_dthrust}});
    }
    j["thrust_continuation"] = {{"from_thrust_n", record.thrust->from_thrust_n},
                                {"termination", record.thrust->termination},
                                {"path", path}};
  }
  j["source"] = record.source;
  j["method"] = record.method;
  // One fact, written twice for readers that want a flag: the record's status is the
  // termination of the stage that produced s, and a continuation on the bound that stopped short
  // returns an extremal converged for a lower bound than the file's case states.
  j["converged"] = record.status == ShootingStatus::kConverged;
  j["status"] = std::string(ToString(record.status));
  j["message"] = record.message;
  j["tf"] = s.tf;
  j["m_p"] = s.m_p;
  j["n_rev"] = s.reintegration.n_rev;
  j["lambda0"] = Array(s.lambda0);
  j["residual"] = Array(s.residual);
  j["reintegration"] = {{"pos_err", s.reintegration.pos_err},
                        {"vel_err", s.reintegration.vel_err},
                        {"lm_tf", s.reintegration.lm_tf},
                        {"H0", s.reintegration.h0},
                        {"H_drift", s.reintegration.h_drift}};
  if (arrival != nullptr && s.tau) {
    j["reintegration"]["transversality"] = s.reintegration.transversality;
    j["arrival"] = json_io::HaloArrivalJson(*arrival, *s.tau, s.reintegration.arrival);
  } else {
    j["arrival"] = json_io::PointArrivalJson(c.target);
  }
  if (fixed_point != nullptr) {
    j["fixed_point"] = {{"tf", fixed_point->tf},
                        {"m_p", fixed_point->m_p},
                        {"n_rev", fixed_point->reintegration.n_rev},
                        {"lambda0", Array(fixed_point->lambda0)},
                        {"pos_err", fixed_point->reintegration.pos_err},
                        {"vel_err", fixed_point->reintegration.vel_err},
                        {"converged", fixed_point->converged}};
  }
  j["min_altitude_km"] = {{"earth", s.reintegration.min_altitude.earth_km},
                          {"moon", s.reintegration.min_altitude.moon_km}};
  j["iterations"] = record.iterations;
  j["wall_s"] = record.wall_s;
  return j;
}

Json UnconstrainedToJson(const IndirectSolution& unconstrained, SolveRecord record, cr3bp::Case c) {
  record.method = "unconstrained, before the continuation on the altitude bound";
  record.status = ShootingStatus::kConverged;
  record.altitude.reset();
  c.approx.min_altitude_km.reset();
  return ToJson(unconstrained, record, c);
}

RecordedExtremal IndirectSolutionFromJson(const Json& j,
                                          const cr3bp::Case& c,
                                          const std::string& source) {
  const json_io::Reader file(j, source);
  json_io::CheckSolutionHeader(file, "indirect", c);
  RecordedExtremal out;
  IndirectSolution& s = out.solution;
  s.tf = json_io::FinalTime(file, c);
  // Any int: an unconverged extremal written by lt3b itself may wind backwards.
  const int n_rev = file.Integer("n_rev");
  const std::string status = file.String("status");
  const std::optional<ShootingStatus> read = ShootingStatusFromString(status);
  if (!read) file.Fail("status", "is no shooting status: '" + status + "'");
  out.record.status = *read;
  if (file.Boolean("converged") != out.IsConverged()) {
    file.Fail("converged",
              std::string("must be ") + (out.IsConverged() ? "true" : "false") + " with status '" +
                  status + "'");
  }
  const std::vector<double> lambda = file.Numbers("lambda0", indirect::Costate::RowsAtCompileTime);
  s.lambda0 = Eigen::Map<const indirect::Costate>(lambda.data());
  if (s.lambda0.segment<3>(3).norm() == 0.0) {
    file.Fail("lambda0", "lv = lambda0[3:6] must not be zero: it sets the thrust direction");
  }
  // Files of the unconstrained problem written before the bound existed have no touches.
  if (file.Has("touches")) {
    double previous = 0.0;
    for (const json_io::Reader& touch : file.Objects("touches")) {
      const Touch t{touch.Number("t"), touch.Number("nu")};
      if (!(t.t > previous && t.t < s.tf)) touch.Fail("t", "must increase within (0, tf)");
      if (touch.String("body") != "earth") touch.Fail("body", "must be \"earth\"");
      previous = t.t;
      s.touches.push_back(t);
    }
  }
  ReadRecordRest(file, &out.record);
  if (file.Has("residual")) {
    const std::vector<double> r = file.Numbers("residual", kPhysicalResidualSize);
    s.residual = Eigen::Map<const Eigen::Matrix<double, kPhysicalResidualSize, 1>>(r.data());
  }
  // Files written before the tolerances were recorded were judged by the defaults.
  if (file.Has("tolerances") && !file.Field("tolerances").is_null()) {
    const json_io::Reader t = file.Object("tolerances");
    out.record.tolerances = SolveTolerances{t.Number("solve_abs"),
                                            t.Number("solve_rel"),
                                            t.Number("check_abs"),
                                            t.Number("check_rel"),
                                            t.Number("pos_err_lu"),
                                            t.Number("vel_err_vu"),
                                            t.Number("touch_altitude_km"),
                                            t.Number("transversality"),
                                            t.Number("residual")};
  }
  const ShootingSolver::Options options = out.record.tolerances
                                              ? WithTolerances({}, *out.record.tolerances)
                                              : ShootingSolver::Options{};
  // Files written before the free phase existed have no arrival: a fixed point.
  ShootingProblem problem = ShootingProblem::FromCase(c);
  if (const std::optional<json_io::HaloArrivalRecord> arrival = json_io::ReadArrival(file)) {
    problem.arrival = arrival->Arrival(c);
    s.tau = arrival->tau;
  }
  std::string error;
  if (!options.IsValid(&error)) file.Fail("tolerances", error);

  s.unit = ToUnitForm(s.lambda0);
  s.m_p = c.engine().MassFlow() * s.tf;
  Rejudge(problem, options, &s);
  if (s.reintegration.n_rev != n_rev) {
    file.Fail("n_rev",
              "must be the re-integration's count, " + std::to_string(s.reintegration.n_rev) +
                  ", got " + std::to_string(n_rev));
  }
  return out;
}

std::optional<RecordedExtremal> JudgedAgain(const ShootingProblem& problem,
                                            RecordedExtremal extremal,
                                            double check_tolerance,
                                            const std::function<void(const std::string&)>& report) {
  SolveRecord& record = extremal.record;
  const SolveTolerances recorded =
      record.tolerances.value_or(TolerancesOf(ShootingSolver::Options{}));
  // The file's tolerances went through a decimal text: 1e-16 may come back an ulp away.
  const bool looser = recorded.check_rel > check_tolerance * (1.0 + 1e-9) ||
                      recorded.check_abs > check_tolerance * (1.0 + 1e-9);
  if (!extremal.IsConverged() || !looser) return std::nullopt;
  ShootingSolver::Options options = WithTolerances({}, recorded);
  options.reintegration = cr3bp::IntegratorOptions::WithTolerance(check_tolerance);
  IndirectSolution& s = extremal.solution;
  const auto started = std::chrono::steady_clock::now();
  const ConvergenceCheck check = Rejudge(problem, options, &s);
  ShootingSolver::Summary summary;
  summary.status = s.converged ? ShootingStatus::kConverged : ShootingStatus::kNotConverged;
  summary.message = Format("judged again at %s (the file's check: %s): ",
                           ShortestDecimal(check_tolerance).c_str(),
                           ShortestDecimal(recorded.check_rel).c_str()) +
                    check.message;
  summary.tolerances = TolerancesOf(options);
  summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (report) report(summary.message);
  if (!s.converged) {
    Tightening tightening;
    tightening.tightest_solve_tolerance = check_tolerance;
    s = SolveTighter(problem, options, tightening, std::move(s), &summary, report);
  }
  record.status = summary.status;
  record.message = summary.message;
  record.tolerances = summary.tolerances;
  record.iterations += summary.iterations;
  record.wall_s += summary.wall_s;
  return extremal;
}

std::string TrajectoryCsv(const cr3bp::Trajectory& t) {
  std::string out = "t,x,y,z,vx,vy,vz,m,ux,uy,uz\n";
  for (const cr3bp::TrajectorySample& p : t.samples) {
    out += Format("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  p.t,
                  p.state[0],
                  p.state[1],
                  p.state[2],
                  p.state[3],
                  p.state[4],
                  p.state[5],
                  p.mass,
                  p.thrust[0],
                  p.thrust[1],
                  p.thrust[2]);
  }
  return out;
}

}  // namespace lt3b::shooting
