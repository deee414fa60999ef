#ifndef LT3B_VALIDATION_COMPARE_H_
#define LT3B_VALIDATION_COMPARE_H_

// The paper's Table 5, recomputed: our approximate and indirect solutions beside the published
// ones, with the errors between them (validation/README.md defines every figure).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"
#include "cr3bp/trajectory.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/shooting_solver.h"

namespace lt3b::validation {

// 100 (a - b) / b: the signed relative error of a against the reference b, in percent.
double PercentError(double a, double b);

// Two indirect extremals are one solution only when their tf agree to this relative tolerance:
// the 10 N extremals of N_rev 4 to 7 differ by 5 % and more in tf (shooting/README.md), two
// converged solves of one extremal by ~1e-8. N_rev alone cannot decide it against a published
// extremal: the paper counts revolutions its own way (its 10 N reference, which lt3b reproduces
// to 7e-6 in tf, has N_rev 5 in the paper and 7 under METHOD.md §3.3).
inline constexpr double kSameExtremalTfTolerance = 1e-3;
bool SameExtremal(double tf_a, double tf_b);

// What the report says when our indirect stage produced no extremal at all (the costate estimate
// failed, or no solve got as far as a trajectory): there are then no indirect figures to give,
// and zeros in their place would read as an extremal of tf 0.
struct NoExtremal {
  shooting::ShootingStatus status = shooting::ShootingStatus::kNotRun;  // the pipeline's
  std::string message;  // why: the estimate's or the solve's own words
  double wall_s = 0.0;
};

// a against the reference b, as Table 5 prints its error column.
struct Difference {
  std::optional<double> m_p_pct;  // PercentError of m_p; absent when either m_p is
  double tf_pct = 0.0;            // PercentError of tf
  int n_rev = 0;                  // a - b
  // False when a and b are different extremals: the figures then measure the distance between
  // two families, not the error of one solution, and the report says so in words.
  bool same_family = true;
};

// The error blocks of the report, each absent when a side is missing (or, for ours, when our
// indirect solve did not converge: an unconverged point is no extremal to measure against).
struct Errors {
  std::optional<Difference> approx_vs_indirect;
  std::optional<Difference> approx_vs_published_approx;
  std::optional<Difference> indirect_vs_published_indirect;
  // The paper's column recomputed from its printed values, beside the column as printed.
  std::optional<Difference> published_approx_vs_published_indirect;
  std::optional<cr3bp::PublishedErrors> printed;
};

// Where a solution's minimum altitudes stand against the case's limit (over the Earth) and the
// surfaces of both primaries; within the touch tolerance under the limit (1e-6 km,
// ShootingSolver::Options) is on it, as an extremal that touches the bound is.
enum class AltitudeStatus {
  kHeld,           // above the required altitude, or no requirement, and outside both primaries
  kBelowRequired,  // outside the Earth but below the case's min_altitude_km
  kBelowSurface,   // inside the Earth or the Moon: the path goes through a primary
};
std::string_view ToString(AltitudeStatus status);
AltitudeStatus CheckAltitudes(const cr3bp::Altitudes& altitudes,
                              const std::optional<double>& required_km);

// The angle between two thrust directions at equal fractions of their durations (t / tf), over
// the samples of the first, time-weighted (indirect::AngleStatistics), degrees.
struct ThrustAngle {
  double rms_deg = 0.0;
  double max_deg = 0.0;
  double most_deg = 0.0;  // within this for indirect::kMostOfArc of the time
};
// Absent when either trajectory has fewer than two samples or zero duration.
std::optional<ThrustAngle> CompareThrust(const cr3bp::Trajectory& a, const cr3bp::Trajectory& b);

struct Report {
  std::string case_name;
  double tu_s = 0.0;  // the case's time unit, s: tf in days is tf tu_s / 86400
  std::optional<double> required_min_altitude_km;  // over the Earth; nullopt when off
  // The four columns of the table: ours are the records of their stages, not copies of their
  // figures; published m_p is absent where the paper printed none.
  std::optional<approx::ApproxSolution> approx;
  std::optional<shooting::RecordedExtremal> indirect;
  // Set, with indirect absent, when our indirect stage was run and produced no extremal.
  std::optional<NoExtremal> no_extremal;
  // The extremal of the same family without the altitude bound, when the bound changed it (the
  // indirect column is then the constrained one).
  std::optional<shooting::RecordedExtremal> unconstrained;
  std::optional<cr3bp::PublishedResult> published_approx;
  std::optional<cr3bp::PublishedResult> published_indirect;
  Errors errors;
  // Our approximate thrust against our indirect extremal's, set by the caller that has both
  // trajectories: how far the approximation is from the extremal in control, not only in tf.
  std::optional<ThrustAngle> thrust_angle;
  // Plain-words statements a reader must see beside the numbers: different families, an
  // unconverged solve, an altitude below the limit or the surface.
  std::vector<std::string> notes;

  double Days(double tf) const { return tf * tu_s / 86400.0; }
};

// The report of case c for whichever of our solutions exist. Our indirect solution is measured
// against the approximate one only when it converged. Approximate solutions are of one family
// when their N_rev agree (the swarm's tf is not an extremal's), the published one's N_rev read in
// our counting when our extremal reproduces the published one; indirect ones by SameExtremal.
Report Compare(const cr3bp::Case& c,
               const std::optional<approx::ApproxSolution>& approx,
               const std::optional<shooting::RecordedExtremal>& indirect);

// `lt3b verify`'s report: the approximate solution, the extremal a pipeline run shot from it
// (or, when the run produced none, no_extremal with its reason), and, when that converged, the
// angle between their thrust directions.
Report VerifyReport(const cr3bp::Case& c,
                    const approx::ApproxSolution& approx,
                    const shooting::IndirectSolution& solution,
                    const shooting::PipelineSummary& summary);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_COMPARE_H_
