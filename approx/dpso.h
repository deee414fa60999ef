#ifndef LT3B_APPROX_DPSO_H_
#define LT3B_APPROX_DPSO_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace lt3b::approx {

// A mixed-integer particle swarm optimiser that knows bounds, an integer mask and an objective, and
// nothing of trajectories. Global-best PSO (Kennedy and Eberhart 1995) with a linearly decreasing
// inertia weight (Shi and Eberhart 1998), velocity clamping, absorbing walls, integer variables
// rounded to the nearest integer after each move, and a rare one-unit mutation of integer
// coordinates (see dpso.cc for the choices and their reasons).
//
// Reproducible: with the same Problem and Options (seed included) and a deterministic objective,
// the Summary's log, best_x and best_value are bit-identical whatever num_threads, because only the
// objective evaluations run in parallel and every random number is drawn serially in a fixed order.
//
// Usage:
//   Dpso::Problem problem;
//   problem.lower = {-5, 0};
//   problem.upper = {5, 10};
//   problem.is_integer = {false, true};
//   problem.objective = [](const std::vector<double>& x) { return ...; };
//   const Dpso::Summary summary = Dpso::Minimize(problem, Dpso::Options{});
//   std::cout << summary.BriefReport() << "\n";
class Dpso {
 public:
  struct Options {
    // Number of particles; each iteration evaluates the objective once per particle.
    int swarm_size = 40;
    // Move-and-evaluate iterations after the evaluation of the initial swarm (iteration 0);
    // 0 evaluates the initial swarm only.
    int max_iterations = 300;
    // Inertia weight w in v <- w v + c1 r1 (p - x) + c2 r2 (g - x), decreasing linearly from
    // inertia_start at iteration 1 to inertia_end at iteration max_iterations: a heavy swarm
    // explores first, a light one converges last.
    double inertia_start = 0.9;
    double inertia_end = 0.4;
    // c1: the pull of each particle towards its own best position p.
    double cognitive = 2.0;
    // c2: the pull of each particle towards the swarm's best position g.
    double social = 2.0;
    // Each velocity component is clamped to +-max_velocity_fraction * (upper - lower), and for an
    // integer variable to at least +-1, so that a one-unit step stays possible in a narrow range.
    double max_velocity_fraction = 0.2;
    // After each move, each integer coordinate of each particle steps to a neighbouring integer
    // with this probability. Without it a swarm whose particles all share an integer value freezes
    // that coordinate for good (see dpso.cc); 0 gives the plain method.
    double integer_mutation_probability = 0.01;
    // Stop once stall_iterations consecutive iterations have not lowered the best value by more
    // than stall_tolerance below its value at the last such improvement; 0 = never stop early.
    int stall_iterations = 0;
    double stall_tolerance = 0.0;
    // Seed of the std::mt19937_64 that draws every random number; recorded in the Summary.
    std::uint64_t seed = 1;
    // Threads that evaluate the objective; 0 = the OpenMP default (omp_get_max_threads()).
    int num_threads = 0;
    // The caller's cancellation (the Python module's Ctrl-C), asked serially after each log
    // entry, iteration 0 included: true ends the run there with the best point so far
    // (Termination::kInterrupted). It draws no random number, so a run it lets finish is the
    // same run. None by default.
    std::function<bool()> interrupt;

    // True if every field is in range; otherwise false, and *error names the field, the bad value
    // and the allowed range, e.g. "Dpso::Options::swarm_size must be >= 2, got 1".
    bool IsValid(std::string* error) const;
  };

  struct Problem {
    // The box. A continuous variable takes any value in [lower, upper]; an integer variable takes
    // the integer values in [lower, upper], of which there must be at least one.
    std::vector<double> lower;
    std::vector<double> upper;
    std::vector<bool> is_integer;
    // Called concurrently from several threads, so it must be thread-safe; it must also be
    // deterministic for runs to be reproducible. A non-finite value (NaN, +-inf) counts as +inf.
    // An exception thrown here is rethrown by Minimize.
    std::function<double(const std::vector<double>&)> objective;
    // Optional, at most swarm_size entries: particle k starts at initial_positions[k] (clamped to
    // the box, integer coordinates rounded); the other particles start at random.
    std::vector<std::vector<double>> initial_positions;

    // True if the sizes agree, the bounds are finite and ordered, every integer variable has an
    // integer in its range, the objective is set and the initial positions are finite vectors of
    // the right size; otherwise false with a message in *error.
    bool IsValid(std::string* error) const;
  };

  // The state after one iteration; iteration 0 is the evaluated initial swarm.
  struct IterationLog {
    int iteration = 0;
    // The best value so far and where it was found.
    double best_value = std::numeric_limits<double>::infinity();
    std::vector<double> best_x;
    // Objective evaluations so far: swarm_size * (iteration + 1).
    std::int64_t evaluations = 0;
  };

  enum class Termination {
    kNotRun,         // Minimize was not called.
    kMaxIterations,  // Ran Options::max_iterations iterations.
    kStalled,        // The best value stalled for Options::stall_iterations iterations.
    kInterrupted,    // Options::interrupt returned true.
  };

  struct Summary {
    bool ran = false;
    Termination termination = Termination::kNotRun;
    // Why the run stopped, and whether no finite objective value was ever seen.
    std::string message = "Minimize was not called";
    // The best point found and its value; if every evaluation was non-finite, +inf and particle
    // 0's starting point.
    std::vector<double> best_x;
    double best_value = std::numeric_limits<double>::infinity();
    // Iterations after iteration 0, and objective evaluations: swarm_size * (iterations + 1).
    int iterations = 0;
    std::int64_t evaluations = 0;
    double wall_s = 0.0;
    std::uint64_t seed = 0;
    // Threads actually used for the evaluations (Options::num_threads resolved).
    int num_threads = 0;
    // One entry per iteration, iteration 0 first, so log.size() == iterations + 1.
    std::vector<IterationLog> log;

    // One line: best value, iterations, evaluations, time, threads, seed and message.
    std::string BriefReport() const;
  };

  // Called once per log entry, serially and in iteration order, e.g. for progress output.
  using Callback = std::function<void(const IterationLog&)>;

  // The objective at every position into (*values)[i] (sized by the caller), on num_threads
  // threads (at most one per position), a non-finite value as +inf; an exception from the objective
  // is rethrown, the one of the lowest index. Each iteration of Minimize is one call; other
  // optimisers of a Problem (approx/optimizer.h) evaluate through it too, so that they treat the
  // objective alike.
  static void Evaluate(const Problem& problem,
                       const std::vector<std::vector<double>>& positions,
                       int num_threads,
                       std::vector<double>* values);

  // Throws std::invalid_argument with the IsValid message if options or problem is invalid, or if
  // problem has more initial positions than options.swarm_size.
  static Summary Minimize(const Problem& problem,
                          const Options& options,
                          const Callback& callback = {});
};

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_DPSO_H_
