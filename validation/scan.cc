#include "validation/scan.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "validation/compare.h"

namespace lt3b::validation {
namespace {

void Say(const std::function<void(const std::string&)>& to, const std::string& line) {
  if (to) to(line);
}

// The approximate tf, marked when that solution misses the terminal state: the shooting starts
// from it all the same, but its tf is not a transfer time.
std::string ApproxCell(const ScanRow& row) {
  return Format("%.6f", row.approx_tf) + (row.approx_feasible ? "" : " (infeasible)");
}

// "..._indirect.json" -> "..._indirect_unconstrained.json", as verify names the pair.
std::string UnconstrainedFile(const std::string& file) {
  const std::string suffix = ".json";
  return file.substr(0, file.size() - suffix.size()) + "_unconstrained.json";
}

// The extremal a row's family is followed by: the one without the bound.
const shooting::IndirectSolution& FamilyMember(const ScanRow& row) {
  return row.unconstrained ? *row.unconstrained : row.solution;
}

bool Feasible(const shooting::IndirectSolution& s, const std::optional<double>& min_altitude_km) {
  return s.converged && validation::CheckAltitudes(s.reintegration.min_altitude, min_altitude_km) ==
                            validation::AltitudeStatus::kHeld;
}

// The converged extremals of the scan, once each.
std::vector<validation::FamilyExtremal> Extremals(const std::vector<ScanFamily>& families) {
  std::vector<validation::FamilyExtremal> extremals;
  const auto add = [&](const shooting::IndirectSolution& s) {
    extremals.push_back({s.reintegration.n_rev, s.tf, s.m_p, s.reintegration.min_altitude});
  };
  // The family's own extremal is what a published extremal is compared with; the bounded one is
  // what a spacecraft can fly, and so a candidate for the fastest feasible.
  for (const ScanFamily& row : families) {
    add(row.family.solution);
    if (row.bound_active && row.bounded.converged) add(row.bounded);
  }
  return validation::DistinctExtremals(std::move(extremals));
}

std::vector<validation::PublishedAssessment> Assess(const cr3bp::Case& c,
                                                    const std::vector<ScanFamily>& families) {
  const std::vector<validation::FamilyExtremal> extremals = Extremals(families);
  std::vector<validation::PublishedAssessment> assessments;
  const std::optional<double>& required = c.approx.min_altitude_km;
  if (c.published_approx) {
    assessments.push_back(validation::AssessPublished(
        validation::PublishedKind::kApproximate, *c.published_approx, extremals, required));
  }
  if (c.published_indirect) {
    assessments.push_back(validation::AssessPublished(
        validation::PublishedKind::kIndirect, *c.published_indirect, extremals, required));
  }
  return assessments;
}

json_io::Json ToJson(const std::optional<validation::FamilyExtremal>& e) {
  if (!e) return nullptr;
  return {{"n_rev", e->n_rev},
          {"tf", e->tf},
          {"m_p", e->m_p},
          {"min_altitude_km", e->min_altitude.earth_km}};
}

std::string Markdown(const cr3bp::Case& c,
                     const std::vector<ScanRow>& rows,
                     const std::vector<ScanFamily>& families,
                     const std::vector<std::string>& unreached,
                     const std::vector<validation::PublishedAssessment>& assessments,
                     const std::string& altitude) {
  std::string md = "# Case " + c.name + ": one minimum-time extremal per revolution count\n\n";
  md +=
      "Made by `lt3b scan`: each row's approximate solution has N_rev fixed (min altitude off), "
      "the shooting starts from it; `N_rev (ext.)` is the extremal's own count (METHOD.md "
      "section 3.3), which may differ; an approximate solution that misses the terminal state "
      "is marked (infeasible). An extremal is feasible when it stays above " +
      altitude + ".\n\n";
  md += "## The approximate guides\n\n";
  md +=
      "| N_rev | approx tf | tf (TU) | m_p | Earth alt. km | N_rev (ext.) | converged | method | "
      "file |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const ScanRow& row : rows) {
    const shooting::IndirectSolution& s = row.solution;
    md +=
        row.shot
            ? Format("| %d | %s | %.8f | %.6f | %.1f | %d | %s | %s | %s |\n",
                     row.n_rev,
                     ApproxCell(row).c_str(),
                     s.tf,
                     s.m_p,
                     s.reintegration.min_altitude.earth_km,
                     s.reintegration.n_rev,
                     s.converged ? "yes" : "no",
                     row.method.c_str(),
                     row.file.c_str())
            : Format("| %d | %s | - | - | - | - | no | | |\n", row.n_rev, ApproxCell(row).c_str());
  }
  md += "\n## The families (converged extremals by their own N_rev)\n\n";
  md +=
      "Each count of the range that no guide reached is reached, where it can be, by rotating "
      "the target about the Earth by a whole turn from the nearest family (pseudo-arclength "
      "continuation, shooting/README.md).\n\n";
  const bool bounded = c.approx.min_altitude_km.has_value();
  if (bounded) {
    md +=
        "The first columns are each family's extremal as it knows itself, without the "
        "bound; the next are the extremal of the same family under the bound (" +
        altitude +
        "), reached by continuation on the bound with touch points (shooting/README.md, "
        "\"The altitude bound\"): its tf, its touches and what the bound costs. \"same\" "
        "means no perigee passes below the bound. The file is the bounded one; a family "
        "with touches has its unconstrained file beside it.\n\n";
    md +=
        "| N_rev | tf (TU) | m_p | Earth alt. km | bounded tf (TU) | touches | cost (s) | "
        "bounded m_p | converged | route | file |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  } else {
    md += "| N_rev | tf (TU) | m_p | Earth alt. km | route | file |\n|---|---|---|---|---|---|\n";
  }
  for (const ScanFamily& row : families) {
    const shooting::IndirectSolution& s = row.family.solution;
    md += Format("| %d | %.8f | %.6f | %.1f | ",
                 row.family.n_rev,
                 s.tf,
                 s.m_p,
                 s.reintegration.min_altitude.earth_km);
    if (bounded && row.bound_active) {
      md += Format("%.8f | %zu | %+.1f | %.6f | %s | ",
                   row.bounded.tf,
                   row.bounded.touches.size(),
                   (row.bounded.tf - s.tf) * c.units.tu_s,
                   row.bounded.m_p,
                   row.bounded.converged ? "yes" : "no");
    } else if (bounded) {
      md += "same | 0 | 0 | same | yes | ";
    }
    md += row.family.route + " | " + row.file + " |\n";
  }
  if (!unreached.empty()) md += "\nNot reached:\n\n";
  for (const std::string& line : unreached) md += "- " + line + "\n";
  for (const validation::PublishedAssessment& a : assessments) {
    md += "\n## The published " + std::string(validation::ToString(a.kind)) + " result (" +
          a.published.source + ")\n\n";
    for (const std::string& statement : a.statements) md += "- " + statement + "\n";
  }
  return md;
}

// "200 km over the Earth", or the surface when the case has no bound.
std::string AltitudeText(const cr3bp::Case& c) {
  return c.approx.min_altitude_km ? Format("%g km over the Earth", *c.approx.min_altitude_km)
                                  : std::string("the Earth's surface");
}

std::string LedgerFile(const std::string& stem, int n) {
  return stem + "_n" + std::to_string(n) + "_row.json";
}

// What decides a row's outcome besides its count: a ledger of other settings is not this run's.
json_io::Json RowSettings(const cr3bp::Case& judged, const ScanOptions& options) {
  const cr3bp::ApproxSettings& a = judged.approx;
  const shooting::ShootSettings& s = options.shoot;
  return {
      {"case", judged.name},
      {"thrust_n", judged.spacecraft.thrust_n},
      {"seed", a.seed},
      {"order", {a.order_delta, a.order_phi}},
      {"order_cap", a.order_cap ? json_io::Json(*a.order_cap) : json_io::Json()},
      {"swarm_size", a.swarm_size},
      {"iterations", a.iterations},
      {"min_altitude_km", a.min_altitude_km ? json_io::Json(*a.min_altitude_km) : json_io::Json()},
      {"optimizer", approx::OptimizerName(options.optimizer)},
      {"shoot",
       {{"max_iterations", s.max_iterations},
        {"dogleg", s.dogleg},
        {"no_continuation", s.no_continuation},
        {"segments", s.segments},
        {"solve_tolerance", s.solve_tolerance},
        {"check_tolerance", s.check_tolerance},
        {"arrival", std::string(cr3bp::ToString(s.arrival))}}}};
}

// The ledger of a row whose files are written: what ShootGuide found, the rest in the files.
json_io::Json RowLedger(const ScanRow& row,
                        const std::vector<std::string>& files,
                        const json_io::Json& settings) {
  return {{"kind", "scan_row"},
          {"settings", settings},
          {"description",
           "One guide of an lt3b scan (validation/scan.h), found with settings: n_rev the "
           "count the approximate "
           "solution was fixed at, approx_feasible and approx_tf its outcome, shot whether the "
           "pipeline produced an extremal, method its route, files the row's files (approx, "
           "indirect when shot, and the indirect without the bound when the bound mattered), "
           "written before this ledger."},
          {"n_rev", row.n_rev},
          {"approx_feasible", row.approx_feasible},
          {"approx_tf", row.approx_tf},
          {"shot", row.shot},
          {"method", row.method},
          {"has_unconstrained", row.unconstrained.has_value()},
          {"files", files}};
}

// The row of count n as an earlier run wrote it (its ledger and files through options.read), or
// none when any of them is missing; its files go to *files as they were read.
std::optional<ScanRow> ResumedRow(const cr3bp::Case& judged,
                                  int n,
                                  const ScanOptions& options,
                                  std::vector<std::pair<std::string, std::string>>* files) {
  if (!options.read || options.file_stem.empty()) return std::nullopt;
  const std::string name = LedgerFile(options.file_stem, n);
  const std::optional<std::string> text = options.read(name);
  if (!text) return std::nullopt;
  const json_io::Json j = json_io::Parse(*text, name);
  const json_io::Reader ledger(j, name);
  if (ledger.Field("settings") != RowSettings(judged, options)) {
    throw InputError(options.out_field + ": the rows beside it were found with other settings (" +
                     name + ": " + ledger.Field("settings").dump() +
                     "); rerun with those, or give another " + options.out_field);
  }
  ScanRow row;
  row.n_rev = ledger.Integer("n_rev");
  if (row.n_rev != n) ledger.Fail("n_rev", Format("must be %d, the file's count", n));
  row.approx_feasible = ledger.Boolean("approx_feasible");
  row.approx_tf = ledger.Number("approx_tf");
  row.shot = ledger.Boolean("shot");
  row.method = ledger.String("method");
  std::vector<std::pair<std::string, std::string>> read;
  for (const json_io::Json& f : ledger.Field("files")) {
    const std::string file = f.get<std::string>();
    const std::optional<std::string> content = options.read(file);
    if (!content) return std::nullopt;
    read.emplace_back(file, *content);
  }
  // [approx, indirect if shot, unconstrained if any], as ShootGuide writes them. Rows written
  // before a row without an extremal had no indirect file name an indirect file all the same.
  if (read.empty()) ledger.Fail("files", "must name the approx file");
  if (row.shot) {
    if (read.size() < 2) ledger.Fail("files", "must name the approx and indirect files");
    row.file = read[1].first;
    row.solution = shooting::IndirectSolutionFromJson(
                       json_io::Parse(read[1].second, read[1].first), judged, read[1].first)
                       .solution;
  }
  if (ledger.Boolean("has_unconstrained")) {
    if (read.size() < 3) ledger.Fail("files", "must name the unconstrained file");
    row.unconstrained = shooting::IndirectSolutionFromJson(
                            json_io::Parse(read[2].second, read[2].first), judged, read[2].first)
                            .solution;
  }
  Say(options.report, Format("read back from %s: %s", name.c_str(), row.method.c_str()));
  files->insert(files->end(), read.begin(), read.end());
  return row;
}

// The guide of one count and the extremal shot from it.
ScanRow ShootGuide(const cr3bp::Case& judged,
                   const cr3bp::Case& seeding,
                   int n,
                   const ScanOptions& options,
                   std::vector<std::pair<std::string, std::string>>* files) {
  ScanRow row;
  row.n_rev = n;
  approx::ApproxSettings settings;
  settings.nrev = n;
  settings.threads = options.threads;
  settings.optimizer = options.optimizer;
  // The guide arrives at the fixed point; the phase is freed on the extremals (scan.h).
  approx::ApproxSolver::Options approx = settings.ToOptions(seeding);
  approx.dpso.interrupt = options.interrupt;
  approx::ApproxSolver::Summary summary;
  const approx::ApproxSolution guide =
      approx::ApproxSolver(seeding, approx).Solve(&summary, options.progress);
  row.approx_feasible = summary.IsSolutionUsable();
  row.approx_tf = guide.tf;
  Say(options.report,
      summary.FullReport() +
          Format("\nguide N_rev %d: tf %.6f TU, m_p %.6f, max terminal error %.3e, minimum "
                 "altitude Earth %.1f km",
                 n,
                 guide.tf,
                 guide.m_p,
                 guide.MaxTerminalError(),
                 guide.min_altitude.earth_km));

  shooting::PipelineOptions pipeline = options.shoot.ToPipelineOptions();
  pipeline.keep_family = true;  // each row is the family of its own count when it can be found
  pipeline.progress = options.report;
  pipeline.interrupt = options.interrupt;
  shooting::PipelineSummary shot;
  row.solution = shooting::ShootFromThrustHistory(
      shooting::ShootingProblem::FromCase(judged), guide.trajectory, guide.n_rev, pipeline, &shot);
  row.shot = shot.has_solution;
  row.unconstrained = shot.unconstrained;
  row.method = shot.record.method;
  if (row.shot) {
    const shooting::IndirectSolution& s = row.solution;
    Say(options.report,
        Format("%s: tf %.8f TU, m_p %.6f, N_rev %d, pos_err %.3e LU, vel_err %.3e VU, minimum "
               "altitude Earth %.1f km",
               s.converged ? "converged" : "not converged",
               s.tf,
               s.m_p,
               s.reintegration.n_rev,
               s.reintegration.pos_err,
               s.reintegration.vel_err,
               s.reintegration.min_altitude.earth_km));
  }
  if (!options.file_stem.empty()) {
    const std::string tag = "_n" + std::to_string(n);
    const std::string approx_file = options.file_stem + tag + "_approx.json";
    shot.record.source = approx_file;
    files->emplace_back(approx_file,
                        json_io::Dump(approx::ToJson(guide, seeding, approx.polish_propagation)));
    // A row whose pipeline produced no extremal (the estimate failed, or no solve got anywhere)
    // has no indirect file: its tf and lambda0 would be zeros that a checker cannot integrate.
    // The row's ledger and scan.json say shot false and name no file.
    if (!row.shot) return row;
    row.file = options.file_stem + tag + "_indirect.json";
    files->emplace_back(row.file,
                        json_io::Dump(shooting::ToJson(row.solution, shot.record, judged)));
    if (row.unconstrained) {
      files->emplace_back(
          UnconstrainedFile(row.file),
          json_io::Dump(shooting::UnconstrainedToJson(*row.unconstrained, shot.record, judged)));
    }
  }
  return row;
}

std::string GuidesText(const std::vector<ScanRow>& rows) {
  std::string text;
  text += Format("\n%6s %21s %12s %9s %12s %12s %10s %9s\n",
                 "N_rev",
                 "approx tf",
                 "tf (TU)",
                 "m_p",
                 "Earth alt km",
                 "N_rev (ext.)",
                 "converged",
                 "");
  for (const ScanRow& row : rows) {
    const shooting::IndirectSolution& s = row.solution;
    if (!row.shot) {
      text += Format("%6d %21s %12s %9s %12s %12s %10s\n",
                     row.n_rev,
                     ApproxCell(row).c_str(),
                     "-",
                     "-",
                     "-",
                     "-",
                     "no");
      continue;
    }
    text += Format("%6d %21s %12.8f %9.6f %12.1f %12d %10s %9s\n",
                   row.n_rev,
                   ApproxCell(row).c_str(),
                   s.tf,
                   s.m_p,
                   s.reintegration.min_altitude.earth_km,
                   s.reintegration.n_rev,
                   s.converged ? "yes" : "no",
                   row.method.c_str());
  }
  return text;
}

std::string FamiliesText(const std::vector<ScanFamily>& families,
                         std::optional<int> fastest,
                         bool bounded,
                         double tu_s) {
  std::string text =
      Format("\n%6s %12s %9s %12s %10s", "N_rev", "tf (TU)", "m_p", "Earth alt km", "converged");
  if (bounded) text += Format(" %12s %7s %10s %9s", "bounded tf", "touches", "cost (s)", "conv.");
  text += Format("  %s\n", "route");
  for (const ScanFamily& row : families) {
    const shooting::IndirectSolution& s = row.family.solution;
    text += Format("%6d %12.8f %9.6f %12.1f %10s",
                   row.family.n_rev,
                   s.tf,
                   s.m_p,
                   s.reintegration.min_altitude.earth_km,
                   s.converged ? "yes" : "no");
    if (bounded) {
      if (row.bound_active) {
        text += Format(" %12.8f %7zu %10.1f %9s",
                       row.bounded.tf,
                       row.bounded.touches.size(),
                       (row.bounded.tf - s.tf) * tu_s,
                       row.bounded.converged ? "yes" : "no");
      } else {
        text += Format(" %12s %7s %10s %9s", "(same)", "0", "0", "yes");
      }
    }
    text += Format("  %s%s\n",
                   row.family.route.c_str(),
                   fastest && *fastest == row.family.n_rev ? "  <- fastest feasible" : "");
  }
  return text;
}

// The free-phase extremals beside the fixed-point ones they were freed from, as a Markdown table
// (the terminal prints it as it is); empty when the phase was not freed.
std::string FreePhaseTable(const ScanResult& scan, double tu_s) {
  if (!scan.arrival) return "";
  const double period = scan.arrival->orbit.period();
  std::string md = Format(
      "\n## Arrival anywhere on the halo (the insertion phase free)\n\nThe halo: the case's "
      "target corrected onto it (period %.9f TU); tau in TU from its reference crossing, the "
      "phase in degrees (360 tau / period); T = lambda(tf) . dX_h/dtau (multiplier 1) at the "
      "re-integration. Each family is freed from its extremal under the case's bound.\n\n"
      "| N_rev | fixed-point tf (TU) | free-phase tf (TU) | saved (s) | tau (TU) | phase (deg) "
      "| abs(T) | Earth alt. km | converged | file |\n|---|---|---|---|---|---|---|---|---|---|\n",
      period);
  for (const ScanFamily& row : scan.families) {
    if (!row.free_phase) continue;
    const shooting::IndirectSolution& h = *row.free_phase;
    const double tau = h.tau.value_or(std::nan(""));
    md += Format("| %d | %.8f | %.8f | %.1f | %.9f | %.3f | %.1e | %.1f | %s | %s |\n",
                 row.family.n_rev,
                 row.bounded.tf,
                 h.tf,
                 (row.bounded.tf - h.tf) * tu_s,
                 tau,
                 360.0 * tau / period,
                 std::abs(h.reintegration.transversality),
                 h.reintegration.min_altitude.earth_km,
                 h.converged ? "yes" : "no",
                 row.free_phase_file.c_str());
  }
  const auto fastest = std::find_if(scan.families.begin(), scan.families.end(), [&](const auto& f) {
    return scan.fastest_free_phase_n_rev == f.family.n_rev;
  });
  md += fastest == scan.families.end()
            ? std::string("\nNo converged free-phase extremal holds the altitude.\n")
            : Format(
                  "\nFastest converged free-phase extremal that holds the altitude: N_rev %d, "
                  "tf %.8f TU.\n",
                  fastest->family.n_rev,
                  fastest->free_phase->tf);
  return md;
}

}  // namespace

