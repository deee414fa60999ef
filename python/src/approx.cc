// The approximate stage: `lt3b approx` (the Fourier law, the swarm, the polish) and its file.

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/input_error.h"
#include "python/src/bindings.h"

namespace lt3b::python {

ApproxResult ApproxFromJson(const cr3bp::Case& c,
                            const std::string& text,
                            const std::string& source) {
  ApproxResult r;
  r.document = Parse(text, source);
  r.source = source;
  {
    py::gil_scoped_release release;
    r.solution = approx::ApproxSolutionFromJson(r.document, c, source);
    approx::ApproxSolver::Options options = approx::ApproxSolver::Options::FromCase(c);
    options.order_delta = r.solution.law.delta.order();
    options.order_phi = r.solution.law.phi.order();
    r.feasible = approx::ApproxSolver(c, options).IsFeasible(r.solution);
  }
  r.message = r.feasible ? "feasible" : "infeasible";
  return r;
}

ApproxResult RunApprox(cr3bp::Case c,
                       std::optional<std::uint64_t> seed,
                       const approx::ApproxSettings& settings,
                       const Progress& progress) {
  if (seed) c.approx.seed = *seed;
  if (settings.nrev && (*settings.nrev < 0 || *settings.nrev > json_io::kMaxNrev)) {
    throw InputError("nrev must be an integer in [0, " + std::to_string(json_io::kMaxNrev) +
                     "], got " + std::to_string(*settings.nrev));
  }
  approx::ApproxSolver::Options options = settings.ToOptions(c);
  const approx::ApproxSolver::Progress report = WithGil(progress);
  Interruption interruption;
  options.dpso.interrupt = interruption.Predicate();
  ApproxResult r;
  approx::ApproxSolver::Summary summary;
  {
    py::gil_scoped_release release;
    const approx::ApproxSolver solver(c, options);
    r.solution = solver.Solve(&summary, report);
  }
  interruption.RaiseIfSignalled();
  r.feasible = summary.IsSolutionUsable();
  r.message = summary.FullReport();
  r.document = approx::ToJson(
      r.solution, c, options.polish_propagation, options.arrival ? &*options.arrival : nullptr);
  return r;
}

void RegisterApprox(py::module_& m) {
  py::class_<ApproxResult>(m,
                           "ApproxResult",
                           "An approximate solution: the file of `lt3b approx --out` and the law's "
                           "re-integrated trajectory.")
      .def_static("from_json",
                  &ApproxFromJson,
                  py::arg("case"),
                  py::arg("text"),
                  py::arg("source") = "<string>",
                  "Read an approximate solution file's text for case (the command line's checks), "
                  "and re-integrate its law.")
      .def(
          "to_json",
          [](const ApproxResult& r) { return json_io::Dump(r.document); },
          "The file's bytes, as `lt3b approx --out` writes them.")
      .def("to_dict", [](const ApproxResult& r) { return FromJson(r.document); })
      .def_property_readonly("tf", [](const ApproxResult& r) { return Field(r.document, "tf"); })
      .def_property_readonly("n_rev",
                             [](const ApproxResult& r) { return Field(r.document, "n_rev"); })
      .def_property_readonly("m_p", [](const ApproxResult& r) { return Field(r.document, "m_p"); })
      .def_property_readonly(
          "terminal_error",
          [](const ApproxResult& r) { return Field(r.document, "terminal_error"); })
      .def_property_readonly(
          "min_altitude_km",
          [](const ApproxResult& r) { return Field(r.document, "min_altitude_km"); })
      .def_property_readonly("fourier",
                             [](const ApproxResult& r) { return Field(r.document, "fourier"); })
      .def_property_readonly("seed",
                             [](const ApproxResult& r) { return Field(r.document, "seed"); })
      .def_property_readonly("polished",
                             [](const ApproxResult& r) { return Field(r.document, "polished"); })
      .def_property_readonly("arrival", &ArrivalOf<ApproxResult>, kArrivalDoc)
      .def_property_readonly("max_terminal_error",
                             [](const ApproxResult& r) { return r.solution.MaxTerminalError(); })
      .def_readonly(
          "feasible", &ApproxResult::feasible, "terminal errors within tolerance, altitude held")
      .def_readonly("message", &ApproxResult::message)
      .def_readonly("source", &ApproxResult::source)
      .def_property_readonly("trajectory",
                             [](const ApproxResult& r) { return ToPython(r.solution.trajectory); });

  m.def(
      "approx",
      [](const cr3bp::Case& c,
         std::optional<std::uint64_t> seed,
         std::optional<int> nrev,
         const std::optional<std::array<long long, 2>>& order,
         const std::optional<cr3bp::FourierOrders>& order_cap,
         const std::optional<cr3bp::MinAltitude>& min_altitude_km,
         bool polish,
         int threads,
         const std::string& arrival,
         const std::function<void(const std::string&)>& progress) {
        approx::ApproxSettings settings;
        settings.nrev = nrev;
        settings.polish = polish;
        settings.threads = threads;
        settings.arrival = CheckedArrival(arrival);
        return RunApprox(
            Overridden(c, order, min_altitude_km, order_cap), seed, settings, progress);
      },
      py::arg("case"),
      py::kw_only(),
      py::arg("seed") = py::none(),
      py::arg("nrev") = py::none(),
      py::arg("order") = py::none(),
      py::arg("order_cap") = py::none(),
      py::arg("min_altitude_km") = py::none(),
      py::arg("polish") = true,
      py::arg("threads") = 0,
      py::arg("arrival") = "point",
      py::arg("progress") = py::none(),
      "The approximate solution by the swarm (and the polish unless polish=False): "
      "`lt3b approx`. seed, nrev, order (ND, NP), order_cap ((ND, NP) or 'off': the order "
      "elevation's cap) and min_altitude_km (km, or 'off' for the unconstrained problem) "
      "override the case's, as --seed, --nrev, --order, --order-cap and --min-altitude-km do; "
      "None keeps the case's. arrival='halo' frees the insertion phase on "
      "the target's halo (--arrival halo); the result's arrival says where it arrives. "
      "progress(line) receives the solver's "
      "progress lines. The GIL is released while it runs; Ctrl-C stops the swarm at its next "
      "iteration and raises KeyboardInterrupt.");
}

}  // namespace lt3b::python
