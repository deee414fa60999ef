#include "validation/oem_export.h"

#include <chrono>
#include <cmath>
#include <ctime>

#include "approx/solution_io.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "ephemeris/fuel_system.h"
#include "shooting/solution_io.h"
#include "validation/ephemeris_transfer.h"
#include "validation/fuel_report.h"

namespace lt3b::validation {
namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;

// Eq. 8 at a sample, [v, a, m']: its thrust vector is the direction times the throttle.
Vector7 Derivative(const cr3bp::TrajectorySample& s, const cr3bp::Case& c) {
  Vector7 y;
  y << s.state, s.mass;
  const double throttle = s.thrust.norm();
  const cr3bp::Vector3 direction =
      throttle > 0.0 ? cr3bp::Vector3(s.thrust / throttle) : cr3bp::Vector3::Zero();
  Vector7 dy;
  cr3bp::SynodicDerivative(y.data(), direction.data(), throttle, c.engine(), c.mu, dy.data());
  return dy;
}

// The quintic Hermite of the position from r, v and a at both ends (u = (t - ta) / h; da and db
// the rates [v, a, m'] there in the samples' own frame), and its derivative for the velocity, so
// that the samples' velocity is their position's rate; the mass is linear between steps (the
// throttle is the step's).
cr3bp::TrajectorySample Interpolate(const cr3bp::TrajectorySample& a,
                                    const cr3bp::TrajectorySample& b,
                                    const Vector7& da,
                                    const Vector7& db,
                                    double t) {
  const double h = b.t - a.t;
  const double u = (t - a.t) / h;
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  const cr3bp::Vector3 ra = a.state.head<3>(), va = a.state.tail<3>(), aa = da.segment<3>(3);
  const cr3bp::Vector3 rb = b.state.head<3>(), vb = b.state.tail<3>(), ab = db.segment<3>(3);
  cr3bp::TrajectorySample s;
  s.t = t;
  s.state.head<3>() =
      (1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5) * ra +
      h * (u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5) * va +
      h * h * 0.5 * (u2 - 3.0 * u3 + 3.0 * u4 - u5) * aa + (10.0 * u3 - 15.0 * u4 + 6.0 * u5) * rb +
      h * (-4.0 * u3 + 7.0 * u4 - 3.0 * u5) * vb + h * h * 0.5 * (u3 - 2.0 * u4 + u5) * ab;
  s.state.tail<3>() = (-30.0 * u2 + 60.0 * u3 - 30.0 * u4) / h * ra +
                      (1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4) * va +
                      h * 0.5 * (2.0 * u - 9.0 * u2 + 12.0 * u3 - 5.0 * u4) * aa +
                      (30.0 * u2 - 60.0 * u3 + 30.0 * u4) / h * rb +
                      (-12.0 * u2 + 28.0 * u3 - 15.0 * u4) * vb +
                      h * 0.5 * (3.0 * u2 - 8.0 * u3 + 5.0 * u4) * ab;
  s.mass = a.mass + (t - a.t) * da[6];
  const cr3bp::Vector3 blend = (1.0 - u) * a.thrust + u * b.thrust;
  const double throttle = a.thrust.norm();
  s.thrust = blend.norm() > 0.0 ? cr3bp::Vector3(throttle * blend.normalized()) : blend;
  return s;
}

// Samples every step from steps[0].t, interpolated between the accepted steps with their rates,
// and the end point: SampleEvery for samples in any frame whose rates the caller has.
cr3bp::Trajectory SampleAlong(const cr3bp::Trajectory& steps,
                              const std::vector<Vector7>& rates,
                              double step) {
  cr3bp::Trajectory out;
  if (steps.empty()) return out;
  const double t0 = steps.front().t, t1 = steps.back().t;
  std::size_t k = 0;  // steps.samples[k].t <= t < steps.samples[k + 1].t
  for (long i = 0;; ++i) {
    const double t = t0 + static_cast<double>(i) * step;
    // A sample within a millionth of a step of the end is the end, added below: printed to the
    // microsecond the two could share an epoch.
    if (t >= t1 - 1e-6 * step) break;
    while (k + 2 < steps.size() && steps.samples[k + 1].t <= t) ++k;
    out.samples.push_back(
        steps.size() == 1
            ? steps.front()
            : Interpolate(steps.samples[k], steps.samples[k + 1], rates[k], rates[k + 1], t));
  }
  out.samples.push_back(steps.back());
  return out;
}

// A data value after its separating space, to 16 significant digits: a double's round-off, so
// that a reader recovers the mapped state itself.
std::string Number(double x) { return Format("  % .15e", x); }

std::string DataEpoch(const ephemeris::Epoch& epoch) { return ephemeris::FormatEpoch(epoch, 6); }

// One data line and its COMMENT row: the state in km and km/s, EME2000.
struct OemRow {
  ephemeris::Epoch at;
  cr3bp::Vector6 state = cr3bp::Vector6::Zero();
  double mass_kg = 0.0;
  double thrust_n = 0.0;
  cr3bp::Vector3 direction = cr3bp::Vector3::Zero();  // unit, or zero when coasting
};

// The rows of synodic samples mapped at epoch by options' scale.
std::vector<OemRow> MappedRows(const cr3bp::Trajectory& samples,
                               const cr3bp::Case& c,
                               const ephemeris::Epoch& epoch,
                               const OemOptions& options) {
  const ephemeris::SynodicMap map(epoch, c.mu, c.units, options.scale);
  std::vector<OemRow> rows;
  for (const cr3bp::TrajectorySample& s : samples.samples) {
    const ephemeris::Epoch at = map.InstantAt(s.t);
    const double throttle = s.thrust.norm();
    rows.push_back({at,
                    map.ToInertial(s.state, s.t),
                    s.mass * c.spacecraft.mass_kg,
                    throttle * c.spacecraft.thrust_n,
                    throttle > 0.0 ? cr3bp::Vector3(ephemeris::EarthMoonFrameAt(at).axes *
                                                    (s.thrust / throttle))
                                   : cr3bp::Vector3::Zero()});
  }
  return rows;
}

// how: the header's COMMENT lines after the first, each ending in a newline.
std::string OemText(const std::vector<OemRow>& rows,
                    const cr3bp::Case& c,
                    const OemOptions& options,
                    const std::string& source,
                    const std::string& kind,
                    const std::string& how) {
  std::string text = "CCSDS_OEM_VERS = 2.0\n";
  text += "COMMENT lt3b export of " + source + " (" + kind + ", case " + c.name + "): " + how;
  text += "CREATION_DATE = " + options.creation_date + "\n";
  text += "ORIGINATOR = lt3b\n\n";

  const std::string start = DataEpoch(rows.front().at);
  const std::string stop = DataEpoch(rows.back().at);
  text += "META_START\n";
  text +=
      "COMMENT REF_FRAME EME2000: the axes of GCRS (eraMoon98's), which EME2000 matches to "
      "23 mas\n";
  text += "OBJECT_NAME = " + c.name + " " + kind + " transfer\n";
  text += "OBJECT_ID = LT3B-" + c.name + "\n";
  text += "CENTER_NAME = EARTH\n";
  text += "REF_FRAME = EME2000\n";
  text += "TIME_SYSTEM = TDB\n";
  text += "START_TIME = " + start + "\n";
  text += "STOP_TIME = " + stop + "\n";
  text += "INTERPOLATION = HERMITE\n";
  text += "INTERPOLATION_DEGREE = 7\n";
  text += "META_STOP\n\n";

  text +=
      "COMMENT mass and thrust at each data line's epoch: epoch, mass (kg), thrust (N), unit "
      "thrust direction in EME2000 (x y z)\n";
  std::string data;
  for (const OemRow& row : rows) {
    const std::string when = DataEpoch(row.at);
    text += Format("COMMENT %s %.6f %.6f % .9f % .9f % .9f\n",
                   when.c_str(),
                   row.mass_kg,
                   row.thrust_n,
                   row.direction[0],
                   row.direction[1],
                   row.direction[2]);
    data += when;
    for (int i = 0; i < 6; ++i) data += Number(row.state[i]);
    data += "\n";
  }
  return text + data;
}

// The sample times of an export over [0, tf]: every step, and the end (a time within a millionth
// of a step of it is the end, as SampleEvery has it).
std::vector<double> SampleTimes(double tf, double step) {
  std::vector<double> times;
  for (long i = 0;; ++i) {
    const double t = static_cast<double>(i) * step;
    if (t >= tf - 1e-6 * step) break;
    times.push_back(t);
  }
  times.push_back(tf);
  return times;
}

// An ephemeris file departs at its own epoch, which the export's must be.
void CheckOwnEpoch(const json_io::Reader& file,
                   const std::string& source,
                   const ephemeris::Epoch& epoch,
                   const OemOptions& options) {
  const ephemeris::Epoch file_epoch =
      ephemeris::ParseEpoch(file.String("epoch"), source + ": epoch");
  if (std::abs(file_epoch.SecondsSince(epoch)) > 1e-3) {
    throw InputError(options.epoch_field + ": an ephemeris file departs at its own epoch, " +
                     file.String("epoch") + ", not at " + DataEpoch(epoch));
  }
}

void CheckStep(double tf, const cr3bp::Case& c, const OemOptions& options) {
  if (const std::string error = OemStepError(options.step_s, tf * c.units.tu_s); !error.empty()) {
    throw InputError(options.step_field + ": " + error);
  }
}

// Inertial samples (normalised, thrust u alpha) as data rows from epoch.
std::vector<OemRow> InertialRows(const cr3bp::Trajectory& samples,
                                 const cr3bp::Case& c,
                                 const ephemeris::Epoch& epoch) {
  std::vector<OemRow> rows;
  const double vu_kms = c.units.lu_km / c.units.tu_s;
  for (const cr3bp::TrajectorySample& s : samples.samples) {
    cr3bp::Vector6 km;
    km << s.state.head<3>() * c.units.lu_km, s.state.tail<3>() * vu_kms;
    const double throttle = s.thrust.norm();
    rows.push_back({epoch.Plus(s.t * c.units.tu_s),
                    km,
                    s.mass * c.spacecraft.mass_kg,
                    throttle * c.spacecraft.thrust_n,
                    throttle > 0.0 ? cr3bp::Vector3(s.thrust / throttle) : cr3bp::Vector3::Zero()});
  }
  return rows;
}

OemExport Finish(const std::vector<OemRow>& rows,
                 const cr3bp::Case& c,
                 const OemOptions& options,
                 const std::string& source,
                 OemExport out,
                 const std::string& how) {
  out.text = OemText(rows, c, options, source, out.kind, how);
  out.data_lines = static_cast<int>(rows.size());
  out.start_time = DataEpoch(rows.front().at);
  out.stop_time = DataEpoch(rows.back().at);
  return out;
}

void ThrowIfShort(indirect::PropagationStatus status, const std::string& source) {
  if (status != cr3bp::PropagationStatus::kReachedEnd) {
    throw RunFailure(source + ": the re-integration stopped before tf (" +
                     std::string(cr3bp::ToString(status)) + "): nothing exported");
  }
}

// The export of an ephemeris file of kind: its tf, its own epoch and the step checked.
OemExport EphemerisExport(const json_io::Reader& file,
                          const std::string& kind,
                          const std::string& source,
                          const cr3bp::Case& c,
                          const ephemeris::Epoch& epoch,
                          const OemOptions& options) {
  OemExport out;
  out.kind = kind;
  out.tf = json_io::FinalTime(file, c);
  CheckOwnEpoch(file, source, epoch, options);
  CheckStep(out.tf, c, options);
  return out;
}

// An ephemeris file's transfer, integrated in its model and stopped exactly at each sample time:
// its states are inertial already.
OemExport ExportEphemerisFile(const json_io::Json& document,
                              const std::string& source,
                              const cr3bp::Case& c,
                              const ephemeris::Epoch& epoch,
                              const OemOptions& options) {
  const OemExport out =
      EphemerisExport(json_io::Reader(document, source), "ephemeris", source, c, epoch, options);
  const std::vector<double> times = SampleTimes(out.tf, options.step_s / c.units.tu_s);
  const EphemerisFile read = ReadEphemerisFile(document, source, c, times);
  if (read.status != cr3bp::PropagationStatus::kReachedEnd ||
      read.trajectory.size() != times.size()) {
    throw RunFailure(source + ": the re-integration stopped before tf (" +
                     std::string(cr3bp::ToString(read.status)) + "): nothing exported");
  }
  return Finish(InertialRows(read.trajectory, c, epoch),
                c,
                options,
                source,
                out,
                "the transfer re-converged in the Earth-Moon-Sun ephemeris model, integrated "
                "there again from the file's numbers and stopped every " +
                    ShortestDecimal(options.step_s) + " s and at its end\n");
}

// A fuel re-integration's accepted steps for interpolation: a switch point is recorded once, at
// the end of the arc it closes and with that arc's throttle, so it is given again with the next
// arc's, and every interval between two samples then has its own arc's throttle at both ends.
std::vector<indirect::FuelSample> StepsWithSwitchesTwice(
    const std::vector<indirect::FuelSample>& samples,
    const std::vector<indirect::FuelSwitch>& switches) {
  std::vector<indirect::FuelSample> out;
  std::size_t next = 0;
  for (const indirect::FuelSample& s : samples) {
    out.push_back(s);
    if (next < switches.size() && s.t == switches[next].t) {
      out.push_back(s);
      out.back().u = switches[next].to_on ? 1.0 : 0.0;
      ++next;
    }
  }
  return out;
}

// A minimum-fuel transfer re-converged in the ephemeris model: integrated there again with its
// switching rule, its inertial steps interpolated with the model's own rates.
OemExport ExportEphemerisFuelFile(const json_io::Json& document,
                                  const std::string& source,
                                  const cr3bp::Case& c,
                                  const ephemeris::Epoch& epoch,
                                  const OemOptions& options) {
  const OemExport out = EphemerisExport(
      json_io::Reader(document, source), "ephemeris_fuel", source, c, epoch, options);
  const EphemerisFuelFile read = ReadEphemerisFuelFile(document, source, c);
  ThrowIfShort(read.reintegration.status, source);
  const ephemeris::EphemerisFuelSystem system(
      read.problem.engine, read.problem.model, 1.0, read.smoothing);
  const std::vector<indirect::FuelSample> steps =
      StepsWithSwitchesTwice(read.reintegration.samples, read.reintegration.switches);
  std::vector<Vector7> rates;
  for (const indirect::FuelSample& s : steps) {
    rates.push_back(system.DerivativeAt(s.t, s.y, s.u).head<7>());
  }
  const cr3bp::Trajectory samples =
      SampleAlong(FuelTrajectory(steps), rates, options.step_s / c.units.tu_s);
  return Finish(InertialRows(samples, c, epoch),
                c,
                options,
                source,
                out,
                "the minimum-fuel transfer re-converged in the Earth-Moon-Sun ephemeris model, "
                "integrated there again from the file's numbers with its switching rule, "
                "sampled every " +
                    ShortestDecimal(options.step_s) + " s and at its end\n");
}

}  // namespace

