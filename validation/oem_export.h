#ifndef LT3B_VALIDATION_OEM_EXPORT_H_
#define LT3B_VALIDATION_OEM_EXPORT_H_

// CCSDS Orbit Ephemeris Message (OEM 2.0, CCSDS 502.0-B-2) in KVN of an lt3b transfer at an
// epoch: the solution file re-integrated by its reader, sampled every step, each sample mapped
// to the Earth-centred inertial frame (ephemeris::SynodicMap) and written as a data line in km
// and km/s. The layout, in the standard's order:
//   CCSDS_OEM_VERS = 2.0, COMMENT lines, CREATION_DATE, ORIGINATOR      (header)
//   META_START, COMMENT lines, OBJECT_NAME, OBJECT_ID, CENTER_NAME, REF_FRAME, TIME_SYSTEM,
//     START_TIME, STOP_TIME, INTERPOLATION, INTERPOLATION_DEGREE, META_STOP   (metadata)
//   COMMENT lines, then "epoch x y z x_dot y_dot z_dot" lines            (ephemeris data)
// The standard admits COMMENT lines only at the start of the header, of the metadata and of the
// data (before the first data line), so the mass and thrust, which it has no keywords for, are a
// table of COMMENT lines at the start of the data, one per data line with the same epoch.

#include <string>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "cr3bp/trajectory.h"
#include "ephemeris/epoch.h"
#include "ephemeris/frame.h"

namespace lt3b::validation {

// The samples of a re-integration every step TU from its first sample, and its last, between
// its accepted steps: the position the quintic Hermite of r, v and a at the two steps (a from
// eq. 8 with the step's thrust), the velocity that polynomial's rate, the mass linear at the
// step's throttle, the thrust vector (direction times throttle) interpolated linearly and
// renormalised to that throttle. (The readers return the accepted steps only; the quintic's
// error falls as h^6 where the core's cubic interpolant's falls as h^4: 6 m on 10 N.)
cr3bp::Trajectory SampleEvery(const cr3bp::Trajectory& steps, const cr3bp::Case& c, double step);

// The most data lines an export writes: a step that would give more is refused.
inline constexpr double kMaxOemLines = 1e6;

// "" when step_s (seconds) is positive and gives at most kMaxOemLines over duration_s, else why.
std::string OemStepError(double step_s, double duration_s);

struct OemOptions {
  // Seconds between data lines; the end point is added. At 120 s a degree-7 Hermite (the
  // INTERPOLATION the file states) through 10 N's states misses its 60 s samples by 1 cm at
  // most, at the lowest perigee (docs/export.md); at 300 s by 11 m.
  double step_s = 120.0;
  // The map of the samples: fixed keeps the departure's size (ephemeris/frame.h).
  ephemeris::LengthScale scale = ephemeris::LengthScale::kFixed;
  std::string creation_date;  // CREATION_DATE, UTC "YYYY-MM-DDThh:mm:ss" (CreationDateNow)
  // The names InputError gives the step and the epoch (the command line's "--step-s" and
  // "--epoch").
  std::string step_field = "step_s";
  std::string epoch_field = "epoch";
};

// The current UTC time as CREATION_DATE states it, to the second.
std::string CreationDateNow();

// What one export wrote.
struct OemExport {
  std::string text;  // the whole file
  std::string kind;  // the solution file's
  int data_lines = 0;
  std::string start_time, stop_time;  // TDB
  double tf = 0.0;                    // TU
};

// The OEM of the solution file document (source names it in messages) written for case c, its
// transfer starting at epoch. Kinds "approx", "indirect" and "fuel" are re-integrated by their
// readers (approx::ApproxSolutionFromJson, shooting::IndirectSolutionFromJson, ReadFuelFile: its
// switching rule, switches located as events) and mapped by the options' scale; kinds
// "ephemeris" and "ephemeris_fuel" (validation/ephemeris_transfer.h) are integrated in their own
// model from their own epoch, which epoch must equal, the first stopped exactly at each sample,
// the second interpolated between its steps with the model's rates: their states are inertial
// already. InputError names the field: "kind" for another kind, the step
// (OemStepError), the epoch for a transfer that ends outside the ephemeris's validity or an
// ephemeris file's other epoch, and whatever the reader refuses; RunFailure for a file whose
// re-integration does not reach its tf.
OemExport ExportOem(const json_io::Json& document,
                    const std::string& source,
                    const cr3bp::Case& c,
                    const ephemeris::Epoch& epoch,
                    const OemOptions& options);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_OEM_EXPORT_H_
