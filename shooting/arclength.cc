#include "shooting/arclength.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "cr3bp/format.h"

namespace lt3b::shooting {

bool ArclengthOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "ArclengthOptions::" + message;
    return false;
  };
  if (!(min_step > 0.0)) return fail(Format("min_step must be > 0, got %g", min_step));
  if (!(initial_step >= min_step && initial_step <= max_step)) {
    return fail(Format("initial_step must be in [min_step, max_step], got %g", initial_step));
  }
  if (!std::isfinite(max_step)) return fail("max_step must be finite");
  if (!(tolerance > 0.0)) return fail(Format("tolerance must be > 0, got %g", tolerance));
  if (max_corrector_iterations < 1) {
    return fail(Format("max_corrector_iterations must be >= 1, got %d", max_corrector_iterations));
  }
  if (good_iterations < 1) {
    return fail(Format("good_iterations must be >= 1, got %d", good_iterations));
  }
  if (!(max_turn_rad > 0.0)) return fail(Format("max_turn_rad must be > 0, got %g", max_turn_rad));
  if (max_points < 1) return fail(Format("max_points must be >= 1, got %d", max_points));
  if (!(max_wall_s > 0.0)) return fail(Format("max_wall_s must be > 0, got %g", max_wall_s));
  if (direction != 1.0 && direction != -1.0) {
    return fail(Format("direction must be +1 or -1, got %g", direction));
  }
  if (!std::isfinite(p_target)) return fail("p_target must be finite");
  if (!(p_min < p_max)) return fail(Format("p_min must be < p_max, got %g, %g", p_min, p_max));
  return true;
}

std::string_view ToString(ArclengthTermination termination) {
  switch (termination) {
    case ArclengthTermination::kReachedTarget:
      return "reached the target parameter";
    case ArclengthTermination::kStepTooSmall:
      return "step too small";
    case ArclengthTermination::kLeftBounds:
      return "left the parameter bounds";
    case ArclengthTermination::kMaxPoints:
      return "max_points reached";
    case ArclengthTermination::kTimedOut:
      return "timed out";
    case ArclengthTermination::kStartNotOnCurve:
      return "start not on the curve";
    case ArclengthTermination::kSingularJacobian:
      return "singular Jacobian";
    case ArclengthTermination::kInvalidOptions:
      return "invalid options";
    case ArclengthTermination::kStopped:
      return "stopped";
    case ArclengthTermination::kInterrupted:
      return "interrupted";
    case ArclengthTermination::kNotRun:
      return "not run";
  }
  return "unknown";
}

std::string ArclengthSummary::BriefReport() const {
  const double p = path.empty() ? std::nan("") : path.back().w[path.back().w.size() - 1];
  return Format(
      "%s at p = %.6f: %zu points, %d turning points, %d rejected steps, %d evaluations, "
      "%.3f s; %s",
      std::string(ToString(termination)).c_str(),
      p,
      path.size(),
      turning_points,
      rejected_steps,
      evaluations,
      wall_s,
      message.c_str());
}

std::string ArclengthSummary::FullReport() const {
  std::string out = Format(
      "Arclength continuation summary\n"
      "  termination      %s\n"
      "  message          %s\n"
      "  points           %zu (%d turning points, %d rejected steps)\n"
      "  evaluations      %d\n"
      "  wall time        %.3f s",
      std::string(ToString(termination)).c_str(),
      message.c_str(),
      path.size(),
      turning_points,
      rejected_steps,
      evaluations,
      wall_s);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const ArclengthPoint& point = path[i];
    out += Format("\n  point %3zu  p %.9f, step %.3e, %d corrector iterations%s",
                  i,
                  point.w[point.w.size() - 1],
                  point.step,
                  point.corrector_iterations,
                  point.turning ? ", past a turning point" : "");
  }
  return out;
}

