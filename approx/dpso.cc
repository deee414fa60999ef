#include "approx/dpso.h"

#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cr3bp/format.h"

// Integer variables. Jin, Cheng, Yan and Zhang, "New discrete method for particle swarm
// optimization and its application in transmission network expansion planning", Electric Power
// Systems Research 77 (2007), is the method METHOD.md cites, but its text was not found in the
// reference corpora available to this project, so this file uses the common form instead: the
// velocity update stays continuous, and after each move an integer coordinate is rounded to the
// nearest integer (halves away from zero) and then clamped to the integers of its range. Positions
// stay exact integers, so the objective, the personal bests and the log only ever see admissible
// points.
//
// That form has a trap that continuous PSO lacks. Once every particle and its personal best share
// the global best's value of an integer coordinate, both pulls on it are exactly zero, the inertia
// term decays below the half unit that rounding needs, and the coordinate never moves again,
// however wrong. On the mixed-integer problem of tests/dpso_test.cc, 30 of 200 seeds froze its
// binary variable at the wrong value this way. Hence Options::integer_mutation_probability: after a
// move an integer coordinate steps to a neighbouring integer with that probability. With 0.01, none
// of the 200 seeds failed. A one-unit step was chosen over a uniform redraw of the whole range
// because it disturbs convergence less: on a 6-D Rastrigin plus 4 integers in [-20, 20] the mean
// best value over 200 seeds was 10.0 with the step and 10.1 (0.01) or 10.5 (0.02) with the redraw,
// against 9.9 without mutation. It looks next door, where a good integer's neighbours usually are;
// jumping between distant basins stays the swarm's job. The global best is never lost to a
// mutation, since it is the best point ever evaluated.

