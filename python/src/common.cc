// What the binding files share (bindings.h): trajectories and documents to Python, the GIL
// around the library's callbacks, and the keyword arguments every stage takes.

#include <pybind11/pybind11.h>

#include "cr3bp/halo.h"
#include "cr3bp/input_error.h"
#include "python/src/bindings.h"

namespace lt3b::python {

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

py::object FromJson(const Json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

Json Parse(const std::string& text, const std::string& source) {
  return json_io::Parse(text, source);
}

Progress WithGil(const Progress& progress) {
  if (!progress) return {};
  return [&progress](const std::string& line) {
    py::gil_scoped_acquire acquire;
    progress(line);
  };
}

std::function<bool()> Interruption::Predicate() {
  return [this] {
    if (error_) return true;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) error_.emplace();
    return error_.has_value();
  };
}

cr3bp::Case Overridden(cr3bp::Case c,
                       const std::optional<std::array<long long, 2>>& order,
                       const std::optional<cr3bp::MinAltitude>& min_altitude_km,
                       const std::optional<cr3bp::FourierOrders>& order_cap) {
  // A cap given with the orders is checked against them, as on the command line.
  if (order_cap) c.approx.order_cap.reset();
  if (order) cr3bp::SetFourierOrders(c, *order, "order");
  if (order_cap) cr3bp::SetOrderCap(c, *order_cap, "order_cap");
  if (min_altitude_km) cr3bp::SetMinAltitude(c, *min_altitude_km, "min_altitude_km");
  return c;
}

cr3bp::Arrival CheckedArrival(const std::string& arrival) {
  return cr3bp::ParseArrival(arrival, "arrival");
}

}  // namespace lt3b::python
