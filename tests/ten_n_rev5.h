#ifndef LT3B_TESTS_TEN_N_REV5_H_
#define LT3B_TESTS_TEN_N_REV5_H_

// The start of the fuel tests: 10 N's N_rev 5 family without the altitude bound
// (tests/data/10N_verify_indirect_unconstrained.json), read back and re-integrated by its reader.

#include <string>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "shooting/shooting_solver.h"
#include "shooting/solution_io.h"

namespace lt3b::testing {

struct TenNRev5Extremal {
  cr3bp::Case c;
  shooting::ShootingProblem problem;
  shooting::IndirectSolution solution;
  indirect::Costate lambda = indirect::Costate::Zero();  // solution's lambda0
  double tf = 0.0;                                       // solution's tf, the family's tf_min
  std::string path;
};

inline TenNRev5Extremal TenNRev5() {
  TenNRev5Extremal e;
  e.c = cr3bp::BuiltinCase("10N");
  e.problem = shooting::ShootingProblem::FromCase(e.c);
  e.path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_indirect_unconstrained.json";
  e.solution =
      shooting::IndirectSolutionFromJson(json_io::Parse(ReadFile(e.path), e.path), e.c, e.path)
          .solution;
  e.lambda = e.solution.lambda0;
  e.tf = e.solution.tf;
  return e;
}

}  // namespace lt3b::testing

#endif  // LT3B_TESTS_TEN_N_REV5_H_
