#include "approx/pagmo_optimizer.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lt3b::approx {
namespace {

using Bounds = std::pair<pagmo::vector_double, pagmo::vector_double>;

// One run: the box pagmo sees, the decision vectors the objective sees, and the record of every
// evaluation in the order pagmo asks for them.
class Run {
 public:
  Run(const Dpso::Problem& problem,
      std::size_t population_size,
      int num_threads,
      const Dpso::Callback& callback)
      : problem_(problem),
        population_size_(population_size),
        num_threads_(num_threads),
        callback_(callback) {
    for (std::size_t j = 0; j < problem.lower.size(); ++j) {
      const bool integer = problem.is_integer[j];
      const double lo = integer ? std::ceil(problem.lower[j]) : problem.lower[j];
      const double hi = integer ? std::floor(problem.upper[j]) : problem.upper[j];
      const double margin = integer ? 0.5 : 0.0;
      box_.push_back({lo, hi, integer});
      bounds_.first.push_back(lo - margin);
      bounds_.second.push_back(hi + margin);
    }
  }

  const Bounds& bounds() const { return bounds_; }

  // pagmo's x for a starting position: clamped to its box (the objective then rounds it).
  pagmo::vector_double Relaxed(const std::vector<double>& position) const {
    pagmo::vector_double x(position.size());
    for (std::size_t j = 0; j < x.size(); ++j) {
      x[j] = std::clamp(position[j], bounds_.first[j], bounds_.second[j]);
    }
    return x;
  }

  // The objective at each of the vectors stored one after another in xs, as one batch; recorded in
  // their order, so the record does not depend on which thread finished first.
  pagmo::vector_double Evaluate(const pagmo::vector_double& xs) {
    const std::size_t n = box_.size();
    std::vector<std::vector<double>> decisions(xs.size() / n, std::vector<double>(n));
    for (std::size_t i = 0; i < decisions.size(); ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const Box& box = box_[j];
        const double x = xs[i * n + j];
        // + 0.0 turns the -0 that rounding gives in (-0.5, 0) into +0.
        decisions[i][j] = std::clamp(box.integer ? std::round(x) + 0.0 : x, box.lo, box.hi);
      }
    }
    std::vector<double> values(decisions.size());
    Dpso::Evaluate(problem_, decisions, num_threads_, &values);
    for (std::size_t i = 0; i < decisions.size(); ++i) Record(std::move(decisions[i]), values[i]);
    return values;
  }

  Dpso::Summary& summary() { return summary_; }

 private:
  struct Box {
    double lo;
    double hi;
    bool integer;
  };

  // Every population_size evaluations end a generation of each of the three algorithms (or the
  // initial population), and close a log entry.
  void Record(std::vector<double> decision, double value) {
    ++summary_.evaluations;
    if (value < summary_.best_value || summary_.best_x.empty()) {
      summary_.best_value = value;
      summary_.best_x = std::move(decision);
    }
    if (summary_.evaluations % static_cast<std::int64_t>(population_size_) != 0) return;
    Dpso::IterationLog entry{static_cast<int>(summary_.log.size()),
                             summary_.best_value,
                             summary_.best_x,
                             summary_.evaluations};
    if (callback_) callback_(entry);
    summary_.log.push_back(std::move(entry));
  }

  const Dpso::Problem& problem_;
  std::size_t population_size_;
  int num_threads_;
  const Dpso::Callback& callback_;
  std::vector<Box> box_;
  Bounds bounds_;
  Dpso::Summary summary_;
};

// The pagmo user-defined problem: one objective, a box, no constraints. pagmo copies the problem
// into the population and the population into the algorithm, so the copies share one Run.
class Udp {
 public:
  Udp() = default;  // pagmo requires it of a problem
  explicit Udp(Run* run) : run_(run) {}
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return run_->Evaluate(x); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& xs) const {
    return run_->Evaluate(xs);
  }
  bool has_batch_fitness() const { return true; }
  Bounds get_bounds() const { return run_->bounds(); }

 private:
  Run* run_ = nullptr;
};

