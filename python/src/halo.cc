// `lt3b halo`: a periodic halo orbit corrected from a case's target or from Richardson's guess
// (cr3bp/halo_run.h), with its file.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "cr3bp/case_toml.h"
#include "cr3bp/halo_run.h"
#include "cr3bp/input_error.h"
#include "cr3bp/lagrange.h"
#include "python/src/bindings.h"

namespace lt3b::python {
namespace {

// halo.json's document when the run is usable (null otherwise) and why it is not.
struct HaloResult {
  Json document;
  std::string failure;
  std::string correction;  // the corrector's one-line report; empty for a file read back
};

}  // namespace

void RegisterHalo(py::module_& m) {
  py::class_<HaloResult>(m,
                         "HaloResult",
                         "`lt3b halo`'s result: halo.json's document (docs/formats.md) when the "
                         "correction converged")
      .def_property_readonly(
          "usable",
          [](const HaloResult& r) { return r.failure.empty(); },
          "the correction converged and the orbit was characterised")
      .def_readonly("failure", &HaloResult::failure, "why not, when not usable")
      .def_readonly("correction", &HaloResult::correction, "the corrector's report, one line")
      .def_property_readonly("document",
                             [](const HaloResult& r) {
                               return r.document.is_null() ? py::none() : FromJson(r.document);
                             })
      .def(
          "to_json",
          [](const HaloResult& r) {
            if (r.document.is_null()) throw InputError("halo: no file: " + r.failure);
            return json_io::Dump(r.document);
          },
          "the bytes `lt3b halo --out` writes")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            const Json document = Parse(text, source);
            // The reader's checks: the orbit re-derived and characterised from the numbers.
            cr3bp::HaloOrbitFromJson(document, source);
            return HaloResult{document, "", ""};
          },
          py::arg("text"),
          py::arg("source") = "halo.json",
          "a halo file's text, checked as its reader checks it (the orbit re-derived from mu, "
          "initial, period and the integrator's tolerances)");

  m.def(
      "halo",
      [](const std::optional<cr3bp::Case>& given_case,
         std::optional<double> az_km,
         const std::optional<std::string>& lagrange,
         const std::optional<std::string>& branch,
         std::optional<double> mu,
         const std::string& hold,
         int max_iterations) {
        if ((lagrange || branch) && !az_km) {
          throw InputError("lagrange and branch build Richardson's guess and need az_km");
        }
        if (!given_case && !az_km) {
          throw InputError("halo needs case (to correct its target) or az_km (Richardson's guess)");
        }
        cr3bp::HaloRunOptions options;
        options.az_km = az_km;
        options.lagrange = cr3bp::ParseLagrangePoint(lagrange.value_or("L1"), "lagrange");
        options.branch = cr3bp::ParseHaloBranch(branch.value_or("south"), "branch");
        options.mu = mu;
        options.hold = cr3bp::ParseHaloHold(hold, "hold");
        options.max_iterations = max_iterations;
        const cr3bp::HaloRun run =
            cr3bp::RunHalo(given_case ? *given_case : cr3bp::BuiltinCase("10N"), options);
        HaloResult result;
        result.failure = run.failure;
        result.correction = run.correction.summary.BriefReport();
        if (run.IsSolutionUsable()) result.document = cr3bp::ToJson(run);
        return result;
      },
      py::arg("case") = py::none(),
      py::kw_only(),
      py::arg("az_km") = py::none(),
      py::arg("lagrange") = py::none(),
      py::arg("branch") = py::none(),
      py::arg("mu") = py::none(),
      py::arg("hold") = "z0",
      py::arg("max_iterations") = cr3bp::HaloRunOptions{}.max_iterations,
      "`lt3b halo`: the case's target corrected onto its halo (the one arrival='halo' arrives "
      "on), or with az_km (km) Richardson's guess about lagrange ('L1', default, or 'L2') on "
      "branch ('south', default, or 'north') corrected, mu and the units then the case's (10N's "
      "without one). mu overrides the case's; hold ('z0' or 'x0') is the coordinate the "
      "correction keeps.");
}

}  // namespace lt3b::python
