// The Python module lt3b: the C++ stages exposed as they are (python/README.md). Results are the
// project's files: each result object holds its file's JSON document, written by the C++ writer
// or checked by the C++ reader, and its trajectory re-integrated by the C++ code; the fields it
// offers are read from that document, so that a result from Python and the file of the command
// line are one thing. Nothing here decides anything the C++ API does not.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "approx/approx_solver.h"
#include "approx/solution_io.h"
#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/halo.h"
#include "cr3bp/input_error.h"
#include "cr3bp/integrator.h"
#include "cr3bp/json_io.h"
#include "indirect/costate_estimate.h"
#include "indirect/guess_io.h"
#include "indirect/min_time_system.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/solution_io.h"
#include "validation/compare.h"
#include "validation/report_io.h"
#include "validation/scan.h"

namespace py = pybind11;

namespace lt3b::python {
namespace {

using json_io::Json;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// ---- trajectories ----

struct Trajectory {
  Eigen::VectorXd t;
  RowMatrix state;  // N x 6, synodic
  Eigen::VectorXd mass;
  RowMatrix thrust;  // N x 3, unit direction times throttle, synodic
};

Trajectory ToPython(const cr3bp::Trajectory& trajectory) {
  const Eigen::Index n = static_cast<Eigen::Index>(trajectory.size());
  Trajectory out{Eigen::VectorXd(n), RowMatrix(n, 6), Eigen::VectorXd(n), RowMatrix(n, 3)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const cr3bp::TrajectorySample& s = trajectory.samples[k];
    out.t[k] = s.t;
    out.state.row(k) = s.state.transpose();
    out.mass[k] = s.mass;
    out.thrust.row(k) = s.thrust.transpose();
  }
  return out;
}

// ---- results: a file's document and a trajectory ----

// The document's value at key, as a Python object (numbers, strings, lists, dicts, None).
py::object FromJson(const Json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// A result file's "arrival" as a dict; None for files written before arrivals existed.
template <typename Result>
py::object ArrivalOf(const Result& r) {
  return r.document.contains("arrival") ? FromJson(r.document.at("arrival")) : py::none();
}
constexpr const char* kArrivalDoc =
    "where the end point must be, the file's arrival: kind 'point' (the fixed target, state) or "
    "'halo' (the insertion phase free: tau in TU from halo_initial along the ballistic flow, "
    "phase_deg, state = X_h(tau), halo_period, target_tau)";

struct ApproxResult {
  Json document;  // the approximate solution file
  std::string source;
  approx::ApproxSolution solution;
  bool feasible = false;
  std::string message;
};

struct GuessResult {
  Json document;  // the costate guess file; null when the estimate failed
  std::string source;
  indirect::CostateGuess guess;
  int n_rev = 0;
};

struct IndirectResult {
  Json document;  // the indirect solution file
  std::string source;
  shooting::IndirectSolution solution;
  // The extremal without the altitude bound that the pipeline kept when the bound made a
  // difference (PipelineSummary::unconstrained), as its own result; none for a file read back.
  std::shared_ptr<const IndirectResult> unconstrained;
};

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

Json Parse(const std::string& text, const std::string& source) {
  return json_io::Parse(text, source);
}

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

GuessResult GuessFromJson(const cr3bp::Case& c,
                          const std::string& text,
                          const std::string& source) {
  GuessResult r;
  r.document = Parse(text, source);
  const indirect::CostateGuessFile file = indirect::GuessFromJson(r.document, c, source);
  r.source = source;
  r.guess = file.ToGuess();
  r.n_rev = file.n_rev;
  return r;
}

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

// ---- the stages ----

// Ctrl-C during a call that runs without the GIL. Python runs its signal handlers only when it
// holds the GIL, so the library asks this between swarm iterations and continuation steps
// (Dpso::Options::interrupt, PipelineOptions::interrupt): it takes the GIL for
// PyErr_CheckSignals alone, and a handler's exception (KeyboardInterrupt) is fetched, which
// clears it so that the progress lines can still call Python, and raised when the call returns.
class Interruption {
 public:
  std::function<bool()> Predicate() {
    return [this] {
      if (error_) return true;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) error_.emplace();
      return error_.has_value();
    };
  }
  // With the GIL held, after the call.
  void RaiseIfSignalled() const {
    if (error_) throw *error_;
  }

 private:
  std::optional<py::error_already_set> error_;
};

// The case with the keyword arguments' overrides, checked as the command line's flags are.
cr3bp::Case Overridden(cr3bp::Case c,
                       const std::optional<std::array<long long, 2>>& order,
                       const std::optional<cr3bp::MinAltitude>& min_altitude_km,
                       const std::optional<cr3bp::FourierOrders>& order_cap = std::nullopt) {
  // A cap given with the orders is checked against them, as on the command line.
  if (order_cap) c.approx.order_cap.reset();
  if (order) cr3bp::SetFourierOrders(c, *order, "order");
  if (order_cap) cr3bp::SetOrderCap(c, *order_cap, "order_cap");
  if (min_altitude_km) cr3bp::SetMinAltitude(c, *min_altitude_km, "min_altitude_km");
  return c;
}

// The arrival keyword's value checked with the keyword's own name (cr3bp::ResolveArrival names the
// command line's flag).
const std::string& CheckedArrival(const std::string& arrival) {
  if (arrival != "point" && arrival != "halo") {
    throw InputError("arrival must be 'point' or 'halo', got '" + arrival + "'");
  }
  return arrival;
}

// settings.arrival is checked by CheckedArrival first, so that a bad value names the keyword.
ApproxResult RunApprox(cr3bp::Case c,
                       std::optional<std::uint64_t> seed,
                       const approx::ApproxSettings& settings,
                       const std::function<void(const std::string&)>& progress) {
  if (seed) c.approx.seed = *seed;
  if (settings.nrev && (*settings.nrev < 0 || *settings.nrev > json_io::kMaxNrev)) {
    throw InputError("nrev must be an integer in [0, " + std::to_string(json_io::kMaxNrev) +
                     "], got " + std::to_string(*settings.nrev));
  }
  approx::ApproxSolver::Options options = settings.ToOptions(c);
  approx::ApproxSolver::Progress report;
  if (progress) {
    report = [&progress](const std::string& line) {
      py::gil_scoped_acquire acquire;
      progress(line);
    };
  }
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

GuessResult RunGuess(const cr3bp::Case& c, const ApproxResult& approx, bool refine) {
  indirect::EstimateOptions options;
  options.refine = refine;
  GuessResult r;
  r.source = approx.source;
  r.n_rev = approx.solution.n_rev;
  {
    py::gil_scoped_release release;
    r.guess = indirect::EstimateCostates(
        approx.solution.trajectory, c.engine(), c.mu, c.units.lu_km, options);
  }
  if (r.guess.status == indirect::EstimateStatus::kSuccess) {
    r.document = indirect::GuessToJson(r.guess, c, r.n_rev, r.source, options);
  }
  return r;
}

shooting::ShootSettings Settings(int max_iterations,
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

using GuessOrApprox = std::variant<const GuessResult*, const ApproxResult*>;

IndirectResult RunShoot(const cr3bp::Case& c,
                        const GuessOrApprox& from,
                        const shooting::ShootSettings& settings,
                        const std::function<void(const std::string&)>& progress,
                        shooting::PipelineSummary* summary) {
  shooting::PipelineOptions options = settings.ToPipelineOptions();
  std::string error;
  if (!options.solver.IsValid(&error)) throw InputError(error);
  if (progress) {
    options.progress = [&progress](const std::string& line) {
      py::gil_scoped_acquire acquire;
      progress(line);
    };
  }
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

// ---- dynamics ----

struct Cr3bpSystem {
  cr3bp::Engine engine;
  double mu = 0.0;
  double lu_km = 0.0;
};

struct PropagationOutput {
  std::string status;
  std::string message;
  bool ok = false;
  double t_end = 0.0;
  Eigen::VectorXd y_end;
  std::int64_t steps = 0;
  std::int64_t rejected_steps = 0;
  Eigen::VectorXd t;
  RowMatrix y;
};

cr3bp::IntegratorOptions Integration(double rtol, double atol, const std::string& stepper) {
  cr3bp::IntegratorOptions o;
  o.rel_tolerance = rtol;
  o.abs_tolerance = atol;
  if (stepper == "rkf78") {
    o.stepper = cr3bp::StepperKind::kRkf78;
  } else if (stepper == "dopri5") {
    o.stepper = cr3bp::StepperKind::kDopri5;
  } else {
    throw InputError("stepper must be 'rkf78' or 'dopri5', got '" + stepper + "'");
  }
  std::string error;
  if (!o.IsValid(&error)) throw InputError(error);
  return o;
}

template <class Y, class Run>
PropagationOutput PropagateWith(const Y& y0,
                                double t0,
                                double t1,
                                const std::optional<std::vector<double>>& t_eval,
                                const Run& run) {
  std::vector<double> times;
  std::vector<Y> values;
  cr3bp::Watch<Y> watch;
  if (t_eval) {
    values.resize(t_eval->size());
    watch.sample_times = *t_eval;
    watch.at_sample = [&values](int index, const Y& y) { values[index] = y; };
  } else {
    watch.observer = [&](double t, const Y& y) {
      times.push_back(t);
      values.push_back(y);
    };
  }
  cr3bp::PropagationResult<Y> result;
  {
    py::gil_scoped_release release;
    result = run(y0, t0, t1, watch);
  }
  PropagationOutput out;
  out.status = std::string(cr3bp::ToString(result.status));
  out.message = result.Message();
  out.ok = result.ok();
  out.t_end = result.t_end;
  out.y_end = Eigen::Map<const Eigen::VectorXd>(result.y.data(), result.y.size());
  out.steps = result.steps;
  out.rejected_steps = result.rejected_steps;
  if (t_eval) times = *t_eval;
  // Samples past a failure were never served.
  const std::size_t n = t_eval ? values.size() : times.size();
  out.t = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(n));
  out.y.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(y0.size()));
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < y0.size(); ++i) out.y(k, i) = values[k][i];
  }
  return out;
}

void CheckSize(const Eigen::VectorXd& y, Eigen::Index n, const char* what) {
  if (y.size() != n) {
    throw InputError(std::string(what) + " must hold " + std::to_string(n) + " numbers, got " +
                     std::to_string(y.size()));
  }
}

std::optional<std::vector<double>> CheckedTimes(const std::optional<std::vector<double>>& t_eval,
                                                double t0,
                                                double t1) {
  if (!t_eval) return t_eval;
  const double sign = t1 >= t0 ? 1.0 : -1.0;
  for (std::size_t k = 0; k < t_eval->size(); ++k) {
    const double t = (*t_eval)[k];
    if (!(sign * (t - t0) >= 0.0 && sign * (t1 - t) >= 0.0) ||
        (k > 0 && !(sign * (t - (*t_eval)[k - 1]) > 0.0))) {
      throw InputError("t_eval must run strictly monotonically from t0 to t1, got t_eval[" +
                       std::to_string(k) + "] = " + std::to_string(t));
    }
  }
  return t_eval;
}

PropagationOutput PropagateCr3bp(const Cr3bpSystem& system,
                                 const Eigen::VectorXd& y0,
                                 double t1,
                                 double t0,
                                 const Eigen::Vector3d& alpha,
                                 double u,
                                 const std::optional<std::vector<double>>& t_eval,
                                 double rtol,
                                 double atol,
                                 const std::string& stepper) {
  CheckSize(y0, 7, "y0 ([x, y, z, vx, vy, vz, m])");
  const cr3bp::IntegratorOptions options = Integration(rtol, atol, stepper);
  using Y = std::array<double, 7>;
  Y y;
  for (int i = 0; i < 7; ++i) y[i] = y0[i];
  const cr3bp::Model model{
      cr3bp::Frame::kSynodic, system.mu, system.lu_km, u * system.engine.MassFlow()};
  const auto rhs = [&](const Y& x, Y& dx, double /*t*/) {
    cr3bp::SynodicDerivative(x.data(), alpha.data(), u, system.engine, system.mu, dx.data());
  };
  return PropagateWith(y,
                       t0,
                       t1,
                       CheckedTimes(t_eval, t0, t1),
                       [&](const Y& start, double a, double b, const cr3bp::Watch<Y>& watch) {
                         return cr3bp::Propagate(rhs, model, start, a, b, options, watch);
                       });
}

struct MinTime {
  indirect::MinTimeSystem system;
  double lu_km = 0.0;
};

PropagationOutput PropagateMinTime(const MinTime& system,
                                   const Eigen::VectorXd& y0,
                                   double t1,
                                   double t0,
                                   const std::optional<std::vector<double>>& t_eval,
                                   double rtol,
                                   double atol,
                                   const std::string& stepper) {
  CheckSize(y0, indirect::kStateCostateSize, "y0 ([x, y, z, vx, vy, vz, m, lr, lv, lm])");
  const indirect::MinTimePropagator propagator(
      system.system, Integration(rtol, atol, stepper), system.lu_km);
  using Y = indirect::StateCostateArray;
  Y y;
  for (int i = 0; i < indirect::kStateCostateSize; ++i) y[i] = y0[i];
  return PropagateWith(y,
                       t0,
                       t1,
                       CheckedTimes(t_eval, t0, t1),
                       [&](const Y& start, double a, double b, const cr3bp::Watch<Y>& watch) {
                         return propagator.Run(
                             Eigen::Map<const indirect::StateCostate>(start.data()), a, b, watch);
                       });
}

indirect::StateCostate StateCostateOf(const Eigen::VectorXd& y) {
  CheckSize(y, indirect::kStateCostateSize, "y ([x, y, z, vx, vy, vz, m, lr, lv, lm])");
  return y;
}

// ---- docstrings ----

constexpr char kModuleDoc[] = R"doc(
lt3b: low-thrust minimum-time transfers in the Earth-Moon CR3BP (GTO to L1 halo).

The C++ stages of the command line, exposed as they are: approx (Fourier/DPSO approximate
solution), guess (costate estimate), shoot (Ceres shooting of the minimum-time extremal) and
verify (both, beside the published values), with the dynamics for your own solvers (the CR3BP
and minimum-time state-costate right-hand sides, the Jacobian, and propagate on the project's
integration core). Normalised CR3BP units throughout: LU, TU, mass fraction.

Every result holds its file's JSON document (to_json() gives the bytes `lt3b ... --out` writes,
from_json() reads such a file with the command line's checks) and its trajectory as numpy
arrays. Bad input raises lt3b.InputError (a ValueError) with the command line's one-line
message; numerical failure is a status on the result, never an exception.
)doc";

