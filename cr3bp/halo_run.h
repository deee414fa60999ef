#ifndef LT3B_CR3BP_HALO_RUN_H_
#define LT3B_CR3BP_HALO_RUN_H_

// `lt3b halo` as a library call: a periodic halo orbit corrected from a case's target (the one
// `--arrival halo` arrives on) or from Richardson's third-order guess, checked by an independent
// propagation, and its file (docs/formats.md, "halo.json") written and read back.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/halo.h"
#include "cr3bp/lagrange.h"
#include "cr3bp/state.h"
#include "cr3bp/units.h"

namespace lt3b::cr3bp {

struct HaloRunOptions {
  // Richardson's guess of this largest |z| (km) about lagrange on branch; none: the case's
  // target corrected (lagrange and branch then follow from the orbit).
  std::optional<double> az_km;
  LagrangePoint lagrange = LagrangePoint::kL1;
  HaloBranch branch = HaloBranch::kSouthern;
  std::optional<double> mu;  // in (0, 0.5]; none: the case's
  HaloHold hold = HaloHold::kZ0;
  int max_iterations = HaloCorrectorOptions{}.max_iterations;  // in [0, 1000]

  // The names InputError gives the settings (the command line's flags).
  std::string az_km_field = "az_km";
  std::string mu_field = "mu";
  std::string max_iterations_field = "max_iterations";
};

// What a run found. The orbit, its branch and the checks are meaningful when
// IsSolutionUsable(); failure says why not.
struct HaloRun {
  std::string case_name;
  Units units;
  double mu = 0.0;
  bool mu_from_case = true;
  HaloCorrectorOptions corrector;  // as run: the hold, iterations and the case's length unit
  // Richardson's guess the correction started from, with the amplitude (km) and branch asked of
  // it; none when it started from the case's target.
  struct Richardson {
    RichardsonHalo guess;
    double az_km = 0.0;
    HaloBranch branch = HaloBranch::kSouthern;
  };
  std::optional<Richardson> richardson;
  Vector6 start = Vector6::Zero();  // the state the correction started from
  HaloCorrection correction;
  LagrangePoint lagrange = LagrangePoint::kL1;
  // The sign of z at the crossing with the larger |z| (Richardson's classes).
  HaloBranch branch = HaloBranch::kSouthern;
  // The largest component of the one-period return under DOPRI5 at 1e-14 (the corrector ran
  // RKF78): the independent check.
  double dopri5_return_error = 0.0;
  // From a case's target: the target, its phase on the orbit, target - X_h(target_tau), and
  // the uncorrected target's own one-period return (RKF78 at the corrector's tolerance; none if
  // that propagation failed).
  std::optional<Vector6> target;
  double target_tau = 0.0;
  Vector6 target_offset = Vector6::Zero();
  std::optional<Vector6> target_return;
  std::string failure;

  bool IsSolutionUsable() const { return failure.empty(); }
};

// Throws InputError naming the field for settings out of range (mu, max_iterations, an az_km
// outside Richardson's range for the point) and for a case target that is not a perpendicular
// y = 0 crossing.
HaloRun RunHalo(const Case& c, const HaloRunOptions& options);

// The halo file of a usable run (docs/formats.md, "halo.json").
nlohmann::json ToJson(const HaloRun& run);

// The orbit a halo file states, re-derived from its numbers: initial and period with the file's
// mu and the corrector's integration at its recorded tolerances, characterised again (monodromy,
// stability index, return error), so that nothing is trusted. InputError names the file and field
// of anything missing or malformed, and an initial state that is not a y = 0 crossing.
HaloOrbit HaloOrbitFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_HALO_RUN_H_
