#ifndef LT3B_CR3BP_HALO_H_
#define LT3B_CR3BP_HALO_H_

// Periodic halo orbits of the ballistic CR3BP about L1 and L2: Richardson's third-order
// first guess, the differential correction of a symmetric halo (two perpendicular y = 0
// crossings half a period apart), and the orbit as a state-at-phase function X_h(tau).
//
// A halo here starts at its reference crossing, y = 0 with vx = vz = 0 at the smaller x (the side
// of the Earth for L1, of the Moon for L2), where Richardson's tau1 = 0. The symmetry of the
// CR3BP under (y, t) -> (-y, -t) closes the orbit after twice the time to the next crossing, if
// that crossing is perpendicular too: the corrector asks only that.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/integrator.h"
#include "cr3bp/lagrange.h"
#include "cr3bp/state.h"

namespace lt3b::cr3bp {

using BallisticState = std::array<double, 6>;
// [x(6), Phi(36) column-major]: the state and its state transition matrix.
using BallisticStmState = std::array<double, 42>;

// The ballistic CR3BP, x' = f(x) (eq. 8 without thrust).
Vector6 BallisticDerivative(const Vector6& x, double mu);
// A = df/dx = [[0, I], [G, W]], G = dg/dr (symmetric), W the Coriolis block [[0, 2, 0], [-2, 0, 0],
// [0, 0, 0]].
Matrix6 BallisticJacobian(const Vector6& x, double mu);

// The right-hand sides for the integration core.
struct BallisticSystem {
  double mu = 0.0;
  void operator()(const BallisticState& y, BallisticState& dy, double t) const;
};
// The state and its STM, Phi' = A(x) Phi, Phi(t0) = I.
struct BallisticStmSystem {
  double mu = 0.0;
  void operator()(const BallisticStmState& y, BallisticStmState& dy, double t) const;
};

// x of the point and gamma, its distance from the Moon, both in LU.
double LagrangeX(double mu, LagrangePoint point);
double LagrangeGamma(double mu, LagrangePoint point);

// The out-of-plane amplitudes Az (LU) for which lt3b builds a halo from Richardson's guess:
// Az / gamma in [0.02, 0.4]. Below, the halo is too near its bifurcation from the planar Lyapunov
// orbit, where the corrector's Jacobian with z0 held becomes singular; above, the expansion in
// Az / gamma is no longer a guess inside the corrector's basin (at 0.5 the L2 guess of the
// Earth-Moon system no longer converges; tests/halo_test.cc corrects both ends for L1 and L2).
struct AmplitudeRange {
  double lo = 0.0;
  double hi = 0.0;
};
AmplitudeRange RichardsonAmplitudeRange(double mu, LagrangePoint point);

// The coefficients of Richardson's third-order solution about a collinear point, in its units:
// lengths in gamma, time in TU (Richardson 1980, "Analytic construction of periodic orbits about
// the collinear points", Celestial Mechanics 22, 241-253).
struct RichardsonCoefficients {
  double gamma = 0.0;
  double c2 = 0.0, c3 = 0.0, c4 = 0.0;
  double lambda = 0.0;  // in-plane frequency of the linearised motion
  double k = 0.0;       // y amplitude over x amplitude of the linearised motion
  double delta = 0.0;   // lambda^2 - c2: the frequency mismatch that ties Ax to Az
  double a21 = 0.0, a22 = 0.0, a23 = 0.0, a24 = 0.0, a31 = 0.0, a32 = 0.0;
  double b21 = 0.0, b22 = 0.0, b31 = 0.0, b32 = 0.0;
  double d21 = 0.0, d31 = 0.0, d32 = 0.0;
  double s1 = 0.0, s2 = 0.0;  // frequency corrections
  double l1 = 0.0, l2 = 0.0;  // amplitude constraint l1 Ax^2 + l2 Az^2 + delta = 0
};
RichardsonCoefficients ComputeRichardsonCoefficients(double mu, LagrangePoint point);

struct RichardsonHalo {
  double az = 0.0;      // out-of-plane amplitude, LU
  double ax = 0.0;      // in-plane amplitude that the constraint ties to it, LU
  double period = 0.0;  // third-order period, TU
  // Synodic state at the reference crossing (t = 0).
  Vector6 initial = Vector6::Zero();
};
// Throws std::invalid_argument naming "az" when az is outside RichardsonAmplitudeRange, and "mu"
// outside (0, 0.5].
RichardsonHalo RichardsonGuess(double mu, LagrangePoint point, HaloBranch branch, double az);
// The third-order synodic state t TU after the reference crossing (the same checks).
Vector6 RichardsonState(double mu, LagrangePoint point, HaloBranch branch, double az, double t);

enum class HaloHold {
  kZ0,  // z0 fixed, x0 and vy0 corrected: a halo of a given amplitude
  kX0,  // x0 fixed, z0 and vy0 corrected
};
std::string_view ToString(HaloHold hold);  // "z0", "x0"
// "z0" or "x0"; otherwise an InputError "<field> must be z0 or x0, got '<text>'".
HaloHold ParseHaloHold(std::string_view text, const std::string& field);

struct HaloCorrectorOptions {
  HaloHold hold = HaloHold::kZ0;
  // Converged when |(vx, vz)| at the half-period crossing is at most this (LU/TU). The
  // propagation at 1e-13 leaves ~1e-14 of noise in it, and Newton's last step from 1e-9 lands
  // near that.
  double tolerance = 1e-11;
  int max_iterations = 25;
  // The propagations of the correction, the monodromy and X_h(tau). RKF78 at 1e-13 returns the
  // 10 N halo to 1e-12 after a period even though the orbit amplifies errors ~1e3-fold.
  IntegratorOptions integrator = IntegratorOptions::WithTolerance(1e-13);
  // The case's length unit, for the integration core's guard spheres about the primaries.
  double lu_km = 384405.0;
  // The crossing is looked for up to this long after the start (TU): an L1 or L2 halo of the
  // Earth-Moon system crosses after ~1.4-1.8 TU.
  double max_half_period = 10.0;

