#ifndef LT3B_SHOOTING_ARCLENGTH_H_
#define LT3B_SHOOTING_ARCLENGTH_H_

// Pseudo-arclength continuation (Keller) of a curve F(u, p) = 0, F: R^(n+1) -> R^n, with the
// exact Jacobian [dF/du | dF/dp]. The continuation parameter p is one coordinate of the curve, not
// its parametrisation, so the curve is followed through turning points of p (folds), where a
// natural-parameter continuation (fixed steps in p) stops.
//
// With w = [u; p] and J(w) the n x (n+1) Jacobian, a step from a point w_k on the curve with unit
// tangent t_k (J t_k = 0, oriented along the previous tangent) of length ds:
//   predictor  w_pred = w_k + ds t_k
//   corrector  Newton on  F(w) = 0,  t_k . (w - w_pred) = 0   (the arclength condition),
//              the square (n+1) system [J; t_k^T] dw = -[F; t_k . (w - w_pred)];
//   step size  grown after a corrector that needed few iterations, shrunk after one that needed
//              many, halved after one that failed or when the new tangent turns by more than
//              max_turn_rad from the old (the curve bends faster than the predictor follows).
// A turning point lies between two points whose tangents' p components differ in sign. When p
// crosses the target value, the last point is corrected at p = p_target exactly (Newton on
// F(u, p_target) = 0 from the curve's linear interpolation there).

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace lt3b::shooting {

struct ArclengthProblem {
  int unknowns = 0;  // n: the size of u; w has n + 1 components, p last
  // F(w) (n values) and, when jacobian is not null, [dF/du | dF/dp] (n x (n+1)); false when w
  // cannot be evaluated (a propagation that fails, an unknown outside its domain).
  std::function<bool(const Eigen::VectorXd& w, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian)>
      evaluate;
};

struct ArclengthOptions {
  // Arclength steps, in the Euclidean norm of w: first, bounds.
  double initial_step = 0.02;
  double min_step = 1e-5;
  double max_step = 0.2;
  // The corrector converges when |F|_inf <= tolerance; more than max_corrector_iterations fail
  // the step. (No test on the Newton step: with a badly conditioned Jacobian, as the shooting's
  // (~5e6), the residuals' integration noise alone moves the weak directions more than any
  // useful step tolerance.)
  double tolerance = 1e-9;
  int max_corrector_iterations = 8;
  // The step grows by 1.5 after a corrector of at most this many iterations and shrinks by 0.7
  // after one of more than twice it.
  int good_iterations = 3;
  // The largest angle between successive tangents that a step may make.
  double max_turn_rad = 0.3;
  int max_points = 500;
  double max_wall_s = std::numeric_limits<double>::infinity();
  // The caller's cancellation (the Python module's Ctrl-C), asked before each step: true ends the
  // continuation at the last accepted point (kInterrupted). None by default.
  std::function<bool()> interrupt;
  // The initial direction: the tangent's p component takes this sign (+1 or -1).
  double direction = 1.0;
  // The continuation stops at the first point where p reaches p_target (landed exactly).
  double p_target = 1.0;
  // ... and gives up when p leaves [p_min, p_max].
  double p_min = -std::numeric_limits<double>::infinity();
  double p_max = std::numeric_limits<double>::infinity();

  bool IsValid(std::string* error) const;
};

enum class ArclengthTermination {
  kReachedTarget,     // a point at p = p_target with |F| within tolerance
  kStepTooSmall,      // the corrector failed with steps down to min_step
  kLeftBounds,        // p left [p_min, p_max]
  kMaxPoints,         // max_points accepted without reaching the target
  kTimedOut,          // max_wall_s ran out
  kStartNotOnCurve,   // the start does not converge onto the curve (at its own p)
  kSingularJacobian,  // the Jacobian has no one-dimensional null space at a point: no curve
  kInvalidOptions,    // ArclengthOptions::IsValid failed, or the problem is malformed
  kStopped,           // the caller's stop predicate ended it at the last point
  kInterrupted,       // ArclengthOptions::interrupt ended it at the last point
  kNotRun,            // Continue was not called
};
std::string_view ToString(ArclengthTermination termination);

struct ArclengthPoint {
  Eigen::VectorXd w;        // [u; p] on the curve
  Eigen::VectorXd tangent;  // unit, J tangent = 0
  double step = 0.0;        // the arclength step that reached it (0 at the start)
  int corrector_iterations = 0;
  bool turning = false;  // a turning point of p lies between the previous point and this one
};

struct ArclengthSummary {
  ArclengthTermination termination = ArclengthTermination::kNotRun;
  std::string message = "Continue was not called";
  std::vector<ArclengthPoint> path;  // the accepted points, the start first
  int turning_points = 0;
  int rejected_steps = 0;
  int evaluations = 0;
  double wall_s = 0.0;

  bool IsSolutionUsable() const { return termination == ArclengthTermination::kReachedTarget; }
  std::string BriefReport() const;
  // BriefReport's figures one a line, then one line per accepted point.
  std::string FullReport() const;
};

// Where p turns between two accepted points whose tangents' p components differ in sign (the
// point flagged turning and the one before it): with dw/ds taken linear in s between them (exact
// for a curve quadratic in s), dp/ds vanishes at sigma = h a / (a - b), a and b the two p
// components, h the chord, and w there is the integral of that linear derivative from before.
// Its error is that of the linear model over the chord, O(h^3) in w for a smooth curve. How the
// continuations report a fold (shooting/thrust_continuation.h).
Eigen::VectorXd TurningPointBetween(const ArclengthPoint& before, const ArclengthPoint& after);

// Follows the curve through start (corrected onto it at its own p first) until p = p_target.
// progress, when given, sees every accepted point; stop, when given, is asked at every accepted
// point after the start and ends the continuation there (kStopped) when it returns true: the
// caller's own events along the curve (a constraint that becomes active, a multiplier that
// changes sign).
ArclengthSummary Continue(const ArclengthProblem& problem,
                          const Eigen::VectorXd& start,
                          const ArclengthOptions& options,
                          const std::function<void(const ArclengthPoint&)>& progress = {},
                          const std::function<bool(const ArclengthPoint&)>& stop = {});

}  // namespace lt3b::shooting

#endif  // LT3B_SHOOTING_ARCLENGTH_H_
