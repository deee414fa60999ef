// The Python module lt3b: the C++ stages exposed as they are (python/README.md), one file of
// bindings per stage (bindings.h). Results are the project's files: each result object holds
// its file's JSON document, written by the C++ writer or checked by the C++ reader, and its
// trajectory re-integrated by the C++ code; the fields it offers are read from that document, so
// that a result from Python and the file of the command line are one thing. Nothing here decides
// anything the C++ API does not.

#include <pybind11/pybind11.h>

#include <string>

#include "cr3bp/input_error.h"
#include "python/src/bindings.h"

namespace lt3b::python {
namespace {

constexpr char kModuleDoc[] = R"doc(
lt3b: low-thrust minimum-time transfers in the Earth-Moon CR3BP (GTO to L1 halo).

The C++ stages of the command line, exposed as they are: halo (a periodic halo orbit, the
target's or Richardson's, corrected), approx (Fourier/DPSO approximate
solution), guess (costate estimate), shoot (Ceres shooting of the minimum-time extremal), verify
(both, beside the published values), scan (one extremal per revolution count), fuel (minimum
fuel at a fixed tf), ladder (the families over a range of thrust levels), ephemeris (an
extremal re-converged in the Earth-Moon-Sun model at an epoch) and export (a CCSDS OEM of a
solution at an epoch), with the dynamics for your own solvers (the CR3BP and minimum-time
state-costate right-hand sides, the Jacobian, and propagate on the project's integration core).
Normalised CR3BP units throughout: LU, TU, mass fraction.

Every result holds its file's JSON document (to_json() gives the bytes `lt3b ... --out` writes,
from_json() reads such a file with the command line's checks) and its trajectory as numpy
arrays. Bad input raises lt3b.InputError (a ValueError) with the command line's one-line
message; numerical failure is a status on the result, never an exception.
)doc";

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

  RegisterCr3bp(m);
  RegisterHalo(m);
  RegisterApprox(m);
  RegisterIndirect(m);
  RegisterShooting(m);
  RegisterValidation(m);
  RegisterExport(m);
  RegisterLadder(m);
}
