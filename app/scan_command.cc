// lt3b scan: one minimum-time extremal per revolution count (METHOD.md §5: the families), each
// seeded by the approximate solver with N_rev fixed, and the fastest that clears the case's
// minimum altitude.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/revolution_continuation.h"
#include "shooting/solution_io.h"
#include "validation/compare.h"
#include "validation/families.h"

namespace lt3b::app {
namespace {

struct Row {
  int n_rev = 0;  // the family asked for
  bool approx_feasible = false;
  double approx_tf = 0.0;
  bool shot = false;  // the pipeline produced an extremal (converged or not)
  shooting::IndirectSolution solution;  // under the case's bound when it has one
  // The family's extremal that knows no bound, when the bound made a difference.
  std::optional<shooting::IndirectSolution> unconstrained;
  std::string method;  // how the pipeline reached it: "direct" or "target continuation"
  std::string file;
};

// A family of the range: family.solution is its extremal as the family knows it (no bound: the
// rotations follow those), bounded the one under the case's bound, the same one when no perigee
// passes below the bound or the case has none. file holds bounded.
struct FamilyRow {
  shooting::Family family;
  shooting::IndirectSolution bounded;
  bool bound_active = false;  // bounded has touches and differs from family.solution
  std::string file;
  std::string unconstrained_file;  // family.solution's, when bound_active
};

// "..._indirect.json" -> "..._indirect_unconstrained.json", as verify names the pair.
std::string UnconstrainedFile(const std::string& file) {
  const std::string suffix = ".json";
  return file.substr(0, file.size() - suffix.size()) + "_unconstrained.json";
}

// The extremal a row's family is followed by: the one without the bound.
const shooting::IndirectSolution& FamilyMember(const Row& row) {
  return row.unconstrained ? *row.unconstrained : row.solution;
}

bool Feasible(const shooting::IndirectSolution& s, const std::optional<double>& min_altitude_km) {
  return s.converged && validation::CheckAltitudes(s.reintegration.min_altitude,
                                                   min_altitude_km) ==
                            validation::AltitudeStatus::kHeld;
}

// The approximate tf, marked when that solution misses the terminal state: the shooting starts
// from it all the same, but its tf is not a transfer time.
std::string ApproxCell(const Row& row) {
  return Format("%.6f", row.approx_tf) + (row.approx_feasible ? "" : " (infeasible)");
}

void PrintGuides(const std::vector<Row>& rows) {
  std::printf("\n%6s %21s %12s %9s %12s %12s %10s %9s\n",
              "N_rev",
              "approx tf",
              "tf (TU)",
              "m_p",
              "Earth alt km",
              "N_rev (ext.)",
              "converged",
              "");
  for (const Row& row : rows) {
    const shooting::IndirectSolution& s = row.solution;
    if (!row.shot) {
      std::printf("%6d %21s %12s %9s %12s %12s %10s\n",
                  row.n_rev,
                  ApproxCell(row).c_str(),
                  "-",
                  "-",
                  "-",
                  "-",
                  "no");
      continue;
    }
    std::printf("%6d %21s %12.8f %9.6f %12.1f %12d %10s %9s\n",
                row.n_rev,
                ApproxCell(row).c_str(),
                s.tf,
                s.m_p,
                s.reintegration.min_altitude.earth_km,
                s.reintegration.n_rev,
                s.converged ? "yes" : "no",
                row.method.c_str());
  }
}

void PrintFamilies(const std::vector<FamilyRow>& families,
                   std::optional<int> fastest,
                   bool bounded,
                   double tu_s) {
  std::printf("\n%6s %12s %9s %12s %10s", "N_rev", "tf (TU)", "m_p", "Earth alt km", "converged");
  if (bounded) std::printf(" %12s %7s %10s %9s", "bounded tf", "touches", "cost (s)", "conv.");
  std::printf("  %s\n", "route");
  for (const FamilyRow& row : families) {
    const shooting::IndirectSolution& s = row.family.solution;
    std::printf("%6d %12.8f %9.6f %12.1f %10s",
                row.family.n_rev,
                s.tf,
                s.m_p,
                s.reintegration.min_altitude.earth_km,
                s.converged ? "yes" : "no");
    if (bounded) {
      if (row.bound_active) {
        std::printf(" %12.8f %7zu %10.1f %9s",
                    row.bounded.tf,
                    row.bounded.touches.size(),
                    (row.bounded.tf - s.tf) * tu_s,
                    row.bounded.converged ? "yes" : "no");
      } else {
        std::printf(" %12s %7s %10s %9s", "(same)", "0", "0", "yes");
      }
    }
    std::printf("  %s%s\n",
                row.family.route.c_str(),
                fastest && *fastest == row.family.n_rev ? "  <- fastest feasible" : "");
  }
}

// The converged extremals of the scan, once each.
std::vector<validation::FamilyExtremal> Extremals(const std::vector<FamilyRow>& families) {
  std::vector<validation::FamilyExtremal> extremals;
  const auto add = [&](const shooting::IndirectSolution& s) {
    extremals.push_back({s.reintegration.n_rev, s.tf, s.m_p, s.reintegration.min_altitude});
  };
  // The family's own extremal is what a published extremal is compared with; the bounded one is
  // what a spacecraft can fly, and so a candidate for the fastest feasible.
  for (const FamilyRow& row : families) {
    add(row.family.solution);
    if (row.bound_active && row.bounded.converged) add(row.bounded);
  }
  return validation::DistinctExtremals(std::move(extremals));
}

std::vector<validation::PublishedAssessment> Assess(const cr3bp::Case& c,
                                                    const std::vector<FamilyRow>& families) {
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
                     const std::vector<Row>& rows,
                     const std::vector<FamilyRow>& families,
                     const std::vector<std::string>& unreached,
                     const std::vector<validation::PublishedAssessment>& assessments,
                     const std::string& altitude) {
  std::string md = "# Case " + c.name + ": one minimum-time extremal per revolution count\n\n";
  md += "Made by `lt3b scan`: each row's approximate solution has N_rev fixed (min altitude off), "
        "the shooting starts from it; `N_rev (ext.)` is the extremal's own count (METHOD.md "
        "section 3.3), which may differ; an approximate solution that misses the terminal state "
        "is marked (infeasible). An extremal is feasible when it stays above " + altitude + ".\n\n";
  md += "## The approximate guides\n\n";
  md += "| N_rev | approx tf | tf (TU) | m_p | Earth alt. km | N_rev (ext.) | converged | method | "
        "file |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& row : rows) {
    const shooting::IndirectSolution& s = row.solution;
    md += row.shot ? Format("| %d | %s | %.8f | %.6f | %.1f | %d | %s | %s | %s |\n",
                            row.n_rev,
                            ApproxCell(row).c_str(),
                            s.tf,
                            s.m_p,
                            s.reintegration.min_altitude.earth_km,
                            s.reintegration.n_rev,
                            s.converged ? "yes" : "no",
                            row.method.c_str(),
                            row.file.c_str())
                   : Format("| %d | %s | - | - | - | - | no | | |\n",
                            row.n_rev,
                            ApproxCell(row).c_str());
  }
  md += "\n## The families (converged extremals by their own N_rev)\n\n";
  md += "Each count of the range that no guide reached is reached, where it can be, by rotating "
        "the target about the Earth by a whole turn from the nearest family (pseudo-arclength "
        "continuation, shooting/README.md).\n\n";
  const bool bounded = c.approx.min_altitude_km.has_value();
  if (bounded) {
    md += "The first columns are each family's extremal as it knows itself, without the "
          "bound; the next are the extremal of the same family under the bound (" + altitude +
          "), reached by continuation on the bound with touch points (shooting/README.md, "
          "\"The altitude bound\"): its tf, its touches and what the bound costs. \"same\" "
          "means no perigee passes below the bound. The file is the bounded one; a family "
          "with touches has its unconstrained file beside it.\n\n";
    md += "| N_rev | tf (TU) | m_p | Earth alt. km | bounded tf (TU) | touches | cost (s) | "
          "bounded m_p | converged | route | file |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  } else {
    md += "| N_rev | tf (TU) | m_p | Earth alt. km | route | file |\n|---|---|---|---|---|---|\n";
  }
  for (const FamilyRow& row : families) {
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

}  // namespace

Action AddScanCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    ShootOptions shoot;
    std::string nrev_range, out;
    std::optional<double> max_wall_s;
    bool no_rotation = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "scan", "one extremal per revolution count, each seeded by approx with N_rev fixed");
  // The shared --case, --seed, --order and --min-altitude-km (the altitude the extremals are
  // judged against), with their checks; --nrev is a range here.
  AddCaseOptions(cmd, &flags->case_options, /*with_nrev=*/false);
  cmd->add_option("--nrev", flags->nrev_range, "revolution counts A..B (or one count)")
      ->required();
  cmd->add_option("--out",
                  flags->out,
                  "write the scan JSON here and each family's approx and indirect files beside it");
  AddSwarmOptions(cmd, &flags->approx);
  cmd->add_flag("--quiet", flags->approx.quiet, "no swarm progress on stderr");
  AddShootOptions(cmd, &flags->shoot);
  cmd->add_flag("--no-rotation",
                flags->no_rotation,
                "do not reach the counts the guides missed by rotation from their neighbours");
  AddWallBudgetOption(cmd, &flags->max_wall_s);

