// `lt3b ladder`: the minimum-time families over a range of thrust levels, level by level
// (validation/ladder.h), into a directory a rerun resumes.

#include "validation/ladder.h"

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "python/src/bindings.h"

namespace lt3b::python {
namespace {

// ladder.json's document (the rows, the fastest per level, where the walk stopped), ladder.md,
// and the figures written.
struct LadderRun {
  Json document;
  std::string markdown;
  std::vector<std::string> stopped;
  bool timed_out = false;
  std::vector<std::string> plots;
};

}  // namespace

void RegisterLadder(py::module_& m) {
  py::class_<LadderRun>(m,
                        "LadderResult",
                        "`lt3b ladder`'s result: ladder.json's document (its rows and the "
                        "fastest family per level), ladder.md, where the walk stopped early")
      .def_property_readonly("document", [](const LadderRun& r) { return FromJson(r.document); })
      .def_property_readonly("rows", [](const LadderRun& r) { return Field(r.document, "rows"); })
      .def_property_readonly("fastest",
                             [](const LadderRun& r) { return Field(r.document, "fastest"); })
      .def_readonly("markdown", &LadderRun::markdown)
      .def_readonly("stopped", &LadderRun::stopped)
      .def_readonly("timed_out", &LadderRun::timed_out)
      .def_readonly("plots", &LadderRun::plots);

  m.def(
      "ladder",
      [](const cr3bp::Case& given_case,
         const std::array<double, 2>& thrust_n,
         const std::filesystem::path& out,
         int points,
         int families,
         const std::optional<std::array<int, 2>>& scan_nrev,
         const std::optional<std::filesystem::path>& start,
         int threads,
         std::optional<double> max_wall_s,
         const std::optional<cr3bp::MinAltitude>& min_altitude_km,
         const Progress& progress) {
        const cr3bp::Case c = Overridden(given_case, std::nullopt, min_altitude_km);
        validation::LadderOptions options;
        options.first_thrust_n = thrust_n[0];
        options.last_thrust_n = thrust_n[1];
        options.points = points;
        options.families = families;
        options.scan_n_rev = scan_nrev;
        options.threads = threads;
        options.max_wall_s = max_wall_s.value_or(0.0);
        options.dir = out.string();
        options.tracked_field = "start";
        options.Validate();
        if (start) {
          options.tracked = validation::ReadTrackedStart(c, start->string(), "start");
          options.tracked_source = start->string();
        }
        options.progress = WithGil(progress);
        Interruption interruption;
        options.interrupt = interruption.Predicate();
        validation::LadderResult result;
        {
          py::gil_scoped_release release;
          result = validation::RunLadder(c, options);
        }
        interruption.RaiseIfSignalled();
        return LadderRun{validation::ToJson(c, options, result),
                         validation::ToMarkdown(c, result),
                         result.stopped,
                         result.timed_out,
                         result.plots.files};
      },
      py::arg("case"),
      py::arg("thrust_n"),
      py::kw_only(),
      py::arg("out"),
      py::arg("points") = validation::LadderOptions{}.points,
      py::arg("families") = validation::LadderOptions{}.families,
      py::arg("scan_nrev") = py::none(),
      py::arg("start") = py::none(),
      py::arg("threads") = 0,
      py::arg("max_wall_s") = py::none(),
      py::arg("min_altitude_km") = py::none(),
      py::arg("progress") = py::none(),
      "`lt3b ladder --thrust-n A..B`: thrust_n = (A, B) in N, either order. From the case's "
      "own thrust, a scan over scan_nrev (default: the case's box), then each log-spaced level "
      "(points over the range, the case's and the published ladder's levels among them) reached "
      "from its neighbour by continuation in thrust and rotation in N_rev, keeping the fastest "
      "family and its neighbours (families counts); start, an extremal file without touches, "
      "names a family followed too. Every level's files go to out, written whole before the next "
      "level starts, and a rerun with the same settings resumes. max_wall_s: no level starts "
      "after it. progress(line) receives the walk's lines. The GIL is released while it runs; "
      "Ctrl-C stops it at the next level or continuation step (what is finished kept) and raises "
      "KeyboardInterrupt.");
}

}  // namespace lt3b::python