// The case and what it is made of.
void BindCase(py::module_& m) {
  py::class_<cr3bp::Units>(m, "Units", "Normalised CR3BP units: the LU and TU in SI.")
      .def_readonly("lu_km", &cr3bp::Units::lu_km, "length unit, km")
      .def_readonly("tu_s", &cr3bp::Units::tu_s, "time unit, s")
      .def_property_readonly("velocity_unit_mps", &cr3bp::Units::VelocityUnitMps)
      .def_property_readonly("acceleration_unit_mps2", &cr3bp::Units::AccelerationUnitMps2)
      .def_property_readonly("time_unit_days", &cr3bp::Units::TimeUnitDays);
  py::class_<cr3bp::Spacecraft>(m, "Spacecraft", "The spacecraft in SI units.")
      .def_readonly("mass_kg", &cr3bp::Spacecraft::mass_kg)
      .def_readonly("isp_s", &cr3bp::Spacecraft::isp_s)
      .def_readonly("thrust_n", &cr3bp::Spacecraft::thrust_n);
  py::class_<cr3bp::Engine>(
      m, "Engine", "The engine in normalised units: m' = -u tmax / c at thrust tmax / m.")
      .def_readonly("tmax", &cr3bp::Engine::tmax, "thrust acceleration at mass fraction 1")
      .def_readonly("c", &cr3bp::Engine::c, "exhaust velocity")
      .def_property_readonly("mass_flow", &cr3bp::Engine::MassFlow, "tmax / c");

  py::class_<cr3bp::Case>(
      m, "Case", "A transfer case: a built-in name (10N, 5N, 2N) or a TOML file.")
      .def(py::init([](const std::string& name_or_path) { return cr3bp::LoadCase(name_or_path); }),
           py::arg("name_or_path"),
           "Load a built-in case or a case file; InputError names the field of a bad one.")
      .def_static("builtin_names", &cr3bp::BuiltinCaseNames)
      .def_readonly("name", &cr3bp::Case::name)
      .def_readonly("mu", &cr3bp::Case::mu)
      .def_readonly("units", &cr3bp::Case::units)
      .def_readonly("spacecraft", &cr3bp::Case::spacecraft)
      .def_property_readonly("engine", &cr3bp::Case::engine)
      .def_property_readonly(
          "initial",
          [](const cr3bp::Case& c) -> Eigen::VectorXd { return c.initial; },
          "initial synodic state [x, y, z, vx, vy, vz]")
      .def_property_readonly(
          "target",
          [](const cr3bp::Case& c) -> Eigen::VectorXd { return c.target; },
          "target synodic state [x, y, z, vx, vy, vz]")
      .def_property_readonly(
          "order",
          [](const cr3bp::Case& c) { return std::pair(c.approx.order_delta, c.approx.order_phi); },
          "Fourier orders (ND, NP) of eq. 24")
      .def_property_readonly("min_altitude_km",
                             [](const cr3bp::Case& c) { return c.approx.min_altitude_km; })
      .def_property_readonly("seed", [](const cr3bp::Case& c) { return c.approx.seed; })
      .def_property_readonly("swarm_size", [](const cr3bp::Case& c) { return c.approx.swarm_size; })
      .def_property_readonly("iterations", [](const cr3bp::Case& c) { return c.approx.iterations; })
      .def_property_readonly("tf_bounds", [](const cr3bp::Case& c) { return c.approx.tf_bounds; })
      .def_property_readonly("nrev_bounds",
                             [](const cr3bp::Case& c) { return c.approx.nrev_bounds; })
      .def_property_readonly("published_indirect_tf",
                             [](const cr3bp::Case& c) {
                               return c.published_indirect
                                          ? std::optional<double>(c.published_indirect->tf)
                                          : std::nullopt;
                             })
      .def_property_readonly("published_approx_tf",
                             [](const cr3bp::Case& c) {
                               return c.published_approx
                                          ? std::optional<double>(c.published_approx->tf)
                                          : std::nullopt;
                             })
      .def("to_toml", &cr3bp::CaseToToml, "The case as a TOML case file.")
      .def("__repr__", [](const cr3bp::Case& c) { return "<lt3b.Case " + c.name + ">"; });
}

