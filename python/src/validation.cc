// The validation stage: `lt3b verify` (both stages beside the published values) and `lt3b scan`
// (one extremal per revolution count, each family under the bound), with their reports.

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <utility>
#include <vector>

#include "python/src/bindings.h"
#include "validation/compare.h"
#include "validation/report_io.h"
#include "validation/scan.h"

namespace lt3b::python {
namespace {

struct VerifyResult {
  ApproxResult approx;
  IndirectResult indirect;
  validation::Report report;
};

// `lt3b scan`'s outputs: scan.json's document, scan.md, the printed tables and every row's and
// family's file by name; a scan.json read back has the document alone.
struct ScanResult {
  Json document;
  std::string markdown;
  std::string text;
  std::vector<std::pair<std::string, std::string>> files;
};

}  // namespace

void RegisterValidation(py::module_& m) {
  py::class_<VerifyResult>(m,
                           "VerifyResult",
                           "`lt3b verify`'s result: the approximate solution, the extremal shot "
                           "from it and the report beside the published values.")
      .def_readonly("approx", &VerifyResult::approx)
      .def_readonly("indirect", &VerifyResult::indirect)
      .def(
          "report_json",
          [](const VerifyResult& r) { return json_io::Dump(validation::ToJson(r.report)); },
          "report.json's bytes")
      .def(
          "report_text",
          [](const VerifyResult& r) { return validation::ToText(r.report); },
          "the table `lt3b verify` prints")
      .def("report_markdown",
           [](const VerifyResult& r) { return validation::ToMarkdown(r.report); });

  py::class_<ScanResult>(m,
                         "ScanResult",
                         "`lt3b scan`'s result: one extremal per revolution count of the range, "
                         "each family under the case's bound, the fastest feasible one and the "
                         "published results against them (the fields of scan.json).")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            ScanResult r;
            r.document = Parse(text, source);
            return r;
          },
          py::arg("text"),
          py::arg("source") = "<string>",
          "Read scan.json's text.")
      .def(
          "to_json",
          [](const ScanResult& r) { return json_io::Dump(r.document); },
          "scan.json's bytes, as `lt3b scan --out scan.json` writes them.")
      .def("to_dict", [](const ScanResult& r) { return FromJson(r.document); })
      .def(
          "to_markdown",
          [](const ScanResult& r) { return r.markdown; },
          "scan.md's text (empty for a result read back)")
      .def(
          "report_text",
          [](const ScanResult& r) { return r.text; },
          "the tables `lt3b scan` prints at the end (empty for a result read back)")
      .def_property_readonly("rows",
                             [](const ScanResult& r) { return FromJson(r.document.at("rows")); })
      .def_property_readonly(
          "families", [](const ScanResult& r) { return FromJson(r.document.at("families")); })
      .def_property_readonly(
          "unreached", [](const ScanResult& r) { return FromJson(r.document.at("unreached")); })
      .def_property_readonly(
          "fastest_feasible_n_rev",
          [](const ScanResult& r) { return FromJson(r.document.at("fastest_feasible_n_rev")); })
      .def_property_readonly(
          "files",
          [](const ScanResult& r) {
            py::dict files;
            for (const auto& [name, text] : r.files) files[py::str(name)] = text;
            return files;
          },
          "every row's and family's file, name -> text, as `lt3b scan --out scan.json` writes "
          "them beside scan.json");

  m.def(
      "scan",
      [](const cr3bp::Case& given_case,
         const std::array<int, 2>& nrev,
         std::optional<std::uint64_t> seed,
         const std::optional<cr3bp::MinAltitude>& min_altitude_km,
         int threads,
         bool rotation,
         int max_iterations,
         const std::string& arrival,
         const Progress& progress) {
        cr3bp::Case c = Overridden(given_case, std::nullopt, min_altitude_km);
        if (seed) c.approx.seed = *seed;
        validation::ScanOptions options;
        options.shoot.arrival = CheckedArrival(arrival);
        options.first_n_rev = nrev[0];
        options.last_n_rev = nrev[1];
        options.threads = threads;
        options.rotation = rotation;
        options.shoot.max_iterations = max_iterations;
        options.file_stem = "scan";
        options.report = options.progress = WithGil(progress);
        Interruption interruption;
        options.interrupt = interruption.Predicate();
        ScanResult r;
        validation::ScanResult scan;
        {
          py::gil_scoped_release release;
          scan = validation::Scan(c, options);
        }
        interruption.RaiseIfSignalled();
        r.document = validation::ToJson(c, scan);
        r.markdown = validation::ToMarkdown(c, scan);
        r.text = validation::ToText(c, scan);
        r.files = std::move(scan.files);
        return r;
      },
      py::arg("case"),
      py::arg("nrev"),
      py::kw_only(),
      py::arg("seed") = py::none(),
      py::arg("min_altitude_km") = py::none(),
      py::arg("threads") = 0,
      py::arg("rotation") = true,
      py::arg("max_iterations") = shooting::ShootSettings{}.max_iterations,
      py::arg("arrival") = "point",
      py::arg("progress") = py::none(),
      "`lt3b scan --nrev A..B`: nrev = (A, B). Each count's approximate guide and the extremal "
      "shot from it, the counts no guide reached by rotation from their neighbours "
      "(rotation=False: not), each family under the case's bound (min_altitude_km, km or 'off', "
      "overrides it), and the fastest feasible; arrival='halo' frees each family's insertion "
      "phase on the target's halo, as --arrival halo does. progress(line) receives the stage lines "
      "and the "
      "swarm's and curves' progress. The GIL is released while it runs; Ctrl-C stops it at the "
      "next iteration or step and raises KeyboardInterrupt.");

  m.def(
      "verify",
      [](const cr3bp::Case& given_case,
         const ApproxResult* approx,
         std::optional<std::uint64_t> seed,
         std::optional<int> nrev,
         int threads,
         int max_iterations,
         bool continuation,
         const std::optional<cr3bp::MinAltitude>& min_altitude_km,
         const std::string& arrival) {
        const cr3bp::Case c = Overridden(given_case, std::nullopt, min_altitude_km);
        CheckedArrival(arrival);
        VerifyResult r;
        // A given solution is taken as it is, as `verify --from` takes it (no polish), and
        // judged under the bound of this run.
        if (approx == nullptr) {
          // The approximate stage keeps the fixed point, as `lt3b verify --arrival halo` does
          // (shooting/README.md, "The free insertion phase").
          approx::ApproxSettings settings;
          settings.nrev = nrev;
          settings.threads = threads;
          r.approx = RunApprox(c, seed, settings, {});
        } else if (min_altitude_km) {
          r.approx = ApproxFromJson(c, json_io::Dump(approx->document), approx->source);
        } else {
          r.approx = *approx;
        }
        shooting::PipelineSummary summary;
        r.indirect = RunShoot(
            c,
            &r.approx,
            ShootSettingsOf(
                max_iterations, false, continuation, 1, std::nullopt, std::nullopt, arrival),
            {},
            &summary);
        r.report = validation::VerifyReport(c, r.approx.solution, r.indirect.solution, summary);
        return r;
      },
      py::arg("case"),
      py::arg("approx") = py::none(),
      py::kw_only(),
      py::arg("seed") = py::none(),
      py::arg("nrev") = py::none(),
      py::arg("threads") = 0,
      py::arg("max_iterations") = shooting::ShootSettings{}.max_iterations,
      py::arg("continuation") = true,
      py::arg("min_altitude_km") = py::none(),
      py::arg("arrival") = "point",
      "`lt3b verify`: the approximate solution (approx, or the swarm's), the extremal shot from "
      "it, and the report against the published values. min_altitude_km (km, or 'off') "
      "overrides the case's, as --min-altitude-km does; arrival='halo' frees the extremal's "
      "insertion phase, as --arrival halo does. Ctrl-C stops it at the next swarm "
      "iteration or continuation step and raises KeyboardInterrupt.");
}

}  // namespace lt3b::python