const shooting::IndirectSolution* ScanResult::FastestFeasible() const {
  if (!fastest_feasible_n_rev) return nullptr;
  for (const ScanFamily& f : families) {
    // With touches the family's own extremal passes below the bound: the bounded one holds it.
    if (f.family.n_rev == *fastest_feasible_n_rev) {
      return f.bound_active ? &f.bounded : &f.family.solution;
    }
  }
  return nullptr;
}

ScanResult Scan(const cr3bp::Case& judged, const ScanOptions& options) {
  if (options.first_n_rev < 0 || options.last_n_rev < options.first_n_rev ||
      options.last_n_rev > json_io::kMaxNrev) {
    throw InputError(Format("nrev: the range must be A..B with 0 <= A <= B <= %d, got %d..%d",
                            json_io::kMaxNrev,
                            options.first_n_rev,
                            options.last_n_rev));
  }
  const int swarm_size = approx::ApproxSolver::Options::FromCase(judged).dpso.swarm_size;
  if (swarm_size < approx::MinimumPopulation(options.optimizer)) {
    throw InputError("optimizer: " + approx::OptimizerName(options.optimizer) +
                     " needs a population of at least " +
                     std::to_string(approx::MinimumPopulation(options.optimizer)) +
                     ", but the case's swarm_size is " + std::to_string(swarm_size));
  }
  // The extremals know no altitude constraint, so neither may their seeds: a seed held above
  // the constraint would belong to no family.
  cr3bp::Case seeding = judged;
  seeding.approx.min_altitude_km.reset();
  const int first = options.first_n_rev, last = options.last_n_rev;

  ScanResult scan;
  // Latched: once the caller has said stop, every later stage sees it without asking again.
  const std::function<bool()> interrupted = [&] {
    if (!scan.interrupted && options.interrupt) scan.interrupted = options.interrupt();
    return scan.interrupted;
  };
  ScanOptions stages = options;
  if (options.interrupt) stages.interrupt = interrupted;
  for (int n = first; n <= last && !interrupted(); ++n) {
    Say(options.report, Format("\n== N_rev %d ==", n));
    if (std::optional<ScanRow> resumed = ResumedRow(judged, n, stages, &scan.files)) {
      scan.rows.push_back(std::move(*resumed));
      continue;
    }
    const std::size_t first_file = scan.files.size();
    scan.rows.push_back(ShootGuide(judged, seeding, n, stages, &scan.files));
    if (options.write && !options.file_stem.empty() && !interrupted()) {
      std::vector<std::string> names;
      for (std::size_t k = first_file; k < scan.files.size(); ++k) {
        options.write(scan.files[k].first, scan.files[k].second);
        names.push_back(scan.files[k].first);
      }
      options.write(
          LedgerFile(options.file_stem, n),
          json_io::Dump(RowLedger(scan.rows.back(), names, RowSettings(judged, options))));
    }
  }

  // The families the guides reached, by their own count; of two rows on one count the first.
  std::vector<shooting::Family> known;
  std::vector<const ScanRow*> guide_rows;  // the row of each of known
  for (const ScanRow& row : scan.rows) {
    const shooting::IndirectSolution& member = FamilyMember(row);
    if (!member.converged) continue;
    const int n = member.reintegration.n_rev;
    const auto same = std::find_if(
        known.begin(), known.end(), [&](const shooting::Family& f) { return f.n_rev == n; });
    if (same != known.end()) {
      const double difference = member.tf - same->solution.tf;
      Say(options.report,
          Format("N_rev %d row reached N_rev %d again: tf %.8f against %.8f (%s): %s",
                 row.n_rev,
                 n,
                 member.tf,
                 same->solution.tf,
                 same->route.c_str(),
                 std::abs(difference) <= shooting::kSameFamilyTf ? "the same family"
                                                                 : "the two routes disagree"));
      continue;
    }
    shooting::Family family;
    family.n_rev = n;
    family.solution = member;
    family.route = Format("guide %s (N_rev %d row)", row.method.c_str(), row.n_rev);
    known.push_back(std::move(family));
    guide_rows.push_back(&row);
  }
  const shooting::ShootingProblem problem = shooting::ShootingProblem::FromCase(judged);
  shooting::PipelineOptions pipeline = options.shoot.ToPipelineOptions();
  pipeline.progress = options.progress;
  pipeline.interrupt = stages.interrupt;
  shooting::RevolutionContinuationOptions rotation;
  rotation.arclength.interrupt = stages.interrupt;
  shooting::RotationFill filled;
  if (!options.rotation || interrupted()) {
    filled.families = known;
  } else {
    filled = shooting::FillByRotation(
        problem, pipeline.solver, rotation, known, first, last, options.progress);
  }
  // The counts of the range that no route reached, and why.
  for (int n = first; n <= last; ++n) {
    const bool found = std::any_of(filled.families.begin(),
                                   filled.families.end(),
                                   [&](const shooting::Family& f) { return f.n_rev == n; });
    if (found) continue;
    std::string why = "no guide reached it";
    for (const shooting::Family& f : filled.failed) {
      if (f.n_rev == n) why += "; " + f.route + ": " + f.rotation.BriefReport();
    }
    scan.unreached.push_back(Format("N_rev %d: ", n) + why);
  }
  scan.rotations_failed = std::move(filled.failed);
  for (shooting::Family& family : filled.families) {
    ScanFamily row;
    if (family.rotated_from < 0) {
      for (std::size_t k = 0; k < known.size(); ++k) {
        if (known[k].n_rev != family.n_rev) continue;
        row.file = guide_rows[k]->file;
        row.bounded = guide_rows[k]->solution;
        row.bound_active = guide_rows[k]->unconstrained.has_value();
      }
    } else {
      // The rotation follows the family without the bound; the bound is then the pipeline's
      // last stage, as for a guide.
      shooting::SolveRecord record = shooting::RotationRecord(family.rotation);
      record.source = "rotation";
      const shooting::SolveRecord unbounded_record = record;
      std::optional<shooting::IndirectSolution> unconstrained;
      shooting::AltitudeContinuationSummary altitude;
      if (problem.min_altitude_km) {
        Say(options.progress, Format("N_rev %d: the altitude bound", family.n_rev));
      }
      row.bounded = shooting::RespectAltitudeBound(
          problem, pipeline, family.solution, &unconstrained, &altitude, &record);
      row.bound_active = unconstrained.has_value();
      if (!options.file_stem.empty()) {
        row.file = options.file_stem + Format("_n%d_rotation_indirect.json", family.n_rev);
        scan.files.emplace_back(row.file,
                                json_io::Dump(shooting::ToJson(row.bounded, record, judged)));
        if (row.bound_active) {
          scan.files.emplace_back(UnconstrainedFile(row.file),
                                  json_io::Dump(shooting::UnconstrainedToJson(
                                      family.solution, unbounded_record, judged)));
        }
      }
    }
    if (row.bound_active) row.unconstrained_file = UnconstrainedFile(row.file);
    row.family = std::move(family);
    scan.families.push_back(std::move(row));
  }

  if (options.shoot.arrival == cr3bp::Arrival::kHalo) {
    const shooting::ShootingProblem free = options.shoot.WithArrival(judged);
    scan.arrival = free.arrival;
    for (ScanFamily& row : scan.families) {
      if (!row.bounded.converged || interrupted()) continue;
      Say(options.report, Format("N_rev %d: the free arrival phase", row.family.n_rev));
      shooting::PipelineSummary summary;
      summary.record.method = row.family.route;
      summary.record.source = row.file;
      row.free_phase = shooting::FreeTheArrivalPhase(free, pipeline, row.bounded, &summary);
      if (!options.file_stem.empty()) {
        row.free_phase_file =
            options.file_stem + Format("_n%d_halo_indirect.json", row.family.n_rev);
        scan.files.emplace_back(
            row.free_phase_file,
            json_io::Dump(shooting::ToJson(
                *row.free_phase, summary.record, judged, &*scan.arrival, &*summary.fixed_point)));
      }
    }
  }

  // The fastest family that holds the altitude, bounded or not.
  double fastest_tf = 0.0;
  for (const ScanFamily& row : scan.families) {
    for (const shooting::IndirectSolution* s : {&row.family.solution, &row.bounded}) {
      if (Feasible(*s, judged.approx.min_altitude_km) &&
          (!scan.fastest_feasible_n_rev || s->tf < fastest_tf)) {
        scan.fastest_feasible_n_rev = row.family.n_rev;
        fastest_tf = s->tf;
      }
    }
  }
  double fastest_free_tf = 0.0;
  for (const ScanFamily& row : scan.families) {
    if (row.free_phase && Feasible(*row.free_phase, judged.approx.min_altitude_km) &&
        (!scan.fastest_free_phase_n_rev || row.free_phase->tf < fastest_free_tf)) {
      scan.fastest_free_phase_n_rev = row.family.n_rev;
      fastest_free_tf = row.free_phase->tf;
    }
  }
  scan.assessments = Assess(judged, scan.families);
  return scan;
}

