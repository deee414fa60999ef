// The transfer at an epoch: `lt3b ephemeris` (a CR3BP extremal re-converged in the Earth-Moon-Sun
// model, validation::RunEphemerisTransfer) and `lt3b export` (a solution as a CCSDS OEM,
// validation::ExportOem). Each takes a result object or a file's path, as the command line's
// --from takes a file.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include "cr3bp/file_io.h"
#include "ephemeris/epoch.h"
#include "python/src/bindings.h"
#include "validation/ephemeris_transfer.h"
#include "validation/oem_export.h"

namespace lt3b::python {
namespace {

// `lt3b ephemeris`'s outputs: ephemeris.json's document and ephemeris.md's text, with the
// re-converged extremal's samples.
struct EphemerisResult {
  Json document;
  std::string report;
  std::string source;
  bool usable = false;  // EphemerisContinuation::IsSolutionUsable: the command's exit 0
  cr3bp::Trajectory trajectory;
};

// A solution given as a result object or as a file, with the name its messages and the OEM give
// it: source when given, else the path, else the result's own source (the file it was read or
// made from).
using SolutionInput = std::variant<const ApproxResult*,
                                   const IndirectResult*,
                                   const EphemerisResult*,
                                   std::filesystem::path>;
struct Document {
  Json document;
  std::string source;
};
Document DocumentOf(const SolutionInput& input, const std::optional<std::string>& source) {
  return std::visit(
      [&source](const auto& given) -> Document {
        if constexpr (std::is_same_v<std::decay_t<decltype(given)>, std::filesystem::path>) {
          const std::string name = source.value_or(given.string());
          return {Parse(ReadFile(given.string()), name), name};
        } else {
          return {given->document, source.value_or(given->source)};
        }
      },
      input);
}

}  // namespace

void RegisterExport(py::module_& m) {
  py::class_<EphemerisResult>(m,
                              "EphemerisResult",
                              "`lt3b ephemeris`'s result: a CR3BP extremal taken to the "
                              "Earth-Moon-Sun model at an epoch, open loop and re-converged by "
                              "continuation (the fields of ephemeris.json).")
      .def(
          "to_json",
          [](const EphemerisResult& r) { return json_io::Dump(r.document); },
          "ephemeris.json's bytes, as `lt3b ephemeris --out DIR` writes them.")
      .def("to_dict", [](const EphemerisResult& r) { return FromJson(r.document); })
      .def(
          "report_markdown",
          [](const EphemerisResult& r) { return r.report; },
          "ephemeris.md's text, which `lt3b ephemeris` prints")
      .def_property_readonly(
          "converged",
          [](const EphemerisResult& r) { return r.usable; },
          "converged at eps = 1, the full ephemeris model (the command's exit 0)")
      .def_property_readonly("status",
                             [](const EphemerisResult& r) { return Field(r.document, "status"); })
      .def_property_readonly("message",
                             [](const EphemerisResult& r) { return Field(r.document, "message"); })
      .def_property_readonly(
          "epoch",
          [](const EphemerisResult& r) { return Field(r.document, "epoch"); },
          "the departure epoch, TDB")
      .def_property_readonly(
          "tf", [](const EphemerisResult& r) { return Field(r.document, "tf"); }, "TU")
      .def_property_readonly("m_p",
                             [](const EphemerisResult& r) { return Field(r.document, "m_p"); })
      .def_property_readonly(
          "lambda0",
          [](const EphemerisResult& r) { return Field(r.document, "lambda0"); },
          "[lr, lv, lm] at the departure, inertial, cost multiplier 1")
      .def_property_readonly(
          "open_loop",
          [](const EphemerisResult& r) { return Field(r.document, "open_loop"); },
          "the CR3BP extremal's image flown open loop: its miss in km and m/s")
      .def_readonly("source", &EphemerisResult::source, "the indirect solution it started from")
      .def_property_readonly(
          "trajectory",
          [](const EphemerisResult& r) { return ToPython(r.trajectory); },
          "the re-converged extremal's re-integration: geocentric inertial (EME2000), "
          "normalised units");

  m.def(
      "ephemeris",
      [](const cr3bp::Case& c,
         const SolutionInput& indirect,
         const std::string& epoch,
         const std::optional<std::string>& source) {
        const ephemeris::Epoch start = ephemeris::ParseEpoch(epoch, "epoch");
        const Document from = DocumentOf(indirect, source);
        const validation::EphemerisTransferOptions options;
        EphemerisResult r;
        {
          py::gil_scoped_release release;
          const validation::EphemerisTransfer transfer =
              validation::RunEphemerisTransfer(from.document, from.source, c, start, options);
          r.document = validation::EphemerisTransferToJson(transfer, c, options);
          r.report = validation::EphemerisTransferReport(transfer, c);
          r.usable = transfer.continuation.IsSolutionUsable();
          r.trajectory = transfer.continuation.solution.trajectory;
        }
        r.source = from.source;
        return r;
      },
      py::arg("case"),
      py::arg("indirect"),
      py::arg("epoch"),
      py::kw_only(),
      py::arg("source") = py::none(),
      "`lt3b ephemeris --from FILE --epoch EPOCH`: the converged extremal without touches "
      "indirect (an IndirectResult or the path of its file) at the departure epoch (TDB, "
      "'2027-01-15T00:00:00'), flown open loop in the Earth-Moon-Sun model and re-converged by "
      "continuation from the CR3BP. source names it in the file and the messages (default the "
      "path, or the result's source). Non-convergence is the result's status; bad input an "
      "InputError naming the field. The GIL is released while it runs.");

  py::class_<validation::OemExport>(m,
                                    "OemExport",
                                    "`lt3b export`'s result: the CCSDS OEM 2.0 (KVN) file of a "
                                    "transfer in EME2000 at an epoch (TDB).")
      .def_readonly("text", &validation::OemExport::text, "the whole file")
      .def_readonly("kind", &validation::OemExport::kind, "the solution file's kind")
      .def_readonly("data_lines", &validation::OemExport::data_lines)
      .def_readonly("start_time", &validation::OemExport::start_time, "TDB")
      .def_readonly("stop_time", &validation::OemExport::stop_time, "TDB")
      .def_readonly("tf", &validation::OemExport::tf, "TU");

  m.def(
      "export",
      [](const cr3bp::Case& c,
         const SolutionInput& solution,
         const std::string& epoch,
         double step_s,
         const std::optional<std::string>& creation_date,
         const std::optional<std::string>& source) {
        const ephemeris::Epoch start = ephemeris::ParseEpoch(epoch, "epoch");
        const Document from = DocumentOf(solution, source);
        validation::OemOptions options;
        options.step_s = step_s;
        options.creation_date = creation_date.value_or(validation::CreationDateNow());
        py::gil_scoped_release release;
        return validation::ExportOem(from.document, from.source, c, start, options);
      },
      py::arg("case"),
      py::arg("solution"),
      py::arg("epoch"),
      py::kw_only(),
      py::arg("step_s") = validation::OemOptions{}.step_s,
      py::arg("creation_date") = py::none(),
      py::arg("source") = py::none(),
      "`lt3b export --from FILE --epoch EPOCH --format oem`: the solution (an ApproxResult, "
      "IndirectResult or EphemerisResult, or the path of such a file) re-integrated from its "
      "file, sampled every step_s seconds and at its end, and mapped to EME2000 with the "
      "departure at epoch (TDB); the result's text is the OEM file. creation_date (UTC "
      "'YYYY-MM-DDThh:mm:ss') defaults to now; source names the solution in the file and the "
      "messages (default the path, or the result's source). Bad input is an InputError naming the "
      "field (kind, step_s, epoch).");
}

}  // namespace lt3b::python
