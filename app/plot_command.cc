// lt3b plot: the figures of validation/plot.h for any approx and indirect solution files, each
// trajectory re-integrated from what its file stores (the law, or lambda0 and tf).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/options.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"
#include "validation/plot.h"

namespace lt3b::app {
namespace {

std::string Describe(const std::string& path, const char* kind, double tf, int n_rev) {
  return std::filesystem::path(path).filename().string() +
         Format(": %s, tf %.5f TU, N_rev %d", kind, tf, n_rev);
}

// A free-phase file's halo and arrival point, into *halo unless an earlier file set it.
void DrawArrival(const std::optional<json_io::HaloArrivalRecord>& arrival,
                 const cr3bp::Case& c,
                 std::optional<validation::HaloDrawing>* halo) {
  if (!arrival || *halo) return;
  const cr3bp::HaloOrbit orbit = arrival->Arrival(c).orbit;
  *halo = validation::DrawHalo(orbit, orbit.StateAt(arrival->tau));
}

// An indirect file (lt3b shoot --out) re-integrated from its lambda0 and tf.
validation::PlotSeries IndirectSeries(const std::string& path,
                                      const json_io::Json& document,
                                      const cr3bp::Case& c,
                                      std::optional<validation::HaloDrawing>* halo) {
  shooting::IndirectSolution s = shooting::IndirectSolutionFromJson(document, c, path).solution;
  DrawArrival(json_io::ReadArrival(json_io::Reader(document, path)), c, halo);
  if (s.reintegration.status != cr3bp::PropagationStatus::kReachedEnd) {
    std::printf(
        "warning: %s: the re-integration stopped before tf (%s); plotting what it reached\n",
        path.c_str(),
        std::string(cr3bp::ToString(s.reintegration.status)).c_str());
  }
  std::vector<double> touch_times;
  for (const shooting::Touch& t : s.touches) touch_times.push_back(t.t);
  validation::PlotSeries series;
  series.label = Describe(path, "indirect", s.tf, s.reintegration.n_rev);
  series.touches = validation::SamplesAt(s.trajectory, touch_times);
  series.trajectory = std::move(s.trajectory);
  return series;
}

// An approx file (lt3b approx --out) re-integrated from its law, at its arrival phase.
validation::PlotSeries ApproxSeries(const std::string& path,
                                    const json_io::Json& document,
                                    const cr3bp::Case& c,
                                    std::optional<validation::HaloDrawing>* halo) {
  approx::ApproxSolution solution = approx::ApproxSolutionFromJson(document, c, path);
  DrawArrival(json_io::ReadArrival(json_io::Reader(document, path)), c, halo);
  return {
      Describe(path, "approx", solution.tf, solution.n_rev), std::move(solution.trajectory), {}};
}

}  // namespace

Action AddPlotCommand(CLI::App& app) {
  struct Flags {
    std::vector<std::string> files;
    std::string case_name, out;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "ECRF trajectory (x-y and 3-D), thrust acceleration and mass plots of solution files; "
      "exit 1 when no image could be written (no gnuplot)");
  cmd->add_option("files", flags->files, "approx or indirect solution files (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  AddCaseOption(cmd, &flags->case_name, "default: the first file's \"case\"");
  cmd->add_option("--out", flags->out, "directory of the plots; default: the first file's");

  return [flags]() {
    std::vector<json_io::Json> documents;
    for (const std::string& path : flags->files) {
      documents.push_back(json_io::Parse(ReadFile(path), path));
    }
    const cr3bp::Case c = CaseOfFile(flags->case_name, documents.front(), flags->files.front());

    std::vector<validation::PlotSeries> series;
    std::optional<validation::HaloDrawing> halo;
    for (std::size_t i = 0; i < flags->files.size(); ++i) {
      const std::string& path = flags->files[i];
      const json_io::Reader file(documents[i], path);
      const std::string kind = file.String("kind");
      if (kind == "approx") {
        series.push_back(ApproxSeries(path, documents[i], c, &halo));
      } else if (kind == "indirect") {
        series.push_back(IndirectSeries(path, documents[i], c, &halo));
      } else {
        file.Fail("kind", "must be \"approx\" or \"indirect\", got \"" + kind + "\"");
      }
    }
    std::string out = flags->out;
    if (out.empty()) out = std::filesystem::path(flags->files.front()).parent_path().string();
    if (out.empty()) out = ".";

    const validation::PlotResult result = validation::PlotSolutions(
        c, series, out, validation::PlotOptions{}, halo ? &*halo : nullptr);
    std::printf("%s\n", result.message.c_str());
    for (const std::string& file : result.files) std::printf("wrote %s\n", file.c_str());
    const bool images = std::any_of(result.files.begin(), result.files.end(), [](auto& file) {
      const std::string extension = std::filesystem::path(file).extension().string();
      return extension == ".png" || extension == ".svg";
    });
    return images ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