nlohmann::json ToJson(const cr3bp::Case& c, const ScanResult& scan) {
  json_io::Json j;
  j["case"] = c.name;
  j["min_altitude_km"] =
      c.approx.min_altitude_km ? json_io::Json(*c.approx.min_altitude_km) : json_io::Json(nullptr);
  j["rows"] = json_io::Json::array();
  for (const ScanRow& row : scan.rows) {
    const shooting::IndirectSolution& s = row.solution;
    // A row that was not shot has no extremal: its figures are null, not an empty solution's 0s.
    const auto figure = [&](auto value) {
      return row.shot ? json_io::Json(value) : json_io::Json();
    };
    j["rows"].push_back({{"n_rev", row.n_rev},
                         {"extremal_n_rev", figure(s.reintegration.n_rev)},
                         {"approx_tf", row.approx_tf},
                         {"approx_feasible", row.approx_feasible},
                         {"tf", figure(s.tf)},
                         {"m_p", figure(s.m_p)},
                         {"min_altitude_km", figure(s.reintegration.min_altitude.earth_km)},
                         {"min_altitude_moon_km", figure(s.reintegration.min_altitude.moon_km)},
                         {"converged", s.converged},
                         {"method", row.method},
                         {"file", row.file}});
  }
  j["families"] = json_io::Json::array();
  for (const ScanFamily& row : scan.families) {
    const shooting::IndirectSolution& s = row.family.solution;
    j["families"].push_back({{"n_rev", row.family.n_rev},
                             {"route", row.family.route},
                             {"tf", s.tf},
                             {"m_p", s.m_p},
                             {"min_altitude_km", s.reintegration.min_altitude.earth_km},
                             {"min_altitude_moon_km", s.reintegration.min_altitude.moon_km},
                             {"converged", s.converged},
                             {"file", row.file}});
    json_io::Json& f = j["families"].back();
    f["bounded"] = nullptr;
    if (row.bound_active) {
      const shooting::IndirectSolution& b = row.bounded;
      f["bounded"] = {{"tf", b.tf},
                      {"m_p", b.m_p},
                      {"min_altitude_km", b.reintegration.min_altitude.earth_km},
                      {"touches", b.touches.size()},
                      {"cost_s", (b.tf - s.tf) * c.units.tu_s},
                      {"converged", b.converged},
                      {"unconstrained_file", row.unconstrained_file}};
    }
    if (row.free_phase) {
      const shooting::IndirectSolution& h = *row.free_phase;
      f["free_phase"] = {{"tf", h.tf},
                         {"m_p", h.m_p},
                         {"tau", h.tau ? json_io::Json(*h.tau) : json_io::Json(nullptr)},
                         {"transversality", h.reintegration.transversality},
                         {"min_altitude_km", h.reintegration.min_altitude.earth_km},
                         {"converged", h.converged},
                         {"file", row.free_phase_file}};
    }
  }
  // Where each rotation that did not converge stopped: the curve's termination, its last
  // point (p, tf, the cost multiplier lambda0 of the unit costate) and its turning points.
  j["rotations_failed"] = json_io::Json::array();
  for (const shooting::Family& f : scan.rotations_failed) {
    const shooting::ArclengthSummary& curve = f.rotation.curve;
    json_io::Json entry = {{"n_rev", f.n_rev},
                           {"from_n_rev", f.rotation.from_n_rev},
                           {"direction", f.rotation.direction},
                           {"termination", shooting::ToString(curve.termination)},
                           {"message", curve.message},
                           {"points", curve.path.size()},
                           {"turning_points", curve.turning_points}};
    if (!curve.path.empty()) {
      const Eigen::VectorXd& w = curve.path.back().w;
      entry["last_p"] = w[w.size() - 1];
      entry["last_tf"] = w[shooting::kUnitCostateSize];
      entry["last_lambda0_unit"] = w[0];
    }
    if (curve.IsSolutionUsable()) entry["final_solve"] = f.rotation.final_solve.BriefReport();
    j["rotations_failed"].push_back(std::move(entry));
  }
  j["unreached"] = scan.unreached;
  if (scan.arrival) {
    j["fastest_free_phase_n_rev"] = scan.fastest_free_phase_n_rev
                                        ? json_io::Json(*scan.fastest_free_phase_n_rev)
                                        : json_io::Json(nullptr);
  }
  j["fastest_feasible_n_rev"] = scan.fastest_feasible_n_rev
                                    ? json_io::Json(*scan.fastest_feasible_n_rev)
                                    : json_io::Json(nullptr);
  j["published"] = json_io::Json::array();
  for (const validation::PublishedAssessment& a : scan.assessments) {
    j["published"].push_back({{"kind", validation::ToString(a.kind)},
                              {"source", a.published.source},
                              {"tf", a.published.tf},
                              {"n_rev", a.published.n_rev},
                              {"reproduced", ToJson(a.reproduced)},
                              {"same_count", ToJson(a.same_count)},
                              {"fastest", ToJson(a.fastest)},
                              {"fastest_any", ToJson(a.fastest_any)},
                              {"statements", a.statements}});
  }
  return j;
}