// The results of the stages, each with its file's document and its trajectory.
void BindResults(py::module_& m) {
  py::class_<Trajectory>(m,
                         "Trajectory",
                         "Time samples of a path (normalised units): t (N,), state (N, 6) synodic, "
                         "mass (N,) mass fraction, thrust (N, 3) unit direction times throttle.")
      .def_readonly("t", &Trajectory::t)
      .def_readonly("state", &Trajectory::state)
      .def_readonly("mass", &Trajectory::mass)
      .def_readonly("thrust", &Trajectory::thrust)
      .def("__len__", [](const Trajectory& t) { return t.t.size(); });

  const auto field = [](const Json& j, const char* key) { return FromJson(j.at(key)); };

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
      .def_property_readonly("tf",
                             [field](const ApproxResult& r) { return field(r.document, "tf"); })
      .def_property_readonly("n_rev",
                             [field](const ApproxResult& r) { return field(r.document, "n_rev"); })
      .def_property_readonly("m_p",
                             [field](const ApproxResult& r) { return field(r.document, "m_p"); })
      .def_property_readonly(
          "terminal_error",
          [field](const ApproxResult& r) { return field(r.document, "terminal_error"); })
      .def_property_readonly(
          "min_altitude_km",
          [field](const ApproxResult& r) { return field(r.document, "min_altitude_km"); })
      .def_property_readonly(
          "fourier", [field](const ApproxResult& r) { return field(r.document, "fourier"); })
      .def_property_readonly("seed",
                             [field](const ApproxResult& r) { return field(r.document, "seed"); })
      .def_property_readonly(
          "polished", [field](const ApproxResult& r) { return field(r.document, "polished"); })
      .def_property_readonly("arrival", &ArrivalOf<ApproxResult>, kArrivalDoc)
      .def_property_readonly("max_terminal_error",
                             [](const ApproxResult& r) { return r.solution.MaxTerminalError(); })
      .def_readonly(
          "feasible", &ApproxResult::feasible, "terminal errors within tolerance, altitude held")
      .def_readonly("message", &ApproxResult::message)
      .def_readonly("source", &ApproxResult::source)
      .def_property_readonly("trajectory",
                             [](const ApproxResult& r) { return ToPython(r.solution.trajectory); });

  py::class_<indirect::AngleFit>(m, "AngleFit", "Time-weighted angle statistics, degrees.")
      .def_readonly("rms_deg", &indirect::AngleFit::rms_deg)
      .def_readonly("max_deg", &indirect::AngleFit::max_deg)
      .def_readonly("most_deg", &indirect::AngleFit::most_deg);

  py::class_<GuessResult>(m,
                          "CostateGuess",
                          "Initial costates [lr, lv, lm] (synodic, cost multiplier 1) and tf of "
                          "the minimum-time problem: the file of `lt3b guess --out`.")
      .def_static("from_json",
                  &GuessFromJson,
                  py::arg("case"),
                  py::arg("text"),
                  py::arg("source") = "<string>")
      .def("to_json",
           [](const GuessResult& r) {
             if (r.document.is_null())
               throw InputError("the costate estimate failed: it has no file");
             return json_io::Dump(r.document);
           })
      .def_property_readonly(
          "ok",
          [](const GuessResult& r) { return r.guess.status == indirect::EstimateStatus::kSuccess; })
      .def_property_readonly(
          "status",
          [](const GuessResult& r) { return std::string(indirect::ToString(r.guess.status)); })
      .def_property_readonly("message", [](const GuessResult& r) { return r.guess.message; })
      .def_property_readonly(
          "lambda0",
          [](const GuessResult& r) -> Eigen::VectorXd { return r.guess.lambda0; },
          "[lr_x, lr_y, lr_z, lv_x, lv_y, lv_z, lm] at t = 0")
      .def_property_readonly("tf", [](const GuessResult& r) { return r.guess.tf; })
      .def_readonly("n_rev", &GuessResult::n_rev, "revolutions of the approximate solution")
      .def_readonly("source", &GuessResult::source)
      .def_property_readonly("refined", [](const GuessResult& r) { return r.guess.refined; })
      .def_property_readonly("extremal_fit",
                             [](const GuessResult& r) { return r.guess.extremal_fit; })
      .def_property_readonly("path_fit", [](const GuessResult& r) { return r.guess.path_fit; });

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
      .def_property_readonly(
          "converged", [field](const IndirectResult& r) { return field(r.document, "converged"); })
      .def_property_readonly(
          "status", [field](const IndirectResult& r) { return field(r.document, "status"); })
      .def_property_readonly(
          "message", [field](const IndirectResult& r) { return field(r.document, "message"); })
      .def_property_readonly(
          "method", [field](const IndirectResult& r) { return field(r.document, "method"); })
      .def_property_readonly(
          "iterations",
          [field](const IndirectResult& r) { return field(r.document, "iterations"); })
      .def_property_readonly(
          "wall_s", [field](const IndirectResult& r) { return field(r.document, "wall_s"); })
      .def_property_readonly("tf",
                             [field](const IndirectResult& r) { return field(r.document, "tf"); })
      .def_property_readonly("m_p",
                             [field](const IndirectResult& r) { return field(r.document, "m_p"); })
      .def_property_readonly(
          "n_rev", [field](const IndirectResult& r) { return field(r.document, "n_rev"); })
      .def_property_readonly(
          "lambda0", [field](const IndirectResult& r) { return field(r.document, "lambda0"); })
      .def_property_readonly(
          "reintegration",
          [field](const IndirectResult& r) { return field(r.document, "reintegration"); })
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
}

