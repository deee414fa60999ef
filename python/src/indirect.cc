// The indirect stage: the costate estimate (`lt3b guess`) and its file, and the minimum-time
// state-costate system (indirect::MinTimeSystem) with propagate for solvers of one's own.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "cr3bp/input_error.h"
#include "indirect/costate_estimate.h"
#include "indirect/guess_io.h"
#include "indirect/min_time_system.h"
#include "python/src/bindings.h"
#include "python/src/propagation.h"

namespace lt3b::python {
namespace {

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

}  // namespace

void RegisterIndirect(py::module_& m) {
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

  m.def("guess",
        &RunGuess,
        py::arg("case"),
        py::arg("approx"),
        py::kw_only(),
        py::arg("refine") = true,
        "The costate estimate from an approximate solution's thrust history: `lt3b guess`. A "
        "failed estimate is a status (ok False), not an exception.");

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
}

}  // namespace lt3b::python
