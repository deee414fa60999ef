// lt3b scan: one minimum-time extremal per revolution count (METHOD.md §5: the families), each
// seeded by the approximate solver with N_rev fixed, and the fastest that clears the case's
// minimum altitude.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "app/wall_budget.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"

namespace lt3b::app {
namespace {

struct Row {
  int n_rev = 0;  // the family asked for
  bool approx_feasible = false;
  double approx_tf = 0.0;
  bool shot = false;  // the pipeline produced an extremal (converged or not)
  shooting::IndirectSolution solution;
  std::string file;
};

bool ClearsAltitude(const Row& row, const std::optional<double>& min_altitude_km) {
  const double earth = row.solution.reintegration.min_altitude.earth_km;
  return min_altitude_km ? earth >= *min_altitude_km : earth >= 0.0;
}

void PrintTable(const std::vector<Row>& rows, std::optional<int> fastest) {
  std::printf("\n%6s %10s %12s %9s %12s %12s %10s %9s\n",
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
      std::printf("%6d %10.6f %12s %9s %12s %12s %10s\n",
                  row.n_rev,
                  row.approx_tf,
                  "-",
                  "-",
                  "-",
                  "-",
                  "no");
      continue;
    }
    std::printf("%6d %10.6f %12.8f %9.6f %12.1f %12d %10s %9s\n",
                row.n_rev,
                row.approx_tf,
                s.tf,
                s.m_p,
                s.reintegration.min_altitude.earth_km,
                s.reintegration.n_rev,
                s.converged ? "yes" : "no",
                fastest && *fastest == row.n_rev ? "<- fastest feasible" : "");
  }
}

}  // namespace

Action AddScanCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    ShootOptions shoot;
    std::string nrev_range, out;
    std::optional<double> max_wall_s;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "scan", "one extremal per revolution count, each seeded by approx with N_rev fixed");
  cmd->add_option(
         "--case", flags->case_options.case_name, "built-in case (10N, 5N, 2N) or TOML file")
      ->required();
  cmd->add_option("--nrev", flags->nrev_range, "revolution counts A..B (or one count)")
      ->required();
  cmd->add_option("--seed", flags->case_options.seed, "swarm seed (default: the case's)");
  cmd->add_option("--order", flags->case_options.order, "Fourier orders ND,NP (default: the case's)");
  cmd->add_option("--min-altitude-km",
                  flags->case_options.min_altitude,
                  "the altitude the extremals are judged against, km or 'off' (default: the "
                  "case's)");
  cmd->add_option("--out",
                  flags->out,
                  "write the scan JSON here and each family's approx and indirect files beside it");
  cmd->add_option("--threads", flags->approx.threads, "swarm threads (0 = all cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--quiet", flags->approx.quiet, "no swarm progress on stderr");
  AddShootOptions(cmd, &flags->shoot);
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
      const ShotExtremal shot = Shoot(judged, run.solution, flags->shoot, approx_file);
      row.shot = shot.summary.has_solution;
      row.solution = shot.solution;
      if (!stem.empty()) {
        row.file = stem.filename().string() + tag + "_indirect.json";
        files.emplace_back(approx_file, json_io::Dump(run.json));
        files.emplace_back((stem.parent_path() / row.file).string(), json_io::Dump(shot.json));
      }
      rows.push_back(std::move(row));
    }

    budget.Disarm();
    std::optional<int> fastest;
    double fastest_tf = 0.0;
    for (const Row& row : rows) {
      if (row.solution.converged && ClearsAltitude(row, judged.approx.min_altitude_km) &&
          (!fastest || row.solution.tf < fastest_tf)) {
        fastest = row.n_rev;
        fastest_tf = row.solution.tf;
      }
    }
    PrintTable(rows, fastest);
    char altitude[64] = "the Earth's surface";
    if (judged.approx.min_altitude_km) {
      std::snprintf(altitude, sizeof altitude, "%.1f km above the Earth",
                    *judged.approx.min_altitude_km);
    }
    if (fastest) {
      std::printf("fastest converged extremal that stays above %s: N_rev %d, tf %.8f TU\n",
                  altitude,
                  *fastest,
                  fastest_tf);
    } else {
      std::printf("no converged extremal stays above %s\n", altitude);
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
                             {"file", row.file}});
      }
      j["fastest_feasible_n_rev"] = fastest ? json_io::Json(*fastest) : json_io::Json(nullptr);
      for (const auto& [path, text] : files) WriteFileAtomically(path, text);
      WriteFileAtomically(flags->out, json_io::Dump(j));
    }
    return fastest ? 0 : 1;
  };
}

}  // namespace lt3b::app
