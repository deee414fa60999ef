#ifndef LT3B_APPROX_PAGMO_OPTIMIZER_H_
#define LT3B_APPROX_PAGMO_OPTIMIZER_H_

// Built only with -DLT3B_WITH_PAGMO=ON; callers go through approx/optimizer.h's Minimize.

#include "approx/dpso.h"
#include "approx/optimizer.h"

namespace lt3b::approx {

// pagmo2's pso_gen, sade or cmaes on a Dpso::Problem, at the budget of budget.swarm_size
// individuals and budget.max_iterations generations (every one of the three evaluates one
// population per generation, as the DPSO does per iteration), with pagmo's default coefficients
// except:
//   - ftol = xtol = 0 for sade and cmaes: their flatness stops would end a run early, and the
//     DPSO spends its whole budget;
//   - cmaes's force_bounds: its samples are clipped to the box, where the objective is defined.
//
// Integer variables: none of the three keeps a coordinate integral (pagmo's integer dimension is
// honoured only by the algorithms written for it, such as gaco and ihs), so each sees an integer
// variable as the interval [lo - 1/2, hi + 1/2] and the objective sees it rounded to the nearest
// integer and clamped to [lo, hi]. The half unit on either side gives every integer the same
// width; on [lo, hi] the two end values would get half of it. The returned best_x and every log
// entry carry the rounded value, so best_value is the objective at best_x.
//
// The log has one entry per population_size evaluations (the initial population, then each
// generation), with the best point evaluated so far (ties to the earlier evaluation). The initial
// population (random, or Problem::initial_positions) and pso_gen's generations are evaluated as
// batches on budget.num_threads threads (Dpso::Evaluate); sade and cmaes evaluate one individual
// at a time, since pagmo 2.18 gives them no batch evaluation. A run is determined by the seed:
// pagmo takes 32-bit seeds, and the population's and the algorithm's are the first two draws of
// a std::mt19937_64 seeded with budget.seed, so the same seed gives the same log whatever the
// thread count.
//
// Throws std::invalid_argument if an argument is invalid, optimizer is kDpso, swarm_size is below
// MinimumPopulation(optimizer), or there are more initial positions than swarm_size; an exception
// from the objective is rethrown.
Dpso::Summary PagmoMinimize(Optimizer optimizer,
                            const Dpso::Problem& problem,
                            const Dpso::Options& budget,
                            const Dpso::Callback& callback = {});

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_PAGMO_OPTIMIZER_H_
