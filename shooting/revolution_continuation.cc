#include "shooting/revolution_continuation.h"

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <utility>

#include "cr3bp/format.h"
#include "shooting/target_curve.h"

namespace lt3b::shooting {

std::string_view ToString(RevolutionContinuationTermination termination) {
  switch (termination) {
    case RevolutionContinuationTermination::kNotRun:
      return "not run";
    case RevolutionContinuationTermination::kConverged:
      return "converged";
    case RevolutionContinuationTermination::kCurveStopped:
      return "curve stopped";
    case RevolutionContinuationTermination::kNotConverged:
      return "not converged";
  }
  return "unknown";
}

SolveRecord RotationRecord(const RevolutionContinuationSummary& summary) {
  SolveRecord record;
  record.method = Format("rotation from N_rev %d", summary.from_n_rev);
  record.status = summary.final_solve.status;
  record.message = summary.final_solve.message;
  record.tolerances = summary.final_solve.tolerances;
  record.iterations = summary.final_solve.iterations;
  record.wall_s = summary.curve.wall_s + summary.final_solve.wall_s;
  return record;
}

std::string RevolutionContinuationSummary::FullReport() const {
  return Format(
      "Revolution continuation summary\n"
      "  termination   %s\n"
      "  N_rev         %d -> %d\n"
      "  curve         %s\n"
      "  final solve   %s",
      std::string(ToString(termination)).c_str(),
      from_n_rev,
      from_n_rev + direction,
      curve.BriefReport().c_str(),
      final_solve.BriefReport().c_str());
}

std::string RevolutionContinuationSummary::BriefReport() const {
  std::string report = Format(
      "N_rev %d -> %d: curve %s", from_n_rev, from_n_rev + direction, curve.BriefReport().c_str());
  if (curve.IsSolutionUsable()) return report + "; final solve " + final_solve.BriefReport();
  // Where the curve stopped, for the scan's "not reached": the multiplier's sign decides whether
  // the point is a minimum-time extremal at all (lambda0 > 0).
  if (!curve.path.empty()) {
    const ArclengthPoint& last = curve.path.back();
    report += Format("; last point tf %.6f TU, lambda0 %.4f (unit costate), step %.2e",
                     last.w[kUnitCostateSize],
                     last.w[0],
                     last.step);
  }
  return report;
}

cr3bp::Vector6 RotatedAboutEarth(const cr3bp::Vector6& target, double mu, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  const double x = target[0] + mu, y = target[1];
  cr3bp::Vector6 out = target;
  out[0] = -mu + c * x - s * y;
  out[1] = s * x + c * y;
  out[3] = c * target[3] - s * target[4];
  out[4] = s * target[3] + c * target[4];
  return out;
}

IndirectSolution SolveByRevolutionContinuation(
    const ShootingProblem& problem,
    const ShootingSolver::Options& options,
    const RevolutionContinuationOptions& continuation,
    const indirect::Costate& lambda,
    double tf,
    int from_n_rev,
    int direction,
    RevolutionContinuationSummary* summary,
    const std::function<void(const ArclengthPoint&)>& progress) {
  *summary = RevolutionContinuationSummary{};
  summary->from_n_rev = from_n_rev;
  summary->direction = direction;
  const double turn = 2.0 * std::numbers::pi * direction;
  constexpr int kN = kTargetCurveParameter;
  // d target / dp = turn [z x (r - r_E); z x v] at the rotated target.
  const auto rotated = [&](double p) {
    return RotatedAboutEarth(problem.target, problem.mu, turn * p);
  };
  const ArclengthProblem curve = TargetCurve(problem, options.propagation, rotated, [&](double p) {
    const cr3bp::Vector6 t = rotated(p);
    cr3bp::Vector6 d;
    d << -t[1] * turn, (t[0] + problem.mu) * turn, 0.0, -t[4] * turn, t[3] * turn, 0.0;
    return d;
  });
  Eigen::VectorXd start(kN + 1);
  start << ToUnitForm(lambda), tf, 0.0;
  ArclengthOptions arclength = continuation.arclength;
  arclength.p_target = 1.0;
  arclength.direction = 1.0;
  arclength.p_min = std::min(arclength.p_min, -1.0);
  summary->curve = Continue(curve, start, arclength, progress);
  if (!summary->curve.IsSolutionUsable()) {
    summary->termination = RevolutionContinuationTermination::kCurveStopped;
    return {};
  }
  const Eigen::VectorXd& end = summary->curve.path.back().w;
  const UnitCostate z = end.head<kUnitCostateSize>();
  IndirectSolution solution =
      ShootingSolver(problem, options).Solve(z, end[kUnitCostateSize], &summary->final_solve);
  solution = SolveTighter(
      problem, options, continuation.tightening, std::move(solution), &summary->final_solve);
  summary->termination = solution.converged ? RevolutionContinuationTermination::kConverged
                                            : RevolutionContinuationTermination::kNotConverged;
  return solution;
}

RotationFill FillByRotation(const ShootingProblem& problem,
                            const ShootingSolver::Options& options,
                            const RevolutionContinuationOptions& continuation,
                            std::vector<Family> known,
                            int first,
                            int last,
                            const std::function<void(const std::string&)>& progress) {
  std::map<int, Family> by_count;
  for (Family& f : known) {
    const int n = f.n_rev;
    by_count.emplace(n, std::move(f));
  }
  std::set<std::pair<int, int>> tried;  // (from, direction)
  RotationFill fill;
  while (true) {
    // The missing count nearest to a known one, and that one (the lower on a tie).
    std::optional<std::pair<int, int>> next;  // (from, direction)
    int best_distance = 0;
    for (int m = first; m <= last; ++m) {
      if (by_count.count(m) != 0) continue;
      for (const auto& [k, family] : by_count) {
        // A start far outside the range would walk there one revolution at a time.
        if (k < first - 1 || k > last + 1) continue;
        const int direction = m > k ? 1 : -1;
        if (tried.count({k, direction}) != 0 || by_count.count(k + direction) != 0) continue;
        const int distance = std::abs(m - k);
        if (!next || distance < best_distance) {
          next = {k, direction};
          best_distance = distance;
        }
      }
    }
    if (!next) break;
    const auto [from, direction] = *next;
    tried.insert(*next);
    const Family& start = by_count.at(from);
    if (progress) {
      progress(Format(
          "rotation from N_rev %d to %d (tf %.8f)", from, from + direction, start.solution.tf));
    }
    Family family;
    family.rotated_from = from;
    family.route = Format("rotation from N_rev %d", from);
    int point = 0;
    family.solution = SolveByRevolutionContinuation(
        problem,
        options,
        continuation,
        start.solution.lambda0,
        start.solution.tf,
        from,
        direction,
        &family.rotation,
        [&](const ArclengthPoint& p) {
          if (progress) {
            progress(
                Format("  rotation %d -> %d: point %d, p = %.5f, tf = %.8f, %d corrector "
                       "iterations%s",
                       from,
                       from + direction,
                       point++,
                       p.w[p.w.size() - 1],
                       p.w[kUnitCostateSize],
                       p.corrector_iterations,
                       p.turning ? ", passed a turning point" : ""));
          }
        });
    if (progress) progress("  " + family.rotation.BriefReport());
    if (!family.solution.converged) {
      family.n_rev = from + direction;
      fill.failed.push_back(std::move(family));
      continue;
    }
    family.n_rev = family.solution.reintegration.n_rev;
    if (family.n_rev != from + direction && progress) {
      progress(Format("  the rotation landed on N_rev %d, not %d", family.n_rev, from + direction));
    }
    if (const auto it = by_count.find(family.n_rev); it != by_count.end()) {
      // Two routes to one count: one family when the tf agree to kSameFamilyTf.
      const double difference = family.solution.tf - it->second.solution.tf;
      if (progress) {
        progress(Format(
            "  N_rev %d was reached by %s too: tf %.8f against %.8f: %s",
            family.n_rev,
            it->second.route.c_str(),
            family.solution.tf,
            it->second.solution.tf,
            std::abs(difference) <= kSameFamilyTf ? "the same family" : "the two routes disagree"));
      }
      continue;
    }
    by_count.emplace(family.n_rev, std::move(family));
  }
  for (auto& [n, family] : by_count) fill.families.push_back(std::move(family));
  return fill;
}

}  // namespace lt3b::shooting