std::string ToMarkdown(const cr3bp::Case& c, const ScanResult& scan) {
  return Markdown(c, scan.rows, scan.families, scan.unreached, scan.assessments, AltitudeText(c)) +
         FreePhaseTable(scan, c.units.tu_s);
}

std::string ToText(const cr3bp::Case& c, const ScanResult& scan) {
  std::string text = GuidesText(scan.rows);
  text += FamiliesText(scan.families,
                       scan.fastest_feasible_n_rev,
                       c.approx.min_altitude_km.has_value(),
                       c.units.tu_s);
  for (const std::string& line : scan.unreached) text += "not reached: " + line + "\n";
  const std::string altitude = AltitudeText(c);
  if (const shooting::IndirectSolution* fastest = scan.FastestFeasible()) {
    text += Format("fastest converged extremal that stays above %s: N_rev %d, tf %.8f TU%s\n",
                   altitude.c_str(),
                   *scan.fastest_feasible_n_rev,
                   fastest->tf,
                   fastest->touches.empty()
                       ? ""
                       : Format(" (%zu touches of the bound)", fastest->touches.size()).c_str());
  } else {
    text += "no converged extremal stays above " + altitude + "\n";
  }
  for (const PublishedAssessment& a : scan.assessments) {
    text += "\nthe published " + std::string(ToString(a.kind)) + " result (" + a.published.source +
            "):\n";
    for (const std::string& statement : a.statements) text += "- " + statement + "\n";
  }
  text += FreePhaseTable(scan, c.units.tu_s);
  return text;
}

}  // namespace lt3b::validation