// The stages: scan, verify, approx, guess and shoot, as their subcommands run them.
void BindStages(py::module_& m) {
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
         const std::function<void(const std::string&)>& progress) {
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
        if (progress) {
          options.report = options.progress = [&progress](const std::string& line) {
            py::gil_scoped_acquire acquire;
            progress(line);
          };
        }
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
  m.def("guess",
        &RunGuess,
        py::arg("case"),
        py::arg("approx"),
        py::kw_only(),
        py::arg("refine") = true,
        "The costate estimate from an approximate solution's thrust history: `lt3b guess`. A "
        "failed estimate is a status (ok False), not an exception.");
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
         const std::function<void(const std::string&)>& progress) {
        shooting::PipelineSummary summary;
        return RunShoot(Overridden(c, std::nullopt, min_altitude_km),
                        from,
                        Settings(max_iterations,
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
            Settings(max_iterations, false, continuation, 1, std::nullopt, std::nullopt, arrival),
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

// The integration core: the dynamics and the propagation with event location.
void BindCore(py::module_& m) {
  py::class_<Cr3bpSystem>(m,
                          "Cr3bpSystem",
                          "The CR3BP with thrust (eq. 8): y = [x, y, z, vx, vy, vz, m], thrust "
                          "acceleration u tmax / m along the unit vector alpha (synodic).")
      .def(py::init([](const cr3bp::Case& c) {
             return Cr3bpSystem{c.engine(), c.mu, c.units.lu_km};
           }),
           py::arg("case"))
      .def_readonly("mu", &Cr3bpSystem::mu)
      .def_readonly("engine", &Cr3bpSystem::engine)
      .def(
          "rhs",
          [](const Cr3bpSystem& s,
             const Eigen::VectorXd& y,
             const Eigen::Vector3d& alpha,
             double u) {
            CheckSize(y, 7, "y ([x, y, z, vx, vy, vz, m])");
            Eigen::VectorXd dy(7);
            cr3bp::SynodicDerivative(y.data(), alpha.data(), u, s.engine, s.mu, dy.data());
            return dy;
          },
          py::arg("y"),
          py::arg("alpha") = Eigen::Vector3d::Zero(),
          py::arg("u") = 0.0,
          "dy/dt at y under throttle u in [0, 1] along alpha.")
      .def(
          "jacobi_constant",
          [](const Cr3bpSystem& s, const Eigen::VectorXd& y) {
            CheckSize(y, 6, "y ([x, y, z, vx, vy, vz])");
            return cr3bp::JacobiConstant(y, s.mu);
          },
          py::arg("state"));

  py::class_<MinTime>(m,
                      "MinTimeSystem",
                      "The minimum-time state-costate system (METHOD.md section 2), "
                      "y = [x, y, z, vx, vy, vz, m, lr_x, lr_y, lr_z, lv_x, lv_y, lv_z, lm], under "
                      "the optimal control u = 1, alpha = -lv/|lv| (indirect::MinTimeSystem).")
      .def(py::init([](const cr3bp::Case& c, double lambda0) {
             return MinTime{indirect::MinTimeSystem(c.engine(), c.mu, lambda0), c.units.lu_km};
           }),
           py::arg("case"),
           py::arg("lambda0") = 1.0)
      .def(
          "rhs",
          [](const MinTime& s, const Eigen::VectorXd& y) -> Eigen::VectorXd {
            return s.system.Derivative(StateCostateOf(y));
          },
          py::arg("y"),
          "dy/dt (14,)")
      .def(
          "jacobian",
          [](const MinTime& s, const Eigen::VectorXd& y) -> Eigen::MatrixXd {
            return s.system.Jacobian(StateCostateOf(y));
          },
          py::arg("y"),
          "d(dy/dt)/dy (14, 14)")
      .def(
          "hamiltonian",
          [](const MinTime& s, const Eigen::VectorXd& y) {
            return s.system.Hamiltonian(StateCostateOf(y));
          },
          py::arg("y"),
          "H of eq. 16; 0 along a minimum-time extremal")
      .def(
          "thrust_direction",
          [](const MinTime&, const Eigen::VectorXd& y) -> Eigen::VectorXd {
            return indirect::MinTimeSystem::ThrustDirection(StateCostateOf(y));
          },
          py::arg("y"));

  py::class_<PropagationOutput>(m,
                                "Propagation",
                                "A propagation on the integration core: status (the core's "
                                "outcome), t (N,) and y (N, n) at the accepted steps or at t_eval, "
                                "and the end point.")
      .def_readonly("status", &PropagationOutput::status)
      .def_readonly("message", &PropagationOutput::message)
      .def_readonly("ok", &PropagationOutput::ok)
      .def_readonly("t_end", &PropagationOutput::t_end)
      .def_readonly("y_end", &PropagationOutput::y_end)
      .def_readonly("steps", &PropagationOutput::steps)
      .def_readonly("rejected_steps", &PropagationOutput::rejected_steps)
      .def_readonly("t", &PropagationOutput::t)
      .def_readonly("y", &PropagationOutput::y);

  m.def("propagate",
        &PropagateMinTime,
        py::arg("system"),
        py::arg("y0"),
        py::arg("t1"),
        py::kw_only(),
        py::arg("t0") = 0.0,
        py::arg("t_eval") = py::none(),
        py::arg("rtol") = 1e-12,
        py::arg("atol") = 1e-12,
        py::arg("stepper") = "rkf78",
        "Propagate the state-costate system from y0 at t0 to t1 (cr3bp::Propagate: RKF78 "
        "by default, guard spheres and the propellant check of the case). Failure is the status.");
  m.def("propagate",
        &PropagateCr3bp,
        py::arg("system"),
        py::arg("y0"),
        py::arg("t1"),
        py::kw_only(),
        py::arg("t0") = 0.0,
        py::arg("alpha") = Eigen::Vector3d::Zero(),
        py::arg("u") = 0.0,
        py::arg("t_eval") = py::none(),
        py::arg("rtol") = 1e-12,
        py::arg("atol") = 1e-12,
        py::arg("stepper") = "rkf78",
        "Propagate the CR3BP state and mass from y0 at t0 to t1 under a fixed thrust direction "
        "alpha and throttle u (0: ballistic).");
}

}  // namespace
}  // namespace lt3b::python

PYBIND11_MODULE(_lt3b, m) {
  using namespace lt3b;
  using namespace lt3b::python;
  m.doc() = kModuleDoc;
  // Eigen arguments' defaults are numpy arrays made here: without numpy the import would end in
  // pybind11's bare "initialization failed".
  try {
    py::module_::import("numpy");
  } catch (py::error_already_set& e) {
    throw py::import_error("lt3b needs numpy, which " +
                           py::module_::import("sys").attr("executable").cast<std::string>() +
                           " cannot import (" + e.what() +
                           "); Debian's python3-numpy is for /usr/bin/python3");
  }

  py::register_exception<InputError>(m, "InputError", PyExc_ValueError).attr("__doc__") =
      "Bad input (a case, a file, an argument): the message names the source, the field and what "
      "is allowed, as the command line's one-line error does.";

  BindCase(m);
  BindResults(m);
  BindStages(m);
  BindCore(m);
}