cr3bp::Trajectory SampleEvery(const cr3bp::Trajectory& steps, const cr3bp::Case& c, double step) {
  std::vector<Vector7> rates;
  for (const cr3bp::TrajectorySample& s : steps.samples) rates.push_back(Derivative(s, c));
  return SampleAlong(steps, rates, step);
}

std::string OemStepError(double step_s, double duration_s) {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    return "must be a positive number of seconds, got " + ShortestDecimal(step_s);
  }
  if (duration_s / step_s + 1.0 > kMaxOemLines) {
    return Format("%s s gives %.0f data lines over the transfer's %.1f s, more than %.0f",
                  ShortestDecimal(step_s).c_str(),
                  std::floor(duration_s / step_s) + 2.0,
                  duration_s,
                  kMaxOemLines);
  }
  return "";
}

std::string CreationDateNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

OemExport ExportOem(const json_io::Json& document,
                    const std::string& source,
                    const cr3bp::Case& c,
                    const ephemeris::Epoch& epoch,
                    const OemOptions& options) {
  const json_io::Reader file(document, source);
  OemExport out;
  out.kind = file.String("kind");
  cr3bp::Trajectory steps;
  if (out.kind == "approx") {
    approx::ApproxSolution s = approx::ApproxSolutionFromJson(document, c, source);
    out.tf = s.tf;
    steps = std::move(s.trajectory);
  } else if (out.kind == "ephemeris") {
    return ExportEphemerisFile(document, source, c, epoch, options);
  } else if (out.kind == "ephemeris_fuel") {
    return ExportEphemerisFuelFile(document, source, c, epoch, options);
  } else if (out.kind == "fuel") {
    const FuelFile read = ReadFuelFile(document, source, c);
    ThrowIfShort(read.reintegration.status, source);
    out.tf = read.tf;
    steps = FuelTrajectory(
        StepsWithSwitchesTwice(read.reintegration.samples, read.reintegration.switches));
  } else if (out.kind == "indirect") {
    shooting::IndirectSolution s = shooting::IndirectSolutionFromJson(document, c, source).solution;
    // A re-integration that stops short (at a primary, out of steps) is a part of the transfer,
    // not the transfer: a numerical failure, as lt3b plot warns of it.
    ThrowIfShort(s.reintegration.status, source);
    out.tf = s.tf;
    steps = std::move(s.trajectory);
  } else {
    file.Fail("kind",
              "must be \"approx\", \"indirect\", \"fuel\", \"ephemeris\" or "
              "\"ephemeris_fuel\" to be exported, got \"" +
                  out.kind + "\"");
  }
  CheckStep(out.tf, c, options);
  const ephemeris::Epoch stop = epoch.Plus(steps.back().t * c.units.tu_s);
  ephemeris::CheckInRange(
      stop, options.epoch_field, "the transfer's end, " + DataEpoch(stop) + " TDB,");
  const cr3bp::Trajectory samples = SampleEvery(steps, c, options.step_s / c.units.tu_s);
  const char* scale = options.scale == ephemeris::LengthScale::kFixed
                          ? "fixed length unit (the case's lu_km)"
                          : "pulsating length unit (the Earth-Moon distance)";
  return Finish(MappedRows(samples, c, epoch, options),
                c,
                options,
                source,
                out,
                "the synodic CR3BP transfer re-integrated from the file's numbers, sampled every " +
                    ShortestDecimal(options.step_s) + " s and at its end\n" +
                    "COMMENT mapped through the instantaneous Earth-Moon frame of eraMoon98 with "
                    "the " +
                    scale + " (ephemeris/README.md); not propagated in an ephemeris model\n");
}

}  // namespace lt3b::validation
