#include "shooting/altitude_continuation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "cr3bp/format.h"
#include "cr3bp/units.h"
#include "shooting/solve_support.h"
#include "shooting/touch_set.h"

namespace lt3b::shooting {
namespace {

constexpr int kTf = kBoundCurveTf;
constexpr int kFirstTouch = kBoundCurveFirstTouch;

// The perigees that are not touches: (time, altitude km).
struct Perigee {
  double t = 0.0;
  double km = 0.0;
};
std::vector<Perigee> FreePerigees(const Reintegration& check, const std::vector<Touch>& touches) {
  constexpr double kSameTime = 1e-6;  // TU: a touch's own perigee, located on either side of it
  std::vector<Perigee> out;
  for (std::size_t i = 0; i < check.perigee_t.size(); ++i) {
    const double t = check.perigee_t[i];
    const bool is_touch = std::any_of(touches.begin(), touches.end(), [&](const Touch& touch) {
      return std::abs(touch.t - t) < kSameTime;
    });
    if (!is_touch) out.push_back({t, check.perigee_km[i]});
  }
  return out;
}

}  // namespace

std::string_view ToString(AltitudeContinuationTermination termination) {
  switch (termination) {
    case AltitudeContinuationTermination::kNotNeeded:
      return "no touch needed";
    case AltitudeContinuationTermination::kReachedBound:
      return "reached the bound";
    case AltitudeContinuationTermination::kStalled:
      return "not converged";
    case AltitudeContinuationTermination::kInvalidProblem:
      return "invalid problem";
    case AltitudeContinuationTermination::kNotRun:
      return "not run";
  }
  return "unknown";
}

std::string AltitudeContinuationSummary::BriefReport() const {
  std::string out = Format(
      "altitude bound %s: from %.3f km to %.3f km, %zu points, %zu "
      "active-set changes, %.2f s",
      std::string(ToString(termination)).c_str(),
      start_bound_km,
      reached_bound_km,
      path.size(),
      changes.size(),
      wall_s);
  if (termination == AltitudeContinuationTermination::kReachedBound) {
    out += "; final solve " + final_solve.BriefReport();
  } else {
    out += "; " + message;
  }
  return out;
}

std::string AltitudeContinuationSummary::FullReport() const {
  std::string out = Format(
      "Altitude-bound continuation summary\n"
      "  termination   %s\n"
      "  message       %s\n"
      "  bound         from %.6f km to %.6f km\n"
      "  stretches     %zu\n"
      "  wall time     %.3f s\n"
      "  final solve   %s",
      std::string(ToString(termination)).c_str(),
      message.c_str(),
      start_bound_km,
      reached_bound_km,
      stretches.size(),
      wall_s,
      final_solve.BriefReport().c_str());
  for (const std::string& change : changes) out += "\n  change        " + change;
  for (const AltitudePathPoint& point : path) {
    out += Format("\n  point         bound %.6f km, tf %.9f TU, %zu touches",
                  point.bound_km,
                  point.tf,
                  point.touches.size());
  }
  return out;
}

IndirectSolution SolveWithAltitudeBound(const ShootingProblem& problem,
                                        const ShootingSolver::Options& options,
                                        const Tightening& tightening,
                                        const AltitudeContinuationOptions& continuation,
                                        const IndirectSolution& unconstrained,
                                        AltitudeContinuationSummary* summary,
                                        const std::function<void(const std::string&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  *summary = AltitudeContinuationSummary{};
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto finish = [&](AltitudeContinuationTermination termination, std::string message) {
    summary->termination = termination;
    summary->message = std::move(message);
    summary->wall_s = internal::Seconds(start);
  };
  if (!problem.min_altitude_km || !unconstrained.converged || !unconstrained.touches.empty()) {
    finish(AltitudeContinuationTermination::kInvalidProblem,
           "needs a problem with a bound and a converged unconstrained extremal");
    return unconstrained;
  }
  const double h_min = *problem.min_altitude_km;
  const Reintegration& free_check = unconstrained.reintegration;
  const auto lowest = std::min_element(free_check.perigee_km.begin(), free_check.perigee_km.end());
  if (lowest == free_check.perigee_km.end() || *lowest >= h_min - continuation.perigee_margin_km) {
    summary->start_bound_km = summary->reached_bound_km =
        lowest == free_check.perigee_km.end() ? h_min : *lowest;
    finish(AltitudeContinuationTermination::kNotNeeded,
           Format("every perigee is at or above %.3f km", h_min));
    return unconstrained;
  }
  const double h_0 = *lowest;
  const double t_0 = free_check.perigee_t[lowest - free_check.perigee_km.begin()];
  summary->start_bound_km = summary->reached_bound_km = h_0;
  auto bound_at = [&](double p) { return h_0 + p * (h_min - h_0); };
  auto problem_at = [&](double p) {
    ShootingProblem at = problem;
    at.min_altitude_km = bound_at(p);
    return at;
  };
  // The perigees along the curve at the solve's own tolerance: a check of the active set, not of
  // convergence.
  ShootingSolver::Options scan_options = options;
  scan_options.reintegration = options.propagation;
  auto free_perigees = [&](const Eigen::VectorXd& w) {
    const double p = w[w.size() - 1];
    const std::vector<Touch> touches = TouchesOf(w);
    const Reintegration check =
        ShootingSolver(problem_at(p), scan_options)
            .Reintegrate(ToMultiplierOne(w.head<kUnitCostateSize>()), w[kTf], nullptr, touches);
    return FreePerigees(check, touches);
  };

  Eigen::VectorXd w(kFirstTouch + 3);
  w << unconstrained.unit, unconstrained.tf, t_0, 0.0, 0.0;
  say(
      Format("altitude bound: the lowest perigee, %.3f km at t = %.6f TU, touches from there; "
             "continuation to %.3f km",
             h_0,
             t_0,
             h_min));
  int just_added = -1;  // the touch added at this stretch's start, if any
  for (int change = 0;; ++change) {
    const int k_touches = TouchCount(w);
    const int n = kFirstTouch + 2 * k_touches;
    ArclengthProblem curve;
    curve.unknowns = n;
    curve.evaluate = [&, k_touches, n](
                         const Eigen::VectorXd& x, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
      const ShootingCostFunction cost(problem_at(x[n]),
                                      options.propagation,
                                      ShootingCostFunction::Clock::time_point::max(),
                                      k_touches);
      const double* parameters[] = {x.data(), x.data() + kTf, x.data() + kFirstTouch};
      f->resize(n);
      std::vector<double> jz(n * kUnitCostateSize), jt(n), jk(n * 2 * k_touches);
      double* jacobians[] = {jz.data(), jt.data(), jk.data()};
      if (!cost.Evaluate(parameters, f->data(), jacobian != nullptr ? jacobians : nullptr)) {
        return false;
      }
      if (jacobian == nullptr) return true;
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      jacobian->setZero(n, n + 1);
      jacobian->leftCols(kUnitCostateSize) =
          Eigen::Map<const RowMajor>(jz.data(), n, kUnitCostateSize);
      jacobian->col(kTf) = Eigen::Map<const Eigen::VectorXd>(jt.data(), n);
      jacobian->middleCols(kFirstTouch, 2 * k_touches) =
          Eigen::Map<const RowMajor>(jk.data(), n, 2 * k_touches);
      // |d| - R(p): R grows with p.
      for (int k = 0; k < k_touches; ++k) {
        (*jacobian)(kResidualSize + 2 * k, n) = -(h_min - h_0) / kTouchGapUnitKm;
      }
      return true;
    };

    // The events that end a stretch, seen at an accepted point against the one before it.
    enum class Change { kNone, kAdd, kDrop };
    Change event = Change::kNone;
    int event_index = -1;
    double event_fraction = 0.0;  // of the way from the previous point to the current one
    double event_t = 0.0;         // the added touch's time
    Eigen::VectorXd previous = w;
    std::vector<Perigee> previous_perigees = free_perigees(w);
    auto stop = [&](const ArclengthPoint& point) {
      const Eigen::VectorXd& x = point.w;
      const double p = x[n];
      if (const std::optional<MultiplierSignChange> drop = FirstNegativeMultiplier(previous, x)) {
        event = Change::kDrop;
        event_index = drop->touch;
        event_fraction = drop->fraction;
        return true;
      }
      const std::vector<Perigee> perigees = free_perigees(x);
      for (const Perigee& perigee : perigees) {
        const double gap = perigee.km - bound_at(p);
        if (gap >= -continuation.perigee_margin_km) continue;
        // The same perigee at the previous point: the nearest in time.
        double gap_before = 0.0, t_before = perigee.t,
               best = std::numeric_limits<double>::infinity();
        for (const Perigee& q : previous_perigees) {
          if (std::abs(q.t - perigee.t) < best) {
            best = std::abs(q.t - perigee.t);
            gap_before = q.km - bound_at(previous[n]);
            t_before = q.t;
          }
        }
        event = Change::kAdd;
        event_fraction = gap_before > 0.0 ? gap_before / (gap_before - gap) : 0.0;
        event_t = t_before + event_fraction * (perigee.t - t_before);
        return true;
      }
      summary->path.push_back({bound_at(p), x[kTf], TouchesOf(x)});
      summary->reached_bound_km = bound_at(p);
      say(Format("altitude bound %.4f km: tf %.9f TU, %d touches", bound_at(p), x[kTf], k_touches));
      previous = x;
      previous_perigees = perigees;
      return false;
    };
    // The stretch's start is on the curve only after Continue's correction at its own p.
    auto record_start = [&](const ArclengthPoint& point) {
      if (point.step != 0.0) return;
      previous = point.w;
      previous_perigees = free_perigees(point.w);
      summary->path.push_back({bound_at(point.w[n]), point.w[kTf], TouchesOf(point.w)});
    };
    ArclengthOptions arclength = continuation.arclength;
    arclength.p_target = 1.0;
    arclength.direction = 1.0;
    ArclengthSummary stretch = Continue(curve, w, arclength, record_start, stop);
    summary->stretches.push_back(stretch);
    if (stretch.termination == ArclengthTermination::kReachedTarget) {
      w = stretch.path.back().w;
      break;
    }
    if (stretch.termination != ArclengthTermination::kStopped) {
      finish(AltitudeContinuationTermination::kStalled,
             "the continuation stopped at " + Format("%.4f km", summary->reached_bound_km) + ": " +
                 stretch.BriefReport());
      w = previous;
      break;
    }
    if (change == continuation.max_changes) {
      finish(AltitudeContinuationTermination::kStalled,
             Format("%d active-set changes without reaching the bound", continuation.max_changes));
      w = previous;
      break;
    }
    const Eigen::VectorXd& current = stretch.path.back().w;
    const Eigen::VectorXd chord = previous + event_fraction * (current - previous);
    if (event == Change::kDrop) {
      if (event_index == just_added) {
        finish(AltitudeContinuationTermination::kStalled,
               Format("the touch added at t = %.6f TU has a negative multiplier as soon as it "
                      "is added (bound %.4f km)",
                      previous[kFirstTouch + 2 * event_index],
                      bound_at(chord[n])));
        w = previous;
        break;
      }
      summary->changes.push_back(Format("dropped the touch at t = %.6f TU (nu = 0 at %.4f km)",
                                        chord[kFirstTouch + 2 * event_index],
                                        bound_at(chord[n])));
      w = WithoutTouch(chord, event_index);
      just_added = -1;
    } else {
      summary->changes.push_back(
          Format("added a touch at the perigee of t = %.6f TU (it meets "
                 "the bound at %.4f km)",
                 event_t,
                 bound_at(chord[n])));
      w = WithTouch(chord, event_t);
      just_added = 0;
      while (w[kFirstTouch + 2 * just_added] != event_t) ++just_added;
    }
    say(summary->changes.back());
  }

  const double p_end = w[w.size() - 1];
  const UnitCostate z = w.head<kUnitCostateSize>();
  const std::vector<Touch> touches = TouchesOf(w);
  if (summary->termination == AltitudeContinuationTermination::kStalled) {
    // The last point reached, judged against the real bound: not converged.
    IndirectSolution last;
    last.unit = z.normalized();
    last.lambda0 = ToMultiplierOne(last.unit);
    last.tf = w[kTf];
    last.m_p = problem.engine.MassFlow() * last.tf;
    last.touches = touches;
    last.reintegration = ShootingSolver(problem, options)
                             .Reintegrate(last.lambda0, last.tf, &last.trajectory, touches);
    last.converged = false;
    summary->reached_bound_km = bound_at(p_end);
    return last;
  }
  IndirectSolution solution =
      ShootingSolver(problem, options).Solve(z, w[kTf], &summary->final_solve, touches);
  solution = SolveTighter(problem, options, tightening, std::move(solution), &summary->final_solve);
  summary->reached_bound_km = h_min;
  const auto negative = std::find_if(
      solution.touches.begin(), solution.touches.end(), [](const Touch& t) { return t.nu < 0.0; });
  if (negative != solution.touches.end()) {
    solution.converged = false;
    summary->final_solve.status = ShootingStatus::kNotConverged;
    summary->final_solve.message =
        Format("the touch at t = %.6f TU has nu = %.3e < 0; ", negative->t, negative->nu) +
        summary->final_solve.message;
  }
  finish(AltitudeContinuationTermination::kReachedBound, "at the case's bound");
  return solution;
}

}  // namespace lt3b::shooting
