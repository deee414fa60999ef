#ifndef LT3B_PYTHON_SRC_PROPAGATION_H_
#define LT3B_PYTHON_SRC_PROPAGATION_H_

// propagate's common part for the systems of cr3bp.cc and indirect.cc: the keyword arguments
// checked, the run on the integration core without the GIL, and its samples as numpy arrays.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cr3bp/integrator.h"
#include "python/src/bindings.h"

namespace lt3b::python {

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

// The core's options for rtol, atol and the stepper's name; InputError names the keyword.
cr3bp::IntegratorOptions Integration(double rtol, double atol, const std::string& stepper);
// InputError naming what (the argument and its layout) unless y holds n numbers.
void CheckSize(const Eigen::VectorXd& y, Eigen::Index n, const char* what);
// t_eval as it is when it runs strictly monotonically from t0 to t1; else InputError.
std::optional<std::vector<double>> CheckedTimes(const std::optional<std::vector<double>>& t_eval,
                                                double t0,
                                                double t1);

// run(y0, t0, t1, watch) without the GIL, watched at t_eval or at every accepted step.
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

}  // namespace lt3b::python

#endif  // LT3B_PYTHON_SRC_PROPAGATION_H_
