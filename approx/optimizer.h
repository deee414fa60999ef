#ifndef LT3B_APPROX_OPTIMIZER_H_
#define LT3B_APPROX_OPTIMIZER_H_

#include <optional>
#include <string>

#include "approx/dpso.h"

namespace lt3b::approx {

// The global optimisers that ApproxSolver can run on its objective: the paper's DPSO, always
// built, and three of pagmo2's, built with -DLT3B_WITH_PAGMO=ON (approx/pagmo_optimizer.h). Every
// one of them takes a Dpso::Problem and returns a Dpso::Summary, so the solver treats them alike.
enum class Optimizer {
  kDpso,    // Dpso: mixed-integer global-best PSO, decreasing inertia (approx/dpso.h)
  kPsoGen,  // pagmo::pso_gen: generational PSO, constriction factor, lbest ring of 4
  kSade,    // pagmo::sade: self-adaptive differential evolution (jDE, DE/rand/1/exp)
  kCmaes,   // pagmo::cmaes: covariance matrix adaptation evolution strategy
};

// "dpso", "pso_gen", "sade", "cmaes": the values of --optimizer.
std::string OptimizerName(Optimizer optimizer);
// The optimiser of that name; nullopt for any other text.
std::optional<Optimizer> OptimizerFromName(const std::string& name);
// "dpso, pso_gen, sade, cmaes", for messages.
std::string OptimizerNameList();

// False for pagmo's optimisers in a build without pagmo.
bool IsBuilt(Optimizer optimizer);
// The fewest individuals the optimiser runs with (Dpso::Options::swarm_size): 7 for sade and 5 for
// cmaes, which need that many for their mutation and recombination, 2 otherwise.
int MinimumPopulation(Optimizer optimizer);

// Minimises the problem with the optimiser. The DPSO takes all of options; pagmo's take the same
// budget (swarm_size individuals, max_iterations generations after the initial population, so
// swarm_size * (max_iterations + 1) evaluations), the seed and num_threads, and use their own
// coefficients; only the DPSO asks options.interrupt. Throws std::invalid_argument if an argument
// is invalid, the optimiser is not built or swarm_size is below its MinimumPopulation.
Dpso::Summary Minimize(Optimizer optimizer,
                       const Dpso::Problem& problem,
                       const Dpso::Options& options,
                       const Dpso::Callback& callback = {});

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_OPTIMIZER_H_
