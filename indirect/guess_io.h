#ifndef LT3B_INDIRECT_GUESS_IO_H_
#define LT3B_INDIRECT_GUESS_IO_H_

// The costate guess file (`lt3b guess --out`, kind "costate_guess"; docs/formats.md,
// "guess.json"): written and read here, so that `lt3b shoot --guess`, the Python module
// and any other indirect solver read the one schema that `lt3b guess` writes.

#include <nlohmann/json.hpp>
#include <string>

#include "cr3bp/case.h"
#include "indirect/costate_estimate.h"

namespace lt3b::indirect {

inline constexpr char kGuessKind[] = "costate_guess";

// The guess file of a successful estimate for case c from an approximate solution with n_rev
// revolutions; source names that solution (a path), options are the estimate's.
nlohmann::json GuessToJson(const CostateGuess& guess,
                           const cr3bp::Case& c,
                           int n_rev,
                           const std::string& source,
                           const EstimateOptions& options);

// What a solver needs from a guess file written for case c. InputError names the file and the
// field of anything missing, malformed or belonging to another case.
struct CostateGuessFile {
  std::string source;  // the approximate solution the guess came from
  int n_rev = 0;       // that solution's revolution count
  double tf = 0.0;
  Costate lambda0 = Costate::Zero();
  AngleFit extremal_fit;  // "fit"
  AngleFit path_fit;
  bool refined = false;

  // The estimate these fields describe (status kSuccess), as a solver takes it.
  CostateGuess ToGuess() const;
};
CostateGuessFile GuessFromJson(const nlohmann::json& j,
                               const cr3bp::Case& c,
                               const std::string& source);

// The "kind" of a parsed file ("" when it has none), for a caller that takes files of several
// kinds and must say which one it was given.
std::string FileKind(const nlohmann::json& j);

}  // namespace lt3b::indirect

#endif  // LT3B_INDIRECT_GUESS_IO_H_
