#include "approx/optimizer.h"

#include <array>
#include <stdexcept>

#ifdef LT3B_WITH_PAGMO
#include "approx/pagmo_optimizer.h"
#endif

namespace lt3b::approx {
namespace {

constexpr std::array<Optimizer, 4> kAll = {
    Optimizer::kDpso, Optimizer::kPsoGen, Optimizer::kSade, Optimizer::kCmaes};

}  // namespace

std::string OptimizerName(Optimizer optimizer) {
  switch (optimizer) {
    case Optimizer::kDpso:
      return "dpso";
    case Optimizer::kPsoGen:
      return "pso_gen";
    case Optimizer::kSade:
      return "sade";
    case Optimizer::kCmaes:
      return "cmaes";
  }
  throw std::invalid_argument("OptimizerName: not an Optimizer");
}

std::optional<Optimizer> OptimizerFromName(const std::string& name) {
  for (Optimizer o : kAll) {
    if (OptimizerName(o) == name) return o;
  }
  return std::nullopt;
}

std::string OptimizerNameList() {
  std::string list;
  for (Optimizer o : kAll) list += (list.empty() ? "" : ", ") + OptimizerName(o);
  return list;
}

bool IsBuilt(Optimizer optimizer) {
#ifdef LT3B_WITH_PAGMO
  (void)optimizer;
  return true;
#else
  return optimizer == Optimizer::kDpso;
#endif
}

int MinimumPopulation(Optimizer optimizer) {
  switch (optimizer) {
    case Optimizer::kSade:
      return 7;
    case Optimizer::kCmaes:
      return 5;
    case Optimizer::kDpso:
    case Optimizer::kPsoGen:
      return 2;
  }
  throw std::invalid_argument("MinimumPopulation: not an Optimizer");
}

Dpso::Summary Minimize(Optimizer optimizer,
                       const Dpso::Problem& problem,
                       const Dpso::Options& options,
                       const Dpso::Callback& callback) {
  if (optimizer == Optimizer::kDpso) return Dpso::Minimize(problem, options, callback);
#ifdef LT3B_WITH_PAGMO
  return PagmoMinimize(optimizer, problem, options, callback);
#else
  throw std::invalid_argument("the optimizer " + OptimizerName(optimizer) +
                              " needs pagmo, and this build has none (configure with "
                              "-DLT3B_WITH_PAGMO=ON)");
#endif
}

}  // namespace lt3b::approx