  bool IsValid(std::string* error) const;
};

enum class HaloStatus {
  kNotRun,                     // CorrectHalo was not called
  kConverged,                  // the half-period crossing is perpendicular within the tolerance
  kNotConverged,               // max_iterations corrections did not get there
  kNoCrossing,                 // no y = 0 crossing within max_half_period, or a propagation failed
  kSingular,                   // the 2x2 correction matrix could not be inverted
  kNotAPerpendicularCrossing,  // the start has y, vx or vz != 0: nothing to correct from
  kInvalidOptions,             // HaloCorrectorOptions::IsValid failed
};
std::string_view ToString(HaloStatus status);

struct HaloSummary {
  HaloStatus status = HaloStatus::kNotRun;
  std::string message = "CorrectHalo was not called";
  int iterations = 0;
  // |(vx, vz)| at the half-period crossing of the start and after every correction.
  std::vector<double> residuals;

  bool IsSolutionUsable() const { return status == HaloStatus::kConverged; }
  // "converged in 4 iterations: |(vx, vz)| 3.2e-05 -> 1.1e-09 -> 2.3e-15".
  std::string BriefReport() const;
};

// A corrected halo orbit: X_h(tau) for tau in [0, period), tau = 0 the reference crossing.
class HaloOrbit {
 public:
  HaloOrbit() = default;
  HaloOrbit(double mu, const Vector6& initial, double period, const HaloCorrectorOptions& options);

  double mu() const { return mu_; }
  const Vector6& initial() const { return initial_; }
  double period() const { return period_; }
  double jacobi() const;
  // The STM over one period from the reference crossing; this and the three below are filled by
  // Characterize().
  const Matrix6& monodromy() const { return monodromy_; }
  // (|lambda_max| + 1 / |lambda_max|) / 2 of the monodromy's eigenvalues: 1 for a stable orbit.
  double stability_index() const { return stability_index_; }
  double max_abs_z() const { return max_abs_z_; }
  // The state after one period of the propagation that built the monodromy, minus the start.
  const Vector6& return_error() const { return return_error_; }

  // Propagates one period with the STM. False (with a message) if that propagation failed.
  bool Characterize(std::string* error);

  // X_h(tau), tau taken modulo the period: forward from the reference crossing for the first half
  // and backward from it for the second, so that no phase is ever more than half a period of this
  // strongly unstable flow from the corrected state. nullopt (with a message) if the propagation
  // failed.
  std::optional<Vector6> StateAt(double tau, std::string* error = nullptr) const;

