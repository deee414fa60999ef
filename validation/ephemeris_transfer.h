#ifndef LT3B_VALIDATION_EPHEMERIS_TRANSFER_H_
#define LT3B_VALIDATION_EPHEMERIS_TRANSFER_H_

// The runner of `lt3b ephemeris`: a CR3BP minimum-time extremal (an indirect file) taken to the
// sky at an epoch. Its image is integrated open-loop in the ephemeris model (how far it ends from
// the target there), then re-converged by continuation in eps (shooting/ephemeris_shooting.h);
// the result is written as ephemeris.json, ephemeris.md and plots.

#include <span>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "ephemeris/epoch.h"
#include "shooting/arclength.h"
#include "shooting/ephemeris_shooting.h"
#include "shooting/fuel_shooting.h"
#include "shooting/shooting_solver.h"
#include "validation/plot.h"

namespace lt3b::validation {

struct EphemerisTransferOptions {
  shooting::ShootingSolver::Options shooting;
  // Steps in the norm of (z, tf, eps); the curve is short (eps from 0 to 1, tf moving by
  // percents), so a few dozen points at most.
  shooting::ArclengthOptions arclength = [] {
    shooting::ArclengthOptions o;
    o.initial_step = 0.05;
    o.max_step = 0.25;
    o.max_points = 200;
    o.max_wall_s = 1800.0;
    return o;
  }();
  // The model's table reaches this far beyond the CR3BP's tf (TU), for the tf the continuation
  // moves to.
  double table_margin_tu = 1.0;
  std::string epoch_field = "epoch";
  // The fuel runner's: its propagation, re-integration, tolerances, Newton and wall clock (the
  // arclength settings above are both runners').
  shooting::FuelOptions fuel;
};

// The CR3BP transfer's image flown open-loop in the ephemeris model (eps = 1): from the fixed
// map's departure with the circling frame's costates, for the CR3BP's tf.
struct OpenLoopMiss {
  indirect::PropagationStatus status = indirect::PropagationStatus::kReachedEnd;
  double position_km = 0.0;
  double velocity_mps = 0.0;
};

struct EphemerisTransfer {
  std::string source;
  ephemeris::Epoch epoch;
  double cr3bp_tf = 0.0;
  double cr3bp_m_p = 0.0;
  int cr3bp_n_rev = 0;
  cr3bp::Trajectory cr3bp_trajectory;  // synodic, the file's re-integration
  double cr3bp_min_altitude_km = 0.0;  // over the Earth, at its located perigees
  OpenLoopMiss open_loop;
  shooting::EphemerisContinuation continuation;
  double wall_s = 0.0;
};

// Reads the indirect file document (source names it), checks it can be used and runs the
// whole. InputError naming the field: "kind" for a file that is not an indirect extremal,
// "touches" for one with touches of the altitude bound (the ephemeris shooting has no bound),
// "arrival" for a free insertion phase, "converged" for a file that is not converged, and the
// epoch field for a transfer (with its margin) outside the ephemeris's validity.
EphemerisTransfer RunEphemerisTransfer(const json_io::Json& document,
                                       const std::string& source,
                                       const cr3bp::Case& c,
                                       const ephemeris::Epoch& epoch,
                                       const EphemerisTransferOptions& options);

// The file of kind "ephemeris" (docs/formats.md): everything another tool needs to integrate the
// transfer again from its numbers.
json_io::Json EphemerisTransferToJson(const EphemerisTransfer& transfer,
                                      const cr3bp::Case& c,
                                      const EphemerisTransferOptions& options);

// The report: tf and m_p against the CR3BP, the open-loop miss, the continuation's steps.
std::string EphemerisTransferReport(const EphemerisTransfer& transfer, const cr3bp::Case& c);

// The re-converged transfer and the CR3BP one drawn together in the synodic frame, the
// ephemeris one through the pulsating map's inverse (the real Earth-Moon frame).
PlotResult PlotEphemerisTransfer(const EphemerisTransfer& transfer,
                                 const cr3bp::Case& c,
                                 const std::string& out_dir,
                                 const PlotOptions& options = {});

// A file of kind "ephemeris" read back: its problem (the case at its epoch) and the extremal
// re-integrated from its numbers, samples inertial. InputError naming the field for what it
// cannot use.
struct EphemerisFile {
  ephemeris::Epoch epoch;
  double tf = 0.0;
  indirect::Costate lambda0 = indirect::Costate::Zero();
  cr3bp::Trajectory trajectory;  // inertial, normalised
  indirect::PropagationStatus status = indirect::PropagationStatus::kReachedEnd;
};
EphemerisFile ReadEphemerisFile(const json_io::Json& document,
                                const std::string& source,
                                const cr3bp::Case& c,
                                std::span<const double> stop_times = {});

// A file of kind "ephemeris_fuel" read back: the transfer integrated again in its model from its
// numbers at its smoothing (shooting::ReintegrateEphemerisFuel at the fuel re-integration's
// tolerance, eps = 1), samples inertial at the accepted steps. InputError naming the field.
struct EphemerisFuelFile {
  shooting::EphemerisProblem problem;  // the case at the file's epoch, over [0, tf]
  double tf = 0.0;
  double smoothing = 0.0;
  indirect::Costate lambda0 = indirect::Costate::Zero();
  shooting::EphemerisFuelReintegration reintegration;
};
EphemerisFuelFile ReadEphemerisFuelFile(const json_io::Json& document,
                                        const std::string& source,
                                        const cr3bp::Case& c);

// The fuel runner of `lt3b ephemeris`: a CR3BP minimum-fuel extremal (a file of kind "fuel",
// bang-bang) taken to the sky at an epoch at its own tf. Its image flown open-loop in the model
// (eps = 1), then re-converged by continuation in eps at the file's smoothing (0: bang-bang, the
// switches located as events throughout) and Newton at eps = 1
// (shooting::ContinueFuelToEphemeris).
struct EphemerisFuelTransfer {
  std::string source;
  ephemeris::Epoch epoch;
  double tf = 0.0;  // the CR3BP's, kept (the fuel problem's time is fixed)
  double smoothing = 0.0;
  double cr3bp_m_p = 0.0;
  int cr3bp_n_rev = 0;
  int cr3bp_switches = 0;              // of the file's re-integration
  cr3bp::Trajectory cr3bp_trajectory;  // synodic, the file's re-integration, thrust u alpha
  OpenLoopMiss open_loop;
  shooting::EphemerisFuelContinuation continuation;
  double wall_s = 0.0;
};

// Reads the fuel file document (source names it) and runs the whole. InputError naming the
// field: "kind" for a file that is not a fuel extremal, "eps" for a smoothing other than 0 (a
// converged fuel file is bang-bang; a smoothed one is an unfinished homotopy), "converged" for
// a file that is not converged, and the epoch field for a transfer outside the validity.
EphemerisFuelTransfer RunEphemerisFuelTransfer(const json_io::Json& document,
                                               const std::string& source,
                                               const cr3bp::Case& c,
                                               const ephemeris::Epoch& epoch,
                                               const EphemerisTransferOptions& options);

// The file of kind "ephemeris_fuel" (docs/formats.md): the model, epoch, frame, units, costate
// scale and switching rule, so that another tool integrates the transfer again from its numbers.
json_io::Json EphemerisFuelTransferToJson(const EphemerisFuelTransfer& transfer,
                                          const cr3bp::Case& c,
                                          const EphemerisTransferOptions& options);

// The report: m_p and the switches against the CR3BP, the open-loop miss, the continuation.
std::string EphemerisFuelTransferReport(const EphemerisFuelTransfer& transfer,
                                        const cr3bp::Case& c);

// The re-converged fuel transfer and the CR3BP one, as PlotEphemerisTransfer draws them.
PlotResult PlotEphemerisFuelTransfer(const EphemerisFuelTransfer& transfer,
                                     const cr3bp::Case& c,
                                     const std::string& out_dir,
                                     const PlotOptions& options = {});

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_EPHEMERIS_TRANSFER_H_