namespace lt3b::approx {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Engine = std::mt19937_64;

// The top 53 bits of one draw, scaled to [0, 1). std::uniform_real_distribution's output is
// implementation-defined, so it would tie a logged run to one standard library; this is not.
double Uniform01(Engine& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

// A rejected value as it was given (shortest round trip), and a size.
std::string Text(double value) { return ShortestDecimal(value); }
std::string Text(std::size_t value) { return std::to_string(value); }

// Messages start from a std::string, never from "literal" + a temporary: g++ 12 at -O3 reports a
// false -Wrestrict inside that operator+ (GCC bug 105329).
std::string Index(std::size_t j) {
  std::string text = "[";
  text += std::to_string(j);
  text += ']';
  return text;
}

bool Fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

// The admissible values of one variable, its velocity limit and whether it is an integer.
struct Box {
  double lo;
  double hi;
  double max_velocity;
  bool integer;
};

std::vector<Box> MakeBoxes(const Dpso::Problem& problem, double max_velocity_fraction) {
  std::vector<Box> boxes;
  boxes.reserve(problem.lower.size());
  for (std::size_t j = 0; j < problem.lower.size(); ++j) {
    Box box;
    box.integer = problem.is_integer[j];
    box.lo = box.integer ? std::ceil(problem.lower[j]) + 0.0 : problem.lower[j];
    box.hi = box.integer ? std::floor(problem.upper[j]) + 0.0 : problem.upper[j];
    box.max_velocity = max_velocity_fraction * (box.hi - box.lo);
    // With rounding, a step below one half never moves an integer coordinate, so a narrow range
    // (a binary variable has 1 * 0.2) would freeze it at its initial value.
    if (box.integer) box.max_velocity = std::max(box.max_velocity, 1.0);
    boxes.push_back(box);
  }
  return boxes;
}

// + 0.0 turns the -0 that rounding gives for x in (-0.5, 0) into +0, so that logs print 0.
double Snap(double x, const Box& box) { return box.integer ? std::round(x) + 0.0 : x; }

double Place(double x, const Box& box) { return std::clamp(Snap(x, box), box.lo, box.hi); }

double RandomPosition(const Box& box, Engine& engine) {
  const double u = Uniform01(engine);
  if (!box.integer) return box.lo + u * (box.hi - box.lo);
  // Every integer of the range equally likely; rounding a uniform real would halve the ends.
  // The min guards the product rounding up to the count in a range wider than 2^52.
  const double count = box.hi - box.lo + 1.0;
  return std::min(box.lo + std::floor(u * count), box.hi);
}

}  // namespace

// Only this runs in parallel. Each thread writes its own slots, and exceptions are carried out of
// the parallel region (where they would terminate the program) and the lowest index is rethrown.
void Dpso::Evaluate(const Problem& problem,
                    const std::vector<std::vector<double>>& positions,
                    int num_threads,
                    std::vector<double>* values) {
  const int n = static_cast<int>(positions.size());
  std::vector<std::exception_ptr> errors(positions.size());
  // No more threads than positions: sade and cmaes (approx/pagmo_optimizer.h) evaluate one
  // position at a time, and a thread with nothing to do still costs the fork and the barrier; on
  // a loaded machine that made sade's swarm 7x slower on 2 threads than on 1 (approx/README.md).
  const int threads = std::clamp(num_threads, 1, std::max(n, 1));
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    try {
      const double f = problem.objective(positions[i]);
      (*values)[i] = std::isfinite(f) ? f : kInf;
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

bool Dpso::Options::IsValid(std::string* error) const {
  const auto in_unit = [](double v) { return v >= 0.0 && v <= 1.0; };  // false for NaN
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const std::string p = "Dpso::Options::";
  if (swarm_size < 2) {
    return Fail(error, p + "swarm_size must be >= 2, got " + std::to_string(swarm_size));
  }
  if (max_iterations < 0) {
    return Fail(error, p + "max_iterations must be >= 0, got " + std::to_string(max_iterations));
  }
  if (!in_unit(inertia_start)) {
    return Fail(error, p + "inertia_start must be in [0, 1], got " + Text(inertia_start));
  }
  if (!in_unit(inertia_end)) {
    return Fail(error, p + "inertia_end must be in [0, 1], got " + Text(inertia_end));
  }
  if (!non_negative(cognitive)) {
    return Fail(error, p + "cognitive must be finite and >= 0, got " + Text(cognitive));
  }
  if (!non_negative(social)) {
    return Fail(error, p + "social must be finite and >= 0, got " + Text(social));
  }
  if (!(max_velocity_fraction > 0.0 && max_velocity_fraction <= 1.0)) {
    return Fail(error,
                p + "max_velocity_fraction must be in (0, 1], got " + Text(max_velocity_fraction));
  }
  if (!in_unit(integer_mutation_probability)) {
    return Fail(error,
                p + "integer_mutation_probability must be in [0, 1], got " +
                    Text(integer_mutation_probability));
  }
  if (stall_iterations < 0) {
    return Fail(error,
                p + "stall_iterations must be >= 0, got " + std::to_string(stall_iterations));
  }
  if (!non_negative(stall_tolerance)) {
    return Fail(error, p + "stall_tolerance must be finite and >= 0, got " + Text(stall_tolerance));
  }
  if (num_threads < 0) {
    return Fail(error, p + "num_threads must be >= 0, got " + std::to_string(num_threads));
  }
  return true;
}

bool Dpso::Problem::IsValid(std::string* error) const {
  const std::string p = "Dpso::Problem::";
  const std::size_t n = lower.size();
  if (n == 0) return Fail(error, p + "lower must not be empty");
  if (upper.size() != n) {
    return Fail(
        error,
        p + "upper must have the size of lower (" + Text(n) + "), got " + Text(upper.size()));
  }
  if (is_integer.size() != n) {
    return Fail(error,
                p + "is_integer must have the size of lower (" + Text(n) + "), got " +
                    Text(is_integer.size()));
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::string jj = Index(j);
    if (!std::isfinite(lower[j])) {
      return Fail(error, p + "lower" + jj + " must be finite, got " + Text(lower[j]));
    }
    if (!std::isfinite(upper[j])) {
      return Fail(error, p + "upper" + jj + " must be finite, got " + Text(upper[j]));
    }
    if (!(lower[j] <= upper[j])) {
      return Fail(error,
                  p + "lower" + jj + " must be <= upper" + jj + " (" + Text(upper[j]) + "), got " +
                      Text(lower[j]));
    }
    if (is_integer[j] && std::ceil(lower[j]) > std::floor(upper[j])) {
      return Fail(error,
                  p + "lower" + jj + " and upper" + jj +
                      " must enclose an integer since is_integer" + jj + " is set, got [" +
                      Text(lower[j]) + ", " + Text(upper[j]) + "]");
    }
  }
  if (!objective) return Fail(error, p + "objective must be set");
  for (std::size_t k = 0; k < initial_positions.size(); ++k) {
    const std::string kk = "initial_positions" + Index(k);
    if (initial_positions[k].size() != n) {
      return Fail(error,
                  p + kk + " must have the size of lower (" + Text(n) + "), got " +
                      Text(initial_positions[k].size()));
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(initial_positions[k][j])) {
        return Fail(error,
                    p + kk + Index(j) + " must be finite, got " + Text(initial_positions[k][j]));
      }
    }
  }
  return true;
}

std::string Dpso::Summary::BriefReport() const {
  if (!ran) return "Dpso: " + message;
  char wall[32];
  const std::to_chars_result result =
      std::to_chars(wall, wall + sizeof wall, wall_s, std::chars_format::fixed, 3);
  return std::string("Dpso: best value ") + Text(best_value) + " after " +
         std::to_string(iterations) + " iterations (" + std::to_string(evaluations) +
         " evaluations, " + std::string(wall, result.ptr) + " s, " + std::to_string(num_threads) +
         " threads, seed " + std::to_string(seed) + "): " + message;
}

Dpso::Summary Dpso::Minimize(const Problem& problem,
                             const Options& options,
                             const Callback& callback) {
  std::string error;
  if (!options.IsValid(&error) || !problem.IsValid(&error)) throw std::invalid_argument(error);
  const std::size_t m = static_cast<std::size_t>(options.swarm_size);
  if (problem.initial_positions.size() > m) {
    throw std::invalid_argument(std::string("Dpso::Problem::initial_positions must have at most ") +
                                "Dpso::Options::swarm_size (" + Text(m) + ") entries, got " +
                                Text(problem.initial_positions.size()));
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Box> boxes = MakeBoxes(problem, options.max_velocity_fraction);
  const std::size_t n = boxes.size();

  Summary summary;
  summary.seed = options.seed;
  summary.num_threads = options.num_threads > 0 ? options.num_threads : omp_get_max_threads();

  // Draw order, fixed: per particle, its position (random particles only), then its velocity; in
  // each iteration, per particle and variable, r1, r2, then for a variable with more than one
  // integer value (if mutation is on) the mutation draw and, if it mutates away from a bound, the
  // direction draw.
  Engine engine(options.seed);
  std::vector<std::vector<double>> x(m, std::vector<double>(n));
  std::vector<std::vector<double>> v(m, std::vector<double>(n));
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      x[i][j] = i < problem.initial_positions.size()
                    ? Place(problem.initial_positions[i][j], boxes[j])
                    : RandomPosition(boxes[j], engine);
    }
    for (std::size_t j = 0; j < n; ++j) {
      v[i][j] = (2.0 * Uniform01(engine) - 1.0) * boxes[j].max_velocity;
    }
  }

  std::vector<double> values(m);
  Evaluate(problem, x, summary.num_threads, &values);
  std::int64_t evaluations = static_cast<std::int64_t>(m);

  std::vector<std::vector<double>> personal_best_x = x;
  std::vector<double> personal_best_value = values;
  // Strict < in index order: ties go to the lower index, whatever thread evaluated what. Starting
  // from +inf, a non-finite value (already mapped to +inf) can never be taken for the best.
  double best_value = kInf;
  std::vector<double> best_x = x[0];
  const auto update_global_best = [&] {
    for (std::size_t i = 0; i < m; ++i) {
      if (personal_best_value[i] < best_value) {
        best_value = personal_best_value[i];
        best_x = personal_best_x[i];
      }
    }
  };
  const auto record = [&](int iteration) {
    IterationLog entry{iteration, best_value, best_x, evaluations};
    if (callback) callback(entry);
    summary.log.push_back(std::move(entry));
  };
  update_global_best();
  record(0);

  summary.termination = Termination::kMaxIterations;
  const auto interrupted = [&] {
    if (!options.interrupt || !options.interrupt()) return false;
    summary.termination = Termination::kInterrupted;
    return true;
  };
  double stall_reference = best_value;
  int stalled_for = 0;
  int iteration = 0;
  while (iteration < options.max_iterations && !interrupted()) {
    ++iteration;
    const double progress = options.max_iterations > 1
                                ? static_cast<double>(iteration - 1) / (options.max_iterations - 1)
                                : 0.0;
    const double inertia =
        options.inertia_start + (options.inertia_end - options.inertia_start) * progress;
    // Synchronous PSO: every particle moves towards the global best of the previous iteration,
    // which is what lets the whole swarm be evaluated at once.
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const Box& box = boxes[j];
        const double r1 = Uniform01(engine);
        const double r2 = Uniform01(engine);
        double vij = inertia * v[i][j] +
                     options.cognitive * r1 * (personal_best_x[i][j] - x[i][j]) +
                     options.social * r2 * (best_x[j] - x[i][j]);
        vij = std::clamp(vij, -box.max_velocity, box.max_velocity);
        const double target = Snap(x[i][j] + vij, box);
        x[i][j] = std::clamp(target, box.lo, box.hi);
        // Absorbing wall: a particle that hits a bound stops there in that coordinate. Optima of
        // penalised objectives often sit on a bound (a time or coefficient limit). A reflecting
        // wall would throw the particle back across the box at speed, away from the evaluations
        // that should refine that bound; keeping the velocity would let inertia press it into the
        // wall for nothing. The pulls of p and g restart it if the optimum is not on the bound.
        v[i][j] = target == x[i][j] ? vij : 0.0;
        if (box.integer && box.hi > box.lo && options.integer_mutation_probability > 0.0 &&
            Uniform01(engine) < options.integer_mutation_probability) {
          // Inward at a bound, where the outward step would be clamped away and wasted.
          const bool up = x[i][j] == box.lo || (x[i][j] != box.hi && Uniform01(engine) < 0.5);
          x[i][j] += up ? 1.0 : -1.0;
        }
      }
    }
    Evaluate(problem, x, summary.num_threads, &values);
    evaluations += static_cast<std::int64_t>(m);
    for (std::size_t i = 0; i < m; ++i) {
      if (values[i] < personal_best_value[i]) {
        personal_best_value[i] = values[i];
        personal_best_x[i] = x[i];
      }
    }
    update_global_best();
    record(iteration);

    // Measured against the value at the last counted improvement, not the previous iteration, so
    // that a creep of many tiny gains still counts as a stall. inf - inf is NaN: not a gain.
    if (stall_reference - best_value > options.stall_tolerance) {
      stall_reference = best_value;
      stalled_for = 0;
    } else if (options.stall_iterations > 0 && ++stalled_for >= options.stall_iterations) {
      summary.termination = Termination::kStalled;
      break;
    }
  }

  summary.ran = true;
  if (summary.termination == Termination::kInterrupted) {
    summary.message =
        "Interrupted by the caller after " + std::to_string(iteration) + " iterations (interrupt)";
  } else if (summary.termination == Termination::kStalled) {
    summary.message = std::string("Stalled: the best value did not improve by more than ") +
                      Text(options.stall_tolerance) + " in " +
                      std::to_string(options.stall_iterations) + " iterations (stall_iterations)";
  } else {
    summary.message =
        std::string("Reached max_iterations (") + std::to_string(options.max_iterations) + ")";
  }
  if (!std::isfinite(best_value)) summary.message += "; no finite objective value was found";
  summary.best_x = std::move(best_x);
  summary.best_value = best_value;
  summary.iterations = iteration;
  summary.evaluations = evaluations;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace lt3b::approx
