#ifndef LT3B_CR3BP_INPUT_ERROR_H_
#define LT3B_CR3BP_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace lt3b {

// Bad input at an edge of the program (case file, solution file, command line). The message names
// the source, the field and what was allowed; app/ prints it as one line and exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical failure at an edge of the program, before any solve (the case's target does not
// correct onto a halo for --arrival halo): app/ prints it as one line and exits with code 1, as
// for a run that does not converge.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lt3b

#endif  // LT3B_CR3BP_INPUT_ERROR_H_