  return [flags]() {
    WallBudget budget(flags->max_wall_s);
    const auto [first, last] = ParseNrevRange(flags->nrev_range);
    const cr3bp::Case judged = ResolveCase(flags->case_options);
    // The extremals know no altitude constraint, so neither may their seeds: a seed held above
    // the constraint would belong to no family.
    cr3bp::Case seeding = judged;
    seeding.approx.min_altitude_km.reset();

    std::filesystem::path stem;
    if (!flags->out.empty()) {
      const std::filesystem::path out(flags->out);
      // The markdown report goes beside it under the same stem.
      if (out.extension() != ".json") {
        throw InputError("--out must name a .json file, got '" + flags->out + "'");
      }
      stem = out.parent_path() / out.stem();
    }
    std::vector<Row> rows;
    std::vector<std::pair<std::string, std::string>> files;  // written together at the end
    for (int n = first; n <= last; ++n) {
      std::printf("\n== N_rev %d ==\n", n);
      Row row;
      row.n_rev = n;
      const ApproxRun run = RunApprox(seeding, n, flags->approx);
      row.approx_feasible = run.summary.feasible;
      row.approx_tf = run.solution.tf;
      const std::string tag = "_n" + std::to_string(n);
      const std::string approx_file = stem.empty() ? "" : stem.string() + tag + "_approx.json";
      ShootOptions shoot = flags->shoot;
      shoot.keep_family = true;  // each row is the family of its own count when it can be found
      const ShotExtremal shot = Shoot(judged, run.solution, shoot, approx_file);
      row.shot = shot.summary.has_solution;
      row.solution = shot.solution;
      row.unconstrained = shot.summary.unconstrained;
      row.method = shot.summary.record.method;
      if (!stem.empty()) {
        row.file = stem.filename().string() + tag + "_indirect.json";
        files.emplace_back(approx_file, json_io::Dump(run.json));
        files.emplace_back((stem.parent_path() / row.file).string(), json_io::Dump(shot.json));
        if (row.unconstrained) {
          files.emplace_back(
              (stem.parent_path() / UnconstrainedFile(row.file)).string(),
              json_io::Dump(shooting::UnconstrainedToJson(
                  *row.unconstrained, shot.summary.record, judged)));
        }
      }
      rows.push_back(std::move(row));
    }

    // The families the guides reached, by their own count; of two rows on one count the first.
    std::vector<shooting::Family> known;
    std::vector<const Row*> guide_rows;  // the row of each of known
    for (const Row& row : rows) {
      const shooting::IndirectSolution& member = FamilyMember(row);
      if (!member.converged) continue;
      const int n = member.reintegration.n_rev;
      const auto same = std::find_if(
          known.begin(), known.end(), [&](const shooting::Family& f) { return f.n_rev == n; });
      if (same != known.end()) {
        const double difference = member.tf - same->solution.tf;
        std::printf("N_rev %d row reached N_rev %d again: tf %.8f against %.8f (%s): %s\n",
                    row.n_rev, n, member.tf, same->solution.tf, same->route.c_str(),
                    std::abs(difference) <= shooting::kSameFamilyTf ? "the same family"
                                                                    : "the two routes disagree");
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
    shooting::PipelineOptions pipeline = flags->shoot.ToPipelineOptions();
    pipeline.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    shooting::RotationFill filled;
    if (flags->no_rotation) {
      filled.families = known;
    } else {
      filled = shooting::FillByRotation(problem,
                                        pipeline.solver,
                                        shooting::RevolutionContinuationOptions{},
                                        known,
                                        first,
                                        last,
                                        pipeline.progress);
    }
    // The counts of the range that no route reached, and why.
    std::vector<std::string> unreached;
    for (int n = first; n <= last; ++n) {
      const bool found = std::any_of(filled.families.begin(),
                                     filled.families.end(),
                                     [&](const shooting::Family& f) { return f.n_rev == n; });
      if (found) continue;
      std::string why = "no guide reached it";
      for (const shooting::Family& f : filled.failed) {
        if (f.n_rev == n) why += "; " + f.route + ": " + f.rotation.BriefReport();
      }
      unreached.push_back(Format("N_rev %d: ", n) + why);
    }
    std::vector<FamilyRow> families;
    for (shooting::Family& family : filled.families) {
      FamilyRow row;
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
        shooting::SolveRecord record;
        record.method = family.route;
        record.status = family.rotation.final_solve.status;
        record.message = family.rotation.BriefReport();
        record.iterations = family.rotation.final_solve.iterations;
        record.wall_s = family.rotation.curve.wall_s + family.rotation.final_solve.wall_s;
        record.source = "rotation";
        const shooting::SolveRecord unbounded_record = record;
        std::optional<shooting::IndirectSolution> unconstrained;
        shooting::AltitudeContinuationSummary altitude;
        if (problem.min_altitude_km) {
          std::fprintf(stderr, "N_rev %d: the altitude bound\n", family.n_rev);
        }
        row.bounded = shooting::RespectAltitudeBound(
            problem, pipeline, family.solution, &unconstrained, &altitude, &record);
        row.bound_active = unconstrained.has_value();
        if (!stem.empty()) {
          row.file =
              stem.filename().string() + Format("_n%d_rotation_indirect.json", family.n_rev);
          files.emplace_back((stem.parent_path() / row.file).string(),
                             json_io::Dump(shooting::ToJson(row.bounded, record, judged)));
          if (row.bound_active) {
            files.emplace_back((stem.parent_path() / UnconstrainedFile(row.file)).string(),
                               json_io::Dump(shooting::UnconstrainedToJson(
                                   family.solution, unbounded_record, judged)));
          }
        }
      }
      if (row.bound_active) row.unconstrained_file = UnconstrainedFile(row.file);
      row.family = std::move(family);
      families.push_back(std::move(row));
    }

    budget.Disarm();
    // The fastest family that clears the altitude.
    std::optional<int> fastest;
    const shooting::IndirectSolution* fastest_solution = nullptr;
    for (const FamilyRow& row : families) {
      for (const shooting::IndirectSolution* s : {&row.family.solution, &row.bounded}) {
        if (Feasible(*s, judged.approx.min_altitude_km) &&
            (fastest_solution == nullptr || s->tf < fastest_solution->tf)) {
          fastest = row.family.n_rev;
          fastest_solution = s;
        }
      }
    }
    PrintGuides(rows);
    PrintFamilies(families, fastest, problem.min_altitude_km.has_value(), judged.units.tu_s);
    for (const std::string& line : unreached) std::printf("not reached: %s\n", line.c_str());
    std::string altitude = "the Earth's surface";
    if (judged.approx.min_altitude_km) {
      altitude = Format("%g km over the Earth", *judged.approx.min_altitude_km);
    }
    if (fastest_solution != nullptr) {
      std::printf("fastest converged extremal that stays above %s: N_rev %d, tf %.8f TU%s\n",
                  altitude.c_str(),
                  *fastest,
                  fastest_solution->tf,
                  fastest_solution->touches.empty()
                      ? ""
                      : Format(" (%zu touches of the bound)", fastest_solution->touches.size())
                            .c_str());
    } else {
      std::printf("no converged extremal stays above %s\n", altitude.c_str());
    }
    const std::vector<validation::PublishedAssessment> assessments = Assess(judged, families);
    for (const validation::PublishedAssessment& a : assessments) {
      std::printf("\nthe published %s result (%s):\n",
                  std::string(validation::ToString(a.kind)).c_str(),
                  a.published.source.c_str());
      for (const std::string& statement : a.statements) std::printf("- %s\n", statement.c_str());
    }

    if (!stem.empty()) {
      json_io::Json j;
      j["case"] = judged.name;
      j["min_altitude_km"] = judged.approx.min_altitude_km
                                 ? json_io::Json(*judged.approx.min_altitude_km)
                                 : json_io::Json(nullptr);
      j["rows"] = json_io::Json::array();
      for (const Row& row : rows) {
        const shooting::IndirectSolution& s = row.solution;
        j["rows"].push_back({{"n_rev", row.n_rev},
                             {"extremal_n_rev", s.reintegration.n_rev},
                             {"approx_tf", row.approx_tf},
                             {"approx_feasible", row.approx_feasible},
                             {"tf", s.tf},
                             {"m_p", s.m_p},
                             {"min_altitude_km", s.reintegration.min_altitude.earth_km},
                             {"min_altitude_moon_km", s.reintegration.min_altitude.moon_km},
                             {"converged", s.converged},
                             {"method", row.method},
                             {"file", row.file}});
      }
      j["families"] = json_io::Json::array();
      for (const FamilyRow& row : families) {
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
                          {"cost_s", (b.tf - s.tf) * judged.units.tu_s},
                          {"converged", b.converged},
                          {"unconstrained_file", row.unconstrained_file}};
        }
      }
      // Where each rotation that did not converge stopped: the curve's termination, its last
      // point (p, tf, the cost multiplier lambda0 of the unit costate) and its turning points.
      j["rotations_failed"] = json_io::Json::array();
      for (const shooting::Family& f : filled.failed) {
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
      j["unreached"] = unreached;
      j["fastest_feasible_n_rev"] = fastest ? json_io::Json(*fastest) : json_io::Json(nullptr);
      j["published"] = json_io::Json::array();
      for (const validation::PublishedAssessment& a : assessments) {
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
      for (const auto& [path, text] : files) WriteFileAtomically(path, text);
      WriteFileAtomically(stem.string() + ".md",
                          Markdown(judged, rows, families, unreached, assessments, altitude));
      WriteFileAtomically(flags->out, json_io::Dump(j));
    }
    return fastest ? 0 : 1;
  };
}

}  // namespace lt3b::app