pagmo::algorithm MakeAlgorithm(Optimizer optimizer, unsigned generations, unsigned seed) {
  switch (optimizer) {
    case Optimizer::kPsoGen: {
      pagmo::pso_gen pso(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed);
      pso.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
      return pagmo::algorithm(std::move(pso));
    }
    case Optimizer::kSade:
      return pagmo::algorithm(pagmo::sade(generations, 2u, 1u, 0.0, 0.0, false, seed));
    case Optimizer::kCmaes:
      return pagmo::algorithm(
          pagmo::cmaes(generations, -1.0, -1.0, -1.0, -1.0, 0.5, 0.0, 0.0, false, true, seed));
    case Optimizer::kDpso:
      break;
  }
  throw std::invalid_argument("PagmoMinimize: the optimizer must be pso_gen, sade or cmaes, got " +
                              OptimizerName(optimizer));
}

}  // namespace

Dpso::Summary PagmoMinimize(Optimizer optimizer,
                            const Dpso::Problem& problem,
                            const Dpso::Options& budget,
                            const Dpso::Callback& callback) {
  std::string error;
  if (!budget.IsValid(&error) || !problem.IsValid(&error)) throw std::invalid_argument(error);
  const std::string name = OptimizerName(optimizer);
  if (budget.swarm_size < MinimumPopulation(optimizer)) {
    throw std::invalid_argument("PagmoMinimize: " + name + " needs Dpso::Options::swarm_size >= " +
                                std::to_string(MinimumPopulation(optimizer)) + ", got " +
                                std::to_string(budget.swarm_size));
  }
  const std::size_t m = static_cast<std::size_t>(budget.swarm_size);
  if (problem.initial_positions.size() > m) {
    throw std::invalid_argument(std::string("PagmoMinimize: Dpso::Problem::initial_positions ") +
                                "must have at most Dpso::Options::swarm_size (" +
                                std::to_string(m) + ") entries, got " +
                                std::to_string(problem.initial_positions.size()));
  }
  const auto start = std::chrono::steady_clock::now();
  const int threads = budget.num_threads > 0 ? budget.num_threads : omp_get_max_threads();
  std::mt19937_64 seeder(budget.seed);
  const auto population_seed = static_cast<unsigned>(seeder() >> 32);
  const auto algorithm_seed = static_cast<unsigned>(seeder() >> 32);
  const pagmo::algorithm algorithm =
      MakeAlgorithm(optimizer, static_cast<unsigned>(budget.max_iterations), algorithm_seed);

  Run run(problem, m, threads, callback);
  pagmo::population population(pagmo::problem(Udp(&run)), 0u, population_seed);
  pagmo::vector_double xs;
  std::vector<pagmo::vector_double> initial;
  for (std::size_t i = 0; i < m; ++i) {
    initial.push_back(i < problem.initial_positions.size()
                          ? run.Relaxed(problem.initial_positions[i])
                          : population.random_decision_vector());
    xs.insert(xs.end(), initial.back().begin(), initial.back().end());
  }
  const pagmo::vector_double values = population.get_problem().batch_fitness(xs);
  for (std::size_t i = 0; i < m; ++i) population.push_back(initial[i], {values[i]});
  algorithm.evolve(population);

  Dpso::Summary summary = std::move(run.summary());
  summary.ran = true;
  summary.termination = Dpso::Termination::kMaxIterations;
  summary.iterations = static_cast<int>(summary.log.size()) - 1;
  summary.message = "Ran " + std::to_string(summary.iterations) + " generations of pagmo::" + name;
  if (!std::isfinite(summary.best_value)) {
    summary.message += "; no finite objective value was found";
  }
  summary.seed = budget.seed;
  summary.num_threads = threads;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace lt3b::approx
