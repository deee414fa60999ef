// The CR3BP stage: the case and what it is made of, the trajectories of every result, the
// dynamics with thrust (eq. 8) and propagate on the integration core (cr3bp::Propagate).

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>

#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/input_error.h"
#include "cr3bp/integrator.h"
#include "python/src/bindings.h"
#include "python/src/propagation.h"

namespace lt3b::python {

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

namespace {

struct Cr3bpSystem {
  cr3bp::Engine engine;
  double mu = 0.0;
  double lu_km = 0.0;
};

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

}  // namespace

void RegisterCr3bp(py::module_& m) {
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

  py::class_<Trajectory>(m,
                         "Trajectory",
                         "Time samples of a path (normalised units): t (N,), state (N, 6) synodic, "
                         "mass (N,) mass fraction, thrust (N, 3) unit direction times throttle.")
      .def_readonly("t", &Trajectory::t)
      .def_readonly("state", &Trajectory::state)
      .def_readonly("mass", &Trajectory::mass)
      .def_readonly("thrust", &Trajectory::thrust)
      .def("__len__", [](const Trajectory& t) { return t.t.size(); });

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

}  // namespace lt3b::python
