// The validation stage: `lt3b verify` (both stages beside the published values), `lt3b scan`
// (one extremal per revolution count, each family under the bound) and `lt3b fuel` (minimum fuel
// at a fixed tf from minimum-time extremals), with their reports.

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <utility>
#include <variant>
#include <vector>

#include "python/src/bindings.h"
#include "validation/compare.h"
#include "validation/fuel_report.h"
#include "validation/fuel_run.h"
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

// `lt3b fuel`'s outcome (validation::FuelRunSummary), each point as the fuel.json document its
// family's files hold.
struct FuelFamily {
  int n_rev = 0;
  std::string source;
  double tf_min = 0.0;
  std::string status;
  std::vector<Json> points;
  std::vector<std::string> files;
};
struct FuelResult {
  std::string status;
  bool converged = false;  // FuelRunSummary::IsSolutionUsable: the command's exit 0
  std::string message;
  std::vector<FuelFamily> families;
  std::vector<std::string> files;
};

FuelResult FuelResultOf(const cr3bp::Case& c, const validation::FuelRunSummary& summary) {
  FuelResult r{std::string(validation::ToString(summary.status)),
               summary.IsSolutionUsable(),
               summary.message,
               {},
               summary.files};
  for (const validation::FuelFamilyRun& run : summary.families) {
    FuelFamily f{run.n_rev,
                 run.source,
                 run.tf_min,
                 std::string(validation::ToString(run.status)),
                 {},
                 run.files};
    for (const shooting::FuelSweepPoint& p : run.points) {
      f.points.push_back(validation::FuelToJson(p.solution, p.summary, c, run.source));
    }
    r.families.push_back(std::move(f));
  }
  return r;
}

using FuelStartInput = std::variant<const IndirectResult*, std::filesystem::path>;

void RegisterFuelResult(py::module_& m) {
  py::class_<FuelFamily>(m, "FuelFamily", "One family's homotopies in `lt3b fuel`'s result.")
      .def_readonly("n_rev", &FuelFamily::n_rev)
      .def_readonly("source", &FuelFamily::source, "the minimum-time extremal it started from")
      .def_readonly("tf_min", &FuelFamily::tf_min, "TU")
      .def_readonly("status", &FuelFamily::status, "'converged', 'not converged' or 'other family'")
      .def_property_readonly(
          "points",
          [](const FuelFamily& f) {
            py::list points;
            for (const Json& j : f.points) points.append(FromJson(j));
            return points;
          },
          "one per tf asked, up to the first that did not converge on the family: the fields of "
          "fuel.json")
      .def_readonly("files", &FuelFamily::files, "the paths written");
  py::class_<FuelResult>(
      m, "FuelResult", "`lt3b fuel`'s result: each family's minimum-fuel solutions and files.")
      .def_readonly("status",
                    &FuelResult::status,
                    "'converged', 'not converged', 'other family' or 'below every family'")
      .def_readonly(
          "converged", &FuelResult::converged, "status 'converged' (the command's exit 0)")
      .def_readonly("message", &FuelResult::message, "why, when not converged")
      .def_readonly("families", &FuelResult::families)
      .def_readonly("files", &FuelResult::files, "fuel_families.md's path with a ladder");
}

void RegisterFuel(py::module_& m) {
  const validation::FuelRunOptions defaults;
  m.def(
      "fuel",
      [](const cr3bp::Case& given_case,
         const std::optional<FuelStartInput>& start,
         const std::filesystem::path& out,
         const std::optional<std::filesystem::path>& ladder,
         std::optional<double> tf_ratio,
         std::optional<double> tf,
         std::optional<double> tf_days,
         const std::optional<std::array<double, 2>>& sweep,
         int sweep_points,
         std::optional<double> thrust_n,
         double homotopy_max_s,
         bool plots,
         const Progress& progress) {
        const cr3bp::Case c =
            thrust_n ? cr3bp::CaseAtThrust(given_case, *thrust_n, "thrust_n") : given_case;
        validation::FuelRunOptions options;
        options.from_field = options.extremal_field = "start";
        if (start && std::holds_alternative<std::filesystem::path>(*start)) {
          options.from = std::get<std::filesystem::path>(*start).string();
        } else if (start) {
          const IndirectResult& r = *std::get<const IndirectResult*>(*start);
          options.extremal = r.solution;
          options.extremal_source = r.source;
        }
        options.ladder = ladder ? ladder->string() : "";
        options.tf_ratio = tf_ratio;
        options.tf = tf;
        options.tf_days = tf_days;
        options.sweep = sweep;
        options.sweep_points = sweep_points;
        options.out = out.string();
        options.plots = plots;
        options.fuel.max_wall_s = homotopy_max_s;
        options.report = options.progress = WithGil(progress);
        Interruption interruption;
        options.fuel.arclength.interrupt = interruption.Predicate();
        validation::FuelRunSummary summary;
        {
          py::gil_scoped_release release;
          summary = validation::RunFuel(c, options);
        }
        interruption.RaiseIfSignalled();
        return FuelResultOf(c, summary);
      },
      py::arg("case"),
      py::arg("start") = py::none(),
      py::kw_only(),
      py::arg("out"),
      py::arg("ladder") = py::none(),
      py::arg("tf_ratio") = py::none(),
      py::arg("tf") = py::none(),
      py::arg("tf_days") = py::none(),
      py::arg("sweep") = py::none(),
      py::arg("sweep_points") = defaults.sweep_points,
      py::arg("thrust_n") = py::none(),
      py::arg("homotopy_max_s") = shooting::FuelOptions{}.max_wall_s,
      py::arg("plots") = true,
      py::arg("progress") = py::none(),
      "`lt3b fuel`: the minimum-fuel transfer at a fixed tf by homotopy from a minimum-time "
      "extremal without touches: start (an IndirectResult, or the path of an indirect file, as "
      "--from) or every family of a ladder's level at the case's thrust (ladder, the directory "
      "of `lt3b ladder --out`; thrust_n sets the thrust, as --thrust-n). One of tf_ratio (a "
      "multiple of each family's minimum time, >= 1), tf (TU), tf_days, or sweep = (A, B), tf "
      "ratios at sweep_points points (>= 2), one family's. The files go to out, as --out DIR "
      "writes them; plots=False skips the figures; homotopy_max_s (s) stops each family's homotopy "
      "where it is. progress(line) receives the command's lines "
      "and each accepted step of the homotopy. Non-convergence is the result's status; bad input "
      "an InputError naming the keyword. The GIL is released while it runs; Ctrl-C stops it at "
      "the next continuation step and raises KeyboardInterrupt.");
}

}  // namespace

void RegisterValidation(py::module_& m) {
  RegisterFuelResult(m);
  RegisterFuel(m);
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