 private:
  double mu_ = 0.0;
  Vector6 initial_ = Vector6::Zero();
  double period_ = 0.0;
  HaloCorrectorOptions options_;
  Matrix6 monodromy_ = Matrix6::Zero();
  double stability_index_ = 0.0;
  double max_abs_z_ = 0.0;
  Vector6 return_error_ = Vector6::Zero();
};

struct HaloCorrection {
  HaloOrbit orbit;  // meaningful when summary.IsSolutionUsable(), characterised
  HaloSummary summary;
};

// Corrects a guess [x0, 0, z0, 0, vy0, 0] onto a symmetric halo by Newton's method on (vx, vz) at
// the next y = 0 crossing, the held coordinate fixed (HaloCorrectorOptions::hold).
HaloCorrection CorrectHalo(const Vector6& guess, double mu, const HaloCorrectorOptions& options);

// The time to the next y = 0 crossing from a state on y = 0, the state there and its STM;
// nullopt when there is none within max_t. For tests and the corrector.
struct HalfPeriodCrossing {
  double t = 0.0;
  Vector6 state = Vector6::Zero();
  Matrix6 stm = Matrix6::Zero();
};
std::optional<HalfPeriodCrossing> NextCrossing(const Vector6& start,
                                               double mu,
                                               double max_t,
                                               const IntegratorOptions& integrator,
                                               double lu_km,
                                               std::string* error);

// The target a case file names as a halo (HaloTarget, cr3bp/case.h): Richardson's guess for its
// point, branch and amplitude, corrected with z0 held under mu, at phase * period from the
// reference crossing. Throws std::invalid_argument for an amplitude outside the range; nullopt
// (with the corrector's report) when the correction fails.
std::optional<Vector6> HaloTargetState(const HaloTarget& target,
                                       double mu,
                                       double lu_km,
                                       std::string* error);

// The halo a case's target lies on, and the target's phase on it: the one orbit that `lt3b halo
// --case` reports and `--arrival halo` arrives on. A target named as a halo (Case::target_halo)
// gives that orbit (Richardson's guess corrected, z0 held) and tau = phase * period; a target
// given as a state, a perpendicular y = 0 crossing, is corrected onto the nearest halo with
// options.hold fixed and tau = 0 (the corrected reference crossing is the orbit's point nearest
// the target: they differ by the correction alone). The orbit is characterised when
// correction.summary.IsSolutionUsable(); mu and the guard spheres are the case's.
struct CaseHalo {
  HaloCorrection correction;
  double target_tau = 0.0;  // TU from correction.orbit.initial() along the ballistic flow
};
CaseHalo CorrectCaseTarget(const Case& c, HaloCorrectorOptions options, double mu);

// The halo a problem arrives on with the insertion phase free (--arrival halo), and the
// phase of its fixed target on it, where a free-phase solve starts.
struct HaloArrival {
  HaloOrbit orbit;
  double target_tau = 0.0;  // TU from orbit.initial() along the ballistic flow
};
// Where a transfer must end: the paper's fixed target, or anywhere on the target's halo (the
// insertion phase free).
enum class Arrival { kPoint, kHalo };
std::string_view ToString(Arrival arrival);  // "point", "halo"
// "" when text is "point" or "halo", else what is wrong with it ("must be point or halo, got
// 'x'"): the one check of the setting's text, which the command line runs at parsing.
std::string ArrivalError(std::string_view text);
// The arrival text names; otherwise an InputError "<field> must be point or halo, got '<text>'".
Arrival ParseArrival(std::string_view text, const std::string& field);
// The halo a problem of case c arrives on: none for kPoint, the case's halo (CorrectCaseTarget,
// as `lt3b halo --case` reports it) for kHalo. Throws InputError naming field (the caller's name
// for the setting) for a target that is not a perpendicular y = 0 crossing, and RunFailure
// (cr3bp/input_error.h) when the correction does not converge.
std::optional<HaloArrival> ResolveArrival(const Case& c,
                                          Arrival arrival,
                                          const std::string& field = "arrival");

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_HALO_H_