namespace {

struct Corrected {
  Eigen::VectorXd w;
  Eigen::MatrixXd jacobian;  // at w
  int iterations = 0;
};

// Newton on F(w) = 0 with the linear condition a . w = b: from the predictor, or at fixed p.
std::optional<Corrected> Newton(const ArclengthProblem& problem,
                                Eigen::VectorXd w,
                                const Eigen::VectorXd& a,
                                double b,
                                const ArclengthOptions& o,
                                int* evaluations) {
  const int n = problem.unknowns;
  Eigen::VectorXd f(n);
  Eigen::MatrixXd jacobian(n, n + 1);
  for (int it = 0;; ++it) {
    ++*evaluations;
    if (!problem.evaluate(w, &f, &jacobian) || !f.allFinite() || !jacobian.allFinite()) {
      return std::nullopt;
    }
    const double residual = f.lpNorm<Eigen::Infinity>();
    if (residual <= o.tolerance) return Corrected{w, jacobian, it};
    if (it == o.max_corrector_iterations) return std::nullopt;
    Eigen::MatrixXd m(n + 1, n + 1);
    m.topRows(n) = jacobian;
    m.row(n) = a.transpose();
    Eigen::VectorXd rhs(n + 1);
    rhs.head(n) = -f;
    rhs[n] = b - a.dot(w);
    const Eigen::VectorXd dw = m.fullPivLu().solve(rhs);
    if (!dw.allFinite()) return std::nullopt;
    w += dw;
  }
}

// The unit null vector of the n x (n+1) Jacobian, or nullopt when its rank is below n.
std::optional<Eigen::VectorXd> Tangent(const Eigen::MatrixXd& jacobian) {
  const int n = static_cast<int>(jacobian.rows());
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(jacobian.transpose());
  if (qr.rank() < n) return std::nullopt;
  const Eigen::MatrixXd q = qr.householderQ();
  return Eigen::VectorXd(q.col(n));
}

}  // namespace

Eigen::VectorXd TurningPointBetween(const ArclengthPoint& before, const ArclengthPoint& after) {
  const Eigen::Index p = before.w.size() - 1;
  const double h = (after.w - before.w).norm();
  const double a = before.tangent[p], b = after.tangent[p];
  const double sigma = h * a / (a - b);
  return before.w + sigma * (before.tangent + 0.5 * (sigma / h) * (after.tangent - before.tangent));
}

