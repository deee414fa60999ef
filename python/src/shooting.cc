// The shooting stage: the minimum-time extremal by the pipeline of `lt3b shoot`
// (shooting::ShootFromGuess, ShootFromThrustHistory) and its file.

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "cr3bp/input_error.h"
#include "python/src/bindings.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/solution_io.h"

namespace lt3b::python {
namespace {

IndirectResult IndirectFromJson(const cr3bp::Case& c,
                                const std::string& text,
                                const std::string& source) {
  IndirectResult r;
  r.document = Parse(text, source);
  r.source = source;
  py::gil_scoped_release release;
  r.solution = shooting::IndirectSolutionFromJson(r.document, c, source).solution;
  return r;
}

}  // namespace

shooting::ShootSettings ShootSettingsOf(int max_iterations,
                                        bool dogleg,
                                        bool continuation,
                                        int segments,
                                        std::optional<double> solve_tolerance,
                                        std::optional<double> check_tolerance,
                                        const std::string& arrival) {
  shooting::ShootSettings s;
  s.arrival = CheckedArrival(arrival);
  s.max_iterations = max_iterations;
  s.dogleg = dogleg;
  s.no_continuation = !continuation;
  s.segments = segments;
  if (solve_tolerance) s.solve_tolerance = *solve_tolerance;
  if (check_tolerance) s.check_tolerance = *check_tolerance;
  return s;
}

IndirectResult RunShoot(const cr3bp::Case& c,
                        const GuessOrApprox& from,
                        const shooting::ShootSettings& settings,
                        const Progress& progress,
                        shooting::PipelineSummary* summary) {
  shooting::PipelineOptions options = settings.ToPipelineOptions();
  std::string error;
  if (!options.solver.IsValid(&error)) throw InputError(error);
  options.progress = WithGil(progress);
  Interruption interruption;
  options.interrupt = interruption.Predicate();
  IndirectResult r;
  const shooting::ShootingProblem problem = settings.WithArrival(c);
  if (const auto* guess = std::get_if<const GuessResult*>(&from)) {
    if ((*guess)->guess.status != indirect::EstimateStatus::kSuccess) {
      throw InputError("the costate guess failed (" +
                       std::string(indirect::ToString((*guess)->guess.status)) +
                       "): there is nothing to shoot from");
    }
    if (settings.segments > 1) {
      throw InputError("segments " + std::to_string(settings.segments) +
                       ": multiple shooting splits an approximate solution's path; shoot from "
                       "the approximate solution instead of its guess");
    }
    r.source = (*guess)->source;
    py::gil_scoped_release release;
    r.solution =
        shooting::ShootFromGuess(problem, (*guess)->guess, (*guess)->n_rev, options, summary);
  } else {
    const ApproxResult* approx = std::get<const ApproxResult*>(from);
    r.source = approx->source;
    py::gil_scoped_release release;
    r.solution = shooting::ShootFromThrustHistory(
        problem, approx->solution.trajectory, approx->solution.n_rev, options, summary);
  }
  interruption.RaiseIfSignalled();
  summary->record.source = r.source;
  r.document = shooting::ToJson(r.solution,
                                summary->record,
                                c,
                                summary->arrival ? &*summary->arrival : nullptr,
                                summary->fixed_point ? &*summary->fixed_point : nullptr);
  if (summary->unconstrained) {
    IndirectResult u;
    u.source = r.source;
    u.solution = *summary->unconstrained;
    u.document = shooting::UnconstrainedToJson(u.solution, summary->record, c);
    r.unconstrained = std::make_shared<const IndirectResult>(std::move(u));
  }
  return r;
}

void RegisterShooting(py::module_& m) {
  py::class_<IndirectResult>(m,
                             "IndirectResult",
                             "A minimum-time extremal: the file of `lt3b shoot --out` and its "
                             "re-integrated trajectory.")
      .def_static("from_json",
                  &IndirectFromJson,
                  py::arg("case"),
                  py::arg("text"),
                  py::arg("source") = "<string>",
                  "Read an indirect solution file's text for case and re-integrate the extremal.")
      .def("to_json", [](const IndirectResult& r) { return json_io::Dump(r.document); })
      .def("to_dict", [](const IndirectResult& r) { return FromJson(r.document); })
      .def_property_readonly("converged",
                             [](const IndirectResult& r) { return Field(r.document, "converged"); })
      .def_property_readonly("status",
                             [](const IndirectResult& r) { return Field(r.document, "status"); })
      .def_property_readonly("message",
                             [](const IndirectResult& r) { return Field(r.document, "message"); })
      .def_property_readonly("method",
                             [](const IndirectResult& r) { return Field(r.document, "method"); })
      .def_property_readonly(
          "iterations", [](const IndirectResult& r) { return Field(r.document, "iterations"); })
      .def_property_readonly("wall_s",
                             [](const IndirectResult& r) { return Field(r.document, "wall_s"); })
      .def_property_readonly("tf", [](const IndirectResult& r) { return Field(r.document, "tf"); })
      .def_property_readonly("m_p",
                             [](const IndirectResult& r) { return Field(r.document, "m_p"); })
      .def_property_readonly("n_rev",
                             [](const IndirectResult& r) { return Field(r.document, "n_rev"); })
      .def_property_readonly("lambda0",
                             [](const IndirectResult& r) { return Field(r.document, "lambda0"); })
      .def_property_readonly(
          "reintegration",
          [](const IndirectResult& r) { return Field(r.document, "reintegration"); })
      .def_property_readonly("arrival", &ArrivalOf<IndirectResult>, kArrivalDoc)
      .def_property_readonly(
          "touches",
          [](const IndirectResult& r) {
            // Files of the unconstrained problem written before the bound existed have none.
            return r.document.contains("touches") ? FromJson(r.document.at("touches"))
                                                  : py::object(py::list());
          },
          "the file's touches of the altitude bound, in time order: dicts with t (TU), nu "
          "(cost multiplier 1), body, jump and altitude_km; [] for an unconstrained extremal")
      .def_property_readonly(
          "unconstrained",
          [](const IndirectResult& r) {
            return r.unconstrained ? std::optional<IndirectResult>(*r.unconstrained) : std::nullopt;
          },
          "the extremal without the bound when the bound made a difference (verify's "
          "indirect_unconstrained.json), else None; None for a result read from a file")
      .def_readonly("source", &IndirectResult::source)
      .def_property_readonly(
          "trajectory", [](const IndirectResult& r) { return ToPython(r.solution.trajectory); });

  m.def(
      "shoot",
      [](const cr3bp::Case& c,
         const std::variant<const GuessResult*, const ApproxResult*>& from,
         int max_iterations,
         bool dogleg,
         bool continuation,
         int segments,
         std::optional<double> solve_tolerance,
         std::optional<double> check_tolerance,
         const std::optional<cr3bp::MinAltitude>& min_altitude_km,
         const std::string& arrival,
         const Progress& progress) {
        shooting::PipelineSummary summary;
        return RunShoot(Overridden(c, std::nullopt, min_altitude_km),
                        from,
                        ShootSettingsOf(max_iterations,
                                        dogleg,
                                        continuation,
                                        segments,
                                        solve_tolerance,
                                        check_tolerance,
                                        arrival),
                        progress,
                        &summary);
      },
      py::arg("case"),
      py::arg("guess_or_approx"),
      py::kw_only(),
      py::arg("max_iterations") = shooting::ShootSettings{}.max_iterations,
      py::arg("dogleg") = false,
      py::arg("continuation") = true,
      py::arg("segments") = 1,
      py::arg("solve_tolerance") = py::none(),
      py::arg("check_tolerance") = py::none(),
      py::arg("min_altitude_km") = py::none(),
      py::arg("arrival") = "point",
      py::arg("progress") = py::none(),
      "The minimum-time extremal by Ceres shooting: `lt3b shoot --guess` from a CostateGuess, "
      "`lt3b shoot --from` from an ApproxResult (costate estimate first). min_altitude_km (km, "
      "or 'off') overrides the case's bound; an extremal below it is continued onto it, and the "
      "one without it is the result's unconstrained. arrival='halo' frees the insertion phase on "
      "the target's halo from the fixed-point extremal (--arrival halo): the result's arrival "
      "holds tau and the state, its to_dict()['fixed_point'] the extremal it was freed from. "
      "progress(line) receives the stages' lines "
      "that `lt3b shoot` prints. Non-convergence is the result's status. Ctrl-C stops it at the "
      "next stage or continuation step and raises KeyboardInterrupt.");
}

}  // namespace lt3b::python
