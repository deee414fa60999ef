#include "validation/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cr3bp/format.h"
#include "indirect/costate_estimate.h"

namespace lt3b::validation {
namespace {

// The rows of one column that the errors are computed from.
struct Row {
  double tf = 0.0;
  std::optional<double> m_p;
  int n_rev = 0;
};

Row RowOf(const approx::ApproxSolution& s) { return {s.tf, s.m_p, s.n_rev}; }
Row RowOf(const shooting::RecordedExtremal& e) {
  return {e.solution.tf, e.solution.m_p, e.solution.reintegration.n_rev};
}
Row RowOf(const cr3bp::PublishedResult& p) { return {p.tf, p.m_p, p.n_rev}; }

Difference Differ(const Row& a, const Row& b, bool same_family) {
  Difference d;
  if (a.m_p && b.m_p) d.m_p_pct = PercentError(*a.m_p, *b.m_p);
  d.tf_pct = PercentError(a.tf, b.tf);
  d.n_rev = a.n_rev - b.n_rev;
  d.same_family = same_family;
  return d;
}

// "N_rev = 5, tf = 1.806500 TU"
std::string Describe(const Row& r) { return Format("N_rev = %d, tf = %.6f TU", r.n_rev, r.tf); }

// A side of a comparison in words: "our indirect extremal (N_rev = 6, tf = 1.724692 TU)"; source
// names where a published figure comes from.
std::string Side(const std::string& name, const Row& r, const std::string& source = "") {
  return name + " (" + (source.empty() ? "" : source + "; ") + Describe(r) + ")";
}

// Notes that a and b are different extremals, or approximate solutions of different N_rev.
std::string DifferentFamilies(const std::string& a,
                              const std::string& b,
                              const Row& ra,
                              const Row& rb) {
  std::string why;
  if (ra.n_rev == rb.n_rev) {
    why = Format(
        " (the same N_rev count, but tf differs by %+.3f %%, more than the %g %% of one "
        "extremal: the two may count revolutions differently)",
        PercentError(ra.tf, rb.tf),
        100.0 * kSameExtremalTfTolerance);
  }
  return a + " and " + b + " belong to different revolution families" + why +
         ": the figures between them measure the distance between two families, not an error";
}

void NoteAltitudes(const std::string& name,
                   const cr3bp::Altitudes& a,
                   const std::optional<double>& required_km,
                   std::vector<std::string>* notes) {
  switch (CheckAltitudes(a, required_km)) {
    case AltitudeStatus::kHeld:
      return;
    case AltitudeStatus::kBelowRequired:
      notes->push_back(
          Format("%s: minimum altitude over the Earth %.1f km, below the case's "
                 "%g km",
                 name.c_str(),
                 a.earth_km,
                 *required_km));
      return;
    case AltitudeStatus::kBelowSurface: {
      const bool earth = a.earth_km < 0.0;
      notes->push_back(
          Format("%s: minimum altitude %.1f km over the %s: the path passes "
                 "through the %s",
                 name.c_str(),
                 earth ? a.earth_km : a.moon_km,
                 earth ? "Earth" : "Moon",
                 earth ? "Earth" : "Moon"));
      return;
    }
  }
}

}  // namespace

std::optional<ThrustAngle> CompareThrust(const cr3bp::Trajectory& a, const cr3bp::Trajectory& b) {
  if (a.size() < 2 || b.size() < 2) return std::nullopt;
  const double ta = a.back().t - a.front().t;
  const double tb = b.back().t - b.front().t;
  if (!(ta > 0.0) || !(tb > 0.0)) return std::nullopt;
  std::vector<double> angles;
  angles.reserve(a.size());
  std::size_t j = 1;
  for (const cr3bp::TrajectorySample& p : a.samples) {
    const double s = (p.t - a.front().t) / ta;
    const double t = b.front().t + s * tb;
    while (j + 1 < b.size() && b.samples[j].t < t) ++j;
    const cr3bp::TrajectorySample& q0 = b.samples[j - 1];
    const cr3bp::TrajectorySample& q1 = b.samples[j];
    const double f = q1.t > q0.t ? std::clamp((t - q0.t) / (q1.t - q0.t), 0.0, 1.0) : 0.0;
    const cr3bp::Vector3 u = ((1.0 - f) * q0.thrust + f * q1.thrust).normalized();
    const double c = std::clamp(u.dot(p.thrust.normalized()), -1.0, 1.0);
    angles.push_back(std::acos(c) * 180.0 / std::numbers::pi);
  }
  const indirect::AngleFit fit = indirect::AngleStatistics(a, angles);
  return ThrustAngle{fit.rms_deg, fit.max_deg, fit.most_deg};
}

double PercentError(double a, double b) { return 100.0 * (a - b) / b; }

bool SameExtremal(double tf_a, double tf_b) {
  return std::abs(tf_a - tf_b) <= kSameExtremalTfTolerance * std::abs(tf_b);
}

std::string_view ToString(AltitudeStatus status) {
  switch (status) {
    case AltitudeStatus::kHeld:
      return "held";
    case AltitudeStatus::kBelowRequired:
      return "below the required altitude";
    case AltitudeStatus::kBelowSurface:
      return "below the surface";
  }
  return "unknown";
}

AltitudeStatus CheckAltitudes(const cr3bp::Altitudes& altitudes,
                              const std::optional<double>& required_km) {
  if (altitudes.earth_km < 0.0 || altitudes.moon_km < 0.0) return AltitudeStatus::kBelowSurface;
  // An extremal that touches the bound sits on it to the touch tolerance, not above it.
  const double touch_km = shooting::ShootingSolver::Options{}.touch_altitude_tolerance_km;
  if (required_km && altitudes.earth_km < *required_km - touch_km) {
    return AltitudeStatus::kBelowRequired;
  }
  return AltitudeStatus::kHeld;
}

Report Compare(const cr3bp::Case& c,
               const std::optional<approx::ApproxSolution>& approx,
               const std::optional<shooting::RecordedExtremal>& indirect) {
  Report report;
  report.case_name = c.name;
  report.tu_s = c.units.tu_s;
  report.required_min_altitude_km = c.approx.min_altitude_km;
  report.approx = approx;
  report.indirect = indirect;
  report.published_approx = c.published_approx;
  report.published_indirect = c.published_indirect;
  Errors& errors = report.errors;
  std::vector<std::string>& notes = report.notes;

  const bool indirect_usable = indirect && indirect->IsConverged();
  if (indirect && !indirect->IsConverged()) {
    notes.push_back("our indirect solve did not converge (" +
                    std::string(shooting::ToString(indirect->record.status)) + ": " +
                    indirect->record.message +
                    "): no approximate-vs-indirect error is claimed, and it is not compared with "
                    "the published indirect solution");
  }

  if (approx && indirect_usable) {
    const Row a = RowOf(*approx);
    const Row b = RowOf(*indirect);
    errors.approx_vs_indirect = Differ(a, b, a.n_rev == b.n_rev);
    if (a.n_rev != b.n_rev) {
      notes.push_back(
          "the shooting moved to another revolution family: " +
          DifferentFamilies(
              Side("the approximate solution", a), Side("our indirect extremal", b), a, b));
    }
  }
  // The published N_rev in our counting: known once our extremal is the published one.
  std::optional<int> published_offset;
  if (indirect_usable && c.published_indirect) {
    const Row a = RowOf(*indirect);
    const Row b = RowOf(*c.published_indirect);
    const bool same = SameExtremal(a.tf, b.tf);
    errors.indirect_vs_published_indirect = Differ(a, b, same);
    if (!same) {
      notes.push_back(
          DifferentFamilies(Side("our indirect extremal", a),
                            Side("the published indirect one", b, c.published_indirect->source),
                            a,
                            b));
    } else {
      published_offset = a.n_rev - b.n_rev;
      notes.push_back(
          Format("our indirect extremal reproduces the published one (%s): tf %.8f TU against %.4f "
                 "(%+.4f %%); the paper gives it N_rev = %d, METHOD.md section 3.3 counts %d",
                 c.published_indirect->source.c_str(),
                 a.tf,
                 b.tf,
                 PercentError(a.tf, b.tf),
                 b.n_rev,
                 a.n_rev));
    }
  }
  if (approx && c.published_approx) {
    const Row a = RowOf(*approx);
    Row b = RowOf(*c.published_approx);
    // The paper's approximate and indirect solutions share one counting: read its approximate
    // N_rev in ours through the reproduced extremal when there is one.
    if (published_offset) b.n_rev += *published_offset;
    errors.approx_vs_published_approx = Differ(a, b, a.n_rev == b.n_rev);
    if (!c.published_indirect) {
      notes.push_back(Format(
          "the paper gives no indirect solution for this case, and its N_rev = %d is its own "
          "count: whether its tf is achievable is for the extremals of each revolution family "
          "(lt3b scan compares it with the extremal of the same count and with the fastest)",
          c.published_approx->n_rev));
    } else if (!published_offset) {
      notes.push_back(Format(
          "the published N_rev = %d is the paper's own count; no extremal of this run reproduces "
          "the published one, so its revolution family in our counting (METHOD.md section 3.3) "
          "is not established here, and the approximate-vs-published figures compare tf only "
          "(lt3b scan finds the family that reproduces it)",
          c.published_approx->n_rev));
    } else if (*published_offset != 0) {
      notes.push_back(
          Format("the published approximate solution's N_rev = %d reads as %d in our "
                 "counting, by the offset of the reproduced indirect extremal",
                 c.published_approx->n_rev,
                 b.n_rev));
    }
    if (a.n_rev != b.n_rev) {
      notes.push_back(
          DifferentFamilies(Side("our approximate solution", a),
                            Side("the published approximate one", b, c.published_approx->source),
                            a,
                            b));
    }
  }
  if (c.published_approx && c.published_indirect) {
    const Row a = RowOf(*c.published_approx);
    const Row b = RowOf(*c.published_indirect);
    errors.published_approx_vs_published_indirect = Differ(a, b, a.n_rev == b.n_rev);
    if (a.n_rev != b.n_rev) {
      notes.push_back(DifferentFamilies(Side("the published approximate solution", a),
                                        Side("the published indirect one", b),
                                        a,
                                        b));
    }
  }
  errors.printed = c.published_errors;

  if (approx) {
    NoteAltitudes("approximate (ours)", approx->min_altitude, c.approx.min_altitude_km, &notes);
  }
  if (indirect) {
    NoteAltitudes("indirect (ours)",
                  indirect->solution.reintegration.min_altitude,
                  c.approx.min_altitude_km,
                  &notes);
  }
  return report;
}

Report VerifyReport(const cr3bp::Case& c,
                    const approx::ApproxSolution& approx,
                    const shooting::IndirectSolution& solution,
                    const shooting::PipelineSummary& summary) {
  if (!summary.has_solution) {
    Report report = Compare(c, approx, std::nullopt);
    report.no_extremal =
        NoExtremal{summary.record.status, summary.record.message, summary.record.wall_s};
    return report;
  }
  Report report = Compare(c, approx, shooting::RecordedExtremal{solution, summary.record});
  if (summary.unconstrained) {
    // The start of the continuation on the bound, solved inside it: no solve of its own counted.
    shooting::SolveRecord start;
    start.status = summary.unconstrained->converged ? shooting::ShootingStatus::kConverged
                                                    : shooting::ShootingStatus::kNotConverged;
    start.message = "the extremal before the continuation on the bound";
    report.unconstrained = shooting::RecordedExtremal{*summary.unconstrained, start};
  }
  if (solution.converged) {
    report.thrust_angle = CompareThrust(approx.trajectory, solution.trajectory);
  }
  if (summary.fixed_point && summary.arrival && solution.tau) {
    const shooting::IndirectSolution& fixed = *summary.fixed_point;
    const cr3bp::Vector6& x = solution.reintegration.arrival;
    const double period = summary.arrival->orbit.period();
    report.notes.push_back(Format(
        "Our indirect extremal arrives anywhere on the target's halo (--arrival halo, the "
        "insertion phase free): tau %.9f TU from the corrected reference crossing (%.3f deg of "
        "its %.9f TU period), arrival state [%.12f, %.12f, %.12f, %.12f, %.12f, %.12f], "
        "|lambda(tf) . dX_h/dtau| %.1e. The fixed-point extremal of the same family: tf %.8f TU, "
        "m_p %.6f, N_rev %d (%s); the free phase is %.1f s (%.3e TU) shorter. The published "
        "values are for the fixed point.",
        *solution.tau,
        360.0 * *solution.tau / period,
        period,
        x[0],
        x[1],
        x[2],
        x[3],
        x[4],
        x[5],
        std::abs(solution.reintegration.transversality),
        fixed.tf,
        fixed.m_p,
        fixed.reintegration.n_rev,
        fixed.converged ? "converged" : "not converged",
        (fixed.tf - solution.tf) * c.units.tu_s,
        fixed.tf - solution.tf));
  }
  return report;
}

}  // namespace lt3b::validation