ArclengthSummary Continue(const ArclengthProblem& problem,
                          const Eigen::VectorXd& start,
                          const ArclengthOptions& o,
                          const std::function<void(const ArclengthPoint&)>& progress,
                          const std::function<bool(const ArclengthPoint&)>& stop) {
  const auto clock_start = std::chrono::steady_clock::now();
  auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  };
  ArclengthSummary summary;
  auto finish = [&](ArclengthTermination termination, std::string message) {
    summary.termination = termination;
    summary.message = std::move(message);
    summary.wall_s = elapsed_s();
    return summary;
  };
  std::string error;
  if (!o.IsValid(&error)) return finish(ArclengthTermination::kInvalidOptions, error);
  const int n = problem.unknowns;
  if (n < 1 || start.size() != n + 1 || !problem.evaluate) {
    return finish(ArclengthTermination::kInvalidOptions,
                  Format("the problem needs unknowns >= 1, evaluate, and a start of unknowns + 1 "
                         "components (got %d unknowns, a start of %d)",
                         n,
                         static_cast<int>(start.size())));
  }
  const Eigen::VectorXd e_p = Eigen::VectorXd::Unit(n + 1, n);
  const std::optional<Corrected> first =
      Newton(problem, start, e_p, start[n], o, &summary.evaluations);
  if (!first) {
    return finish(ArclengthTermination::kStartNotOnCurve,
                  Format("Newton at p = %.6g did not converge within %d iterations",
                         start[n],
                         o.max_corrector_iterations));
  }
  std::optional<Eigen::VectorXd> tangent = Tangent(first->jacobian);
  if (!tangent) return finish(ArclengthTermination::kSingularJacobian, "at the start");
  if ((*tangent)[n] * o.direction < 0.0) *tangent = -*tangent;
  ArclengthPoint point{first->w, *tangent, 0.0, first->iterations, false};
  summary.path.push_back(point);
  if (progress) progress(point);
  if (point.w[n] == o.p_target) return finish(ArclengthTermination::kReachedTarget, "at the start");

  double ds = o.initial_step;
  while (true) {
    if (static_cast<int>(summary.path.size()) >= o.max_points) {
      return finish(ArclengthTermination::kMaxPoints, Format("%d points", o.max_points));
    }
    if (elapsed_s() > o.max_wall_s) {
      return finish(ArclengthTermination::kTimedOut, Format("after %.1f s", elapsed_s()));
    }
    if (o.interrupt && o.interrupt()) {
      return finish(ArclengthTermination::kInterrupted,
                    Format("by the caller after %d points", static_cast<int>(summary.path.size())));
    }
    const ArclengthPoint last = summary.path.back();  // a copy: the path grows below
    auto reject = [&](const char* why) -> std::optional<ArclengthSummary> {
      ++summary.rejected_steps;
      ds *= 0.5;
      if (ds < o.min_step) {
        return finish(ArclengthTermination::kStepTooSmall,
                      Format("below %.1e after p = %.6g (%s)", o.min_step, last.w[n], why));
      }
      return std::nullopt;
    };
    const Eigen::VectorXd predicted = last.w + ds * last.tangent;
    const std::optional<Corrected> next = Newton(
        problem, predicted, last.tangent, last.tangent.dot(predicted), o, &summary.evaluations);
    if (!next) {
      if (auto done = reject("the corrector did not converge")) return *done;
      continue;
    }
    std::optional<Eigen::VectorXd> t = Tangent(next->jacobian);
    if (!t) return finish(ArclengthTermination::kSingularJacobian, Format("at p = %g", next->w[n]));
    if (t->dot(last.tangent) < 0.0) *t = -*t;
    const double turn = std::acos(std::clamp(t->dot(last.tangent), -1.0, 1.0));
    if (turn > o.max_turn_rad) {
      if (auto done = reject("the tangent turned too fast")) return *done;
      continue;
    }
    const double p0 = last.w[n] - o.p_target;
    const double p1 = next->w[n] - o.p_target;
    if (p1 == 0.0 || (p0 < 0.0) != (p1 < 0.0)) {
      // Crossed the target: land on it from the chord's point there.
      Eigen::VectorXd chord = last.w + (p0 / (p0 - p1)) * (next->w - last.w);
      chord[n] = o.p_target;
      const std::optional<Corrected> landed =
          Newton(problem, chord, e_p, o.p_target, o, &summary.evaluations);
      std::optional<Eigen::VectorXd> landed_tangent;
      if (landed) landed_tangent = Tangent(landed->jacobian);
      if (!landed || !landed_tangent) {
        if (auto done = reject("no landing on the target")) return *done;
        continue;
      }
      if (landed_tangent->dot(last.tangent) < 0.0) *landed_tangent = -*landed_tangent;
      const bool turning = (*landed_tangent)[n] * last.tangent[n] < 0.0;
      summary.turning_points += turning;
      summary.path.push_back(
          {landed->w, *landed_tangent, (landed->w - last.w).norm(), landed->iterations, turning});
      if (progress) progress(summary.path.back());
      if (stop && stop(summary.path.back())) {
        return finish(ArclengthTermination::kStopped, "stopped by the caller at p_target");
      }
      return finish(ArclengthTermination::kReachedTarget, "landed at p_target");
    }
    const bool turning = (*t)[n] * last.tangent[n] < 0.0;
    summary.turning_points += turning;
    summary.path.push_back({next->w, *t, ds, next->iterations, turning});
    if (progress) progress(summary.path.back());
    if (stop && stop(summary.path.back())) {
      return finish(ArclengthTermination::kStopped,
                    Format("stopped by the caller at p = %.6g", next->w[n]));
    }
    if (next->w[n] < o.p_min || next->w[n] > o.p_max) {
      return finish(ArclengthTermination::kLeftBounds,
                    Format("p = %.6g outside [%g, %g]", next->w[n], o.p_min, o.p_max));
    }
    if (next->iterations <= o.good_iterations) {
      ds = std::min(1.5 * ds, o.max_step);
    } else if (next->iterations > 2 * o.good_iterations) {
      ds = std::max(0.7 * ds, o.min_step);
    }
  }
}

}  // namespace lt3b::shooting
