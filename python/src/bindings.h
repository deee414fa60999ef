#ifndef LT3B_PYTHON_SRC_BINDINGS_H_
#define LT3B_PYTHON_SRC_BINDINGS_H_

// What the binding files of the module lt3b share (python/README.md): the result objects, which
// hold their file's JSON document as the C++ writer wrote it or the C++ reader checked it, their
// trajectories as numpy arrays, the GIL's handling around long calls, and one registration
// function per stage, called in order by module.cc (a class is registered before the functions
// whose signatures name it).

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "approx/approx_solver.h"
#include "cr3bp/case.h"
#include "cr3bp/json_io.h"
#include "cr3bp/trajectory.h"
#include "indirect/costate_estimate.h"
#include "shooting/shoot_pipeline.h"

namespace lt3b::python {

namespace py = pybind11;
using json_io::Json;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// ---- trajectories ----

struct Trajectory {
  Eigen::VectorXd t;
  RowMatrix state;  // N x 6
  Eigen::VectorXd mass;
  RowMatrix thrust;  // N x 3, unit direction times throttle
};
Trajectory ToPython(const cr3bp::Trajectory& trajectory);

// ---- results: a file's document and a trajectory ----

// The document as a Python object (numbers, strings, lists, dicts, None).
py::object FromJson(const Json& j);
// The document's value at key; InputError-free: the writers always write the key.
inline py::object Field(const Json& j, const char* key) { return FromJson(j.at(key)); }

// A result file's "arrival" as a dict; None for files written before arrivals existed.
template <typename Result>
py::object ArrivalOf(const Result& r) {
  return r.document.contains("arrival") ? FromJson(r.document.at("arrival")) : py::none();
}
inline constexpr const char* kArrivalDoc =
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

Json Parse(const std::string& text, const std::string& source);
// The approximate solution file's text for case c, re-integrated, and judged at its own orders.
ApproxResult ApproxFromJson(const cr3bp::Case& c,
                            const std::string& text,
                            const std::string& source);

// ---- the stages' common arguments ----

using Progress = std::function<void(const std::string&)>;
// progress called with the GIL taken, for a library that calls it from a released GIL; empty for
// an empty one. It refers to progress, which must outlive it (the binding's own argument).
Progress WithGil(const Progress& progress);

// Ctrl-C during a call that runs without the GIL. Python runs its signal handlers only when it
// holds the GIL, so the library asks this between swarm iterations and continuation steps
// (Dpso::Options::interrupt, PipelineOptions::interrupt): it takes the GIL for
// PyErr_CheckSignals alone, and a handler's exception (KeyboardInterrupt) is fetched, which
// clears it so that the progress lines can still call Python, and raised when the call returns.
class Interruption {
 public:
  std::function<bool()> Predicate();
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
                       const std::optional<cr3bp::FourierOrders>& order_cap = std::nullopt);

// The arrival keyword's value parsed (cr3bp::ParseArrival) with the keyword's name, before a stage
// runs.
cr3bp::Arrival CheckedArrival(const std::string& arrival);

// The swarm and polish of `lt3b approx` for c with seed (the case's when unset) and settings
// (settings.arrival parsed by CheckedArrival first, so that a bad value names the keyword).
ApproxResult RunApprox(cr3bp::Case c,
                       std::optional<std::uint64_t> seed,
                       const approx::ApproxSettings& settings,
                       const Progress& progress);

// The shooting pipeline from a costate guess (`lt3b shoot --guess`) or from an approximate
// solution's thrust history (`lt3b shoot --from`).
using GuessOrApprox = std::variant<const GuessResult*, const ApproxResult*>;
IndirectResult RunShoot(const cr3bp::Case& c,
                        const GuessOrApprox& from,
                        const shooting::ShootSettings& settings,
                        const Progress& progress,
                        shooting::PipelineSummary* summary);
// The settings of shoot's keyword arguments.
shooting::ShootSettings ShootSettingsOf(int max_iterations,
                                        bool dogleg,
                                        bool continuation,
                                        int segments,
                                        std::optional<double> solve_tolerance,
                                        std::optional<double> check_tolerance,
                                        const std::string& arrival);

// ---- registration, in module.cc's order ----

void RegisterCr3bp(py::module_& m);       // Case and its parts, Trajectory, Cr3bpSystem, propagate
void RegisterHalo(py::module_& m);        // HaloResult, halo
void RegisterApprox(py::module_& m);      // ApproxResult, approx
void RegisterIndirect(py::module_& m);    // CostateGuess, guess, MinTimeSystem, propagate
void RegisterShooting(py::module_& m);    // IndirectResult, shoot
void RegisterValidation(py::module_& m);  // VerifyResult, verify, ScanResult, scan, fuel
void RegisterExport(py::module_& m);      // OemExport, export, EphemerisResult, ephemeris
void RegisterLadder(py::module_& m);      // LadderResult, ladder

}  // namespace lt3b::python

#endif  // LT3B_PYTHON_SRC_BINDINGS_H_
