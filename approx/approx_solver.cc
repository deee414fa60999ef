#include "approx/approx_solver.h"

#include <omp.h>

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>

#include "cr3bp/dynamics.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"

namespace lt3b::approx {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double MaxAbs(const TerminalVector& e) {
  double m = 0.0;
  for (double v : e) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

double ApproxSolution::MaxTerminalError() const { return MaxAbs(terminal_error); }

ApproxSolver::Options ApproxSolver::Options::FromCase(const cr3bp::Case& c) {
  Options o;
  o.order_delta = c.approx.order_delta;
  o.order_phi = c.approx.order_phi;
  o.order_cap = c.approx.order_cap;
  o.elevation_min_gain = c.approx.elevation_min_gain;
  o.dpso.swarm_size = c.approx.swarm_size;
  o.dpso.max_iterations = c.approx.iterations;
  o.dpso.seed = c.approx.seed;
  return o;
}

ApproxSolver::Options ApproxSettings::ToOptions(const cr3bp::Case& c) const {
  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.fixed_nrev = nrev;
  options.polish = polish;
  options.dpso.num_threads = threads;
  options.optimizer = optimizer;
  if (options.dpso.swarm_size < MinimumPopulation(optimizer)) {
    throw InputError(optimizer_field + " " + OptimizerName(optimizer) +
                     " needs a population of at least " +
                     std::to_string(MinimumPopulation(optimizer)) +
                     ", but the case's swarm_size is " + std::to_string(options.dpso.swarm_size));
  }
  options.arrival = cr3bp::ResolveArrival(c, arrival, arrival_field);
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  return options;
}

bool ApproxSolver::Options::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "ApproxSolver::Options::" + message;
    return false;
  };
  // An input guard, the bound the CLI and the case files state: more terms polish ever more slowly
  // (approx/README.md, "Known limits"); the propagator itself sizes its buffers by the law.
  constexpr int kMaxOrder = cr3bp::kMaxFourierOrder;
  if (order_delta < 0 || order_delta > kMaxOrder) {
    return fail(Format("order_delta must be in [0, %d], got %d", kMaxOrder, order_delta));
  }
  if (order_phi < 0 || order_phi > kMaxOrder) {
    return fail(Format("order_phi must be in [0, %d], got %d", kMaxOrder, order_phi));
  }
  if (order_cap) {
    const std::array<int, 2>& cap = *order_cap;
    if (cap[0] < order_delta || cap[1] < order_phi || cap[0] > kMaxOrder || cap[1] > kMaxOrder) {
      return fail(
          Format("order_cap must be at least (order_delta, order_phi) = (%d, %d) and at "
                 "most %d in each entry, got (%d, %d)",
                 order_delta,
                 order_phi,
                 kMaxOrder,
                 cap[0],
                 cap[1]));
    }
  }
  if (!(elevation_min_gain >= 0.0 && elevation_min_gain < 1.0)) {
    return fail("elevation_min_gain must be in [0, 1)");
  }
  if (fixed_nrev && *fixed_nrev < 0) {
    return fail("fixed_nrev must be >= 0, got " + std::to_string(*fixed_nrev));
  }
  if (!swarm_propagation.IsValid(error) || !polish_propagation.IsValid(error) ||
      !sensitivity_propagation.IsValid(error)) {
    return false;
  }
  if (!dpso.IsValid(error)) return false;
  if (dpso.swarm_size < MinimumPopulation(optimizer)) {
    return fail("dpso.swarm_size must be >= " + std::to_string(MinimumPopulation(optimizer)) +
                " for the optimizer " + OptimizerName(optimizer) + ", got " +
                std::to_string(dpso.swarm_size));
  }
  if (!IsBuilt(optimizer)) {
    return fail("optimizer " + OptimizerName(optimizer) +
                " needs pagmo, and this build has none (configure with -DLT3B_WITH_PAGMO=ON)");
  }
  if (!(failure_penalty > 0.0)) return fail("failure_penalty must be > 0");
  if (!polisher.IsValid(error)) return false;
  if (!elevation_polisher.IsValid(error)) return false;
  if (screening_steps < 0) return fail("screening_steps must be >= 0");
  if (swarm_steps_per_revolution < 0) return fail("swarm_steps_per_revolution must be >= 0");
  if (!(feasibility_tolerance >= polisher.newton_tolerance)) {
    return fail("feasibility_tolerance must be >= polisher.newton_tolerance");
  }
  return true;
}

Polisher::Options ElevationPolisherOptions() {
  Polisher::Options o;
  o.quasi_newton = true;
  o.hessian_refresh = 20;
  o.stall_tolerance = 5e-4;
  return o;
}

std::array<int, 2> RaisedOrders(int order_delta, int order_phi, const std::array<int, 2>& cap) {
  const auto raise = [](int order, int limit) {
    const int raised = std::max(order + 1, static_cast<int>(std::ceil(kElevationFactor * order)));
    return std::min(std::max(order, limit), raised);
  };
  return {raise(order_delta, cap[0]), raise(order_phi, cap[1])};
}

std::string_view ToString(ApproxSolver::Termination termination) {
  switch (termination) {
    case ApproxSolver::Termination::kNotRun:
      return "not run: neither Solve nor Polish was called";
    case ApproxSolver::Termination::kFeasible:
      return "feasible: terminal state met, altitude held";
    case ApproxSolver::Termination::kInfeasible:
      return "infeasible: a terminal error or the altitude bound not met";
    case ApproxSolver::Termination::kSwarmOnly:
      return "swarm only: terminal state within the swarm's tolerances at best";
    case ApproxSolver::Termination::kInterrupted:
      return "interrupted: the swarm's best point so far, not polished";
  }
  return "unknown";
}

std::string ApproxSolver::Summary::BriefReport() const {
  std::string report(ToString(termination));
  if (polish.stop != Polisher::Stop::kNotRun) {
    report += Format("; polish: %d descent steps, %s",
                     polish.descent_steps,
                     std::string(ToString(polish.stop)).c_str());
  }
  return report;
}

std::string ApproxSolver::Summary::FullReport() const {
  std::string report(ToString(termination));
  // The penalty is J - tf: 0 exactly when the swarm's point is within the case's tolerances. A
  // polish of a given law (ApproxSolver::Polish alone) has no swarm to report.
  if (swarm.evaluations > 0) {
    report += Format(
        "\n  swarm (%s): N_rev %d, tf %.6f TU, penalty %.3e, max terminal error %.3e, "
        "%lld evaluations, %.1f s",
        OptimizerName(optimizer).c_str(),
        swarm_nrev,
        swarm_tf,
        swarm.best_value - swarm_tf,
        MaxAbs(swarm_terminal_error),
        static_cast<long long>(swarm.evaluations),
        swarm.wall_s);
  }
  for (const Screened& s : screening) {
    report +=
        Format("\n  screening: N_rev %d, swarm J %.4f, tf %.6f", s.n_rev, s.swarm_value, s.tf);
  }
  for (const Level& level : levels) {
    report += Format(
        "\n  polish at orders (%d, %d): tf %.6f, %d Newton iterations, %d descent steps, %d "
        "linearisations, projected gradient %.2e, %.1f s (%s)",
        level.order_delta,
        level.order_phi,
        level.tf,
        level.report.newton_iterations,
        level.report.descent_steps,
        level.report.linearizations,
        level.report.projected_gradient,
        level.wall_s,
        std::string(ToString(level.report.stop)).c_str());
  }
  if (levels.size() > 1) report += Format("\n  polish in all: %.1f s", polish_wall_s);
  return report;
}

ApproxSolver::ApproxSolver(const cr3bp::Case& c, const Options& options)
    : case_(c),
      options_(options),
      swarm_propagator_(c.engine(), c.mu, c.units.lu_km, options.swarm_propagation),
      polish_propagator_(c.engine(), c.mu, c.units.lu_km, options.polish_propagation),
      sensitivity_propagator_(c.engine(), c.mu, c.units.lu_km, options.sensitivity_propagation),
      bounds_(ResolveSearchBounds(c)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  initial_.head<6>() = cr3bp::SynodicToPolar(c.initial, c.mu);
  initial_[6] = 1.0;
  target_.head<6>() = cr3bp::SynodicToPolar(c.target, c.mu);
  target_[1] =
      std::fmod(target_[1] + cr3bp::kTwoPi, cr3bp::kTwoPi);  // thE_f in [0, 2 pi), METHOD.md §3.3
  target_[6] = 0.0;
}

FourierLaw ApproxSolver::LawOf(const double* coefficients) const {
  FourierLaw law(options_.order_delta, options_.order_phi);
  law.SetCoefficients(coefficients);
  return law;
}

std::optional<double> ApproxSolver::TauOf(const std::vector<double>& decision) const {
  if (!options_.arrival) return std::nullopt;
  return decision.back();
}

std::optional<double> ApproxSolver::PhaseOrTarget(std::optional<double> tau) const {
  if (!options_.arrival) return std::nullopt;
  return tau ? *tau : options_.arrival->target_tau;
}

TerminalVector ApproxSolver::TerminalError(const PolarState& final_state,
                                           int n_rev,
                                           std::optional<double> tau,
                                           Eigen::MatrixXd* jacobian) const {
  cr3bp::Vector6 target = target_.head<6>();
  if (options_.arrival) {
    if (!tau) throw std::invalid_argument("ApproxSolver::TerminalError: the free phase needs tau");
    const std::optional<cr3bp::Vector6> x = options_.arrival->orbit.StateAt(*tau);
    if (!x) {
      TerminalVector unreachable;
      unreachable.fill(std::numeric_limits<double>::infinity());
      if (jacobian != nullptr) jacobian->setZero(6, 1);
      return unreachable;
    }
    // The branch of the fixed target's angle: along the halo the angle stays within a few
    // degrees of it, so N_rev keeps its meaning for every phase.
    target = cr3bp::SynodicToPolar(*x, case_.mu, target_[1]);
    if (jacobian != nullptr) {
      // X_h moves with the ballistic field, dX_h/dtau = f(X_h), and the polar target with it
      // through the inverse of d synodic / d polar.
      *jacobian = -cr3bp::PolarToSynodicJacobian(target).partialPivLu().solve(
          cr3bp::BallisticDerivative(*x, case_.mu));
    }
  }
  TerminalVector e;
  for (int i = 0; i < 6; ++i) e[i] = final_state[i] - target[i];
  e[1] -= cr3bp::kTwoPi * n_rev;
  return e;
}

ApproxSolver::Penalty ApproxSolver::PenaltyOf(const std::vector<double>& decision) const {
  const double tf = decision[1];
  const auto failed = [&](double worst_tf) {
    return Penalty{.value = worst_tf + options_.failure_penalty,
                   .worst_violation = std::numeric_limits<double>::infinity()};
  };
  // No transfer time or no revolution count: rejected like a failed propagation, at the box's
  // longest tf so that it never ranks above one (tf + failure_penalty would be NaN, or would win
  // for tf <= 0).
  if (!std::isfinite(decision[0]) || !std::isfinite(tf) || !(tf > 0.0)) {
    return failed(bounds_.tf[1]);
  }
  const int n_rev = static_cast<int>(std::lround(decision[0]));
  const FourierLaw law = LawOf(decision.data() + 2);
  const PolarPropagation prop = options_.swarm_steps_per_revolution > 0
                                    ? swarm_propagator_.PropagateRegularized(
                                          law, tf, initial_, options_.swarm_steps_per_revolution)
                                    : swarm_propagator_.Propagate(law, tf, initial_, false);
  if (prop.status != PropagationStatus::kReachedEnd) return failed(tf);
  Penalty penalty;
  penalty.finished = true;
  // Eq. 32 for |e_i| <= zeta_i: a dead zone, then the violation relative to the tolerance.
  const TerminalVector e = TerminalError(prop.final_state, n_rev, TauOf(decision));
  if (!std::isfinite(MaxAbs(e))) return failed(tf);
  double sum = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double v = std::max(std::abs(e[i]) / case_.approx.tolerance[i] - 1.0, 0.0);
    sum += v;
    penalty.worst_violation = std::max(penalty.worst_violation, v);
  }
  if (case_.approx.min_altitude_km) {
    const double required = *case_.approx.min_altitude_km;
    const double altitude = prop.min_earth_distance * case_.units.lu_km - cr3bp::kEarthRadiusKm;
    // Relative to the required altitude, or to the Earth's radius when the requirement is zero.
    const double scale = required > 0.0 ? required : cr3bp::kEarthRadiusKm;
    const double v = std::max((required - altitude) / scale, 0.0);
    sum += v;
    penalty.worst_violation = std::max(penalty.worst_violation, v);
  }
  penalty.value = tf + sum;
  return penalty;
}

double ApproxSolver::Objective(const std::vector<double>& decision) const {
  return PenaltyOf(decision).value;
}

Dpso::Problem ApproxSolver::SwarmProblem() const {
  const cr3bp::ApproxSettings& s = case_.approx;
  Dpso::Problem problem;
  auto add = [&](double lo, double hi, bool integer) {
    problem.lower.push_back(lo);
    problem.upper.push_back(hi);
    problem.is_integer.push_back(integer);
  };
  if (options_.fixed_nrev) {
    add(*options_.fixed_nrev, *options_.fixed_nrev, true);
  } else {
    add(bounds_.n_rev[0], bounds_.n_rev[1], true);
  }
  add(bounds_.tf[0], bounds_.tf[1], false);
  auto add_series = [&](int order, const std::array<double, 2>& mean_bounds) {
    add(mean_bounds[0], mean_bounds[1], false);
    for (int k = 0; k < 2 * order; ++k) add(-s.harmonic_bound, s.harmonic_bound, false);
  };
  add_series(options_.order_delta, s.a0_bounds);
  add_series(options_.order_phi, s.c0_bounds);
  if (options_.arrival) {
    const double half_period = 0.5 * options_.arrival->orbit.period();
    add(options_.arrival->target_tau - half_period,
        options_.arrival->target_tau + half_period,
        false);
  }
  problem.objective = [this](const std::vector<double>& x) { return Objective(x); };
  return problem;
}

ApproxSolution ApproxSolver::Evaluate(int n_rev,
                                      double tf,
                                      const FourierLaw& law,
                                      std::optional<double> tau) const {
  ApproxSolution solution;
  solution.tau = PhaseOrTarget(tau);
  if (solution.tau) {
    solution.arrival_state =
        options_.arrival->orbit.StateAt(*solution.tau)
            .value_or(cr3bp::Vector6::Constant(std::numeric_limits<double>::quiet_NaN()));
  }
  solution.case_name = case_.name;
  solution.n_rev = n_rev;
  solution.tf = tf;
  solution.m_p = case_.engine().MassFlow() * tf;
  solution.law = law;
  solution.tolerance = case_.approx.tolerance;
  solution.required_min_altitude_km = case_.approx.min_altitude_km;
  const PolarPropagation prop =
      polish_propagator_.Propagate(law, tf, initial_, false, &solution.trajectory);
  if (prop.status != PropagationStatus::kReachedEnd) {
    solution.terminal_error.fill(std::numeric_limits<double>::infinity());
  } else {
    solution.terminal_error = TerminalError(prop.final_state, n_rev, solution.tau);
  }
  solution.min_altitude.earth_km =
      prop.min_earth_distance * case_.units.lu_km - cr3bp::kEarthRadiusKm;
  solution.min_altitude.moon_km = prop.min_moon_distance * case_.units.lu_km - cr3bp::kMoonRadiusKm;
  return solution;
}

bool ApproxSolver::IsFeasible(const ApproxSolution& s) const {
  // The polish holds the perigee constraints to its Newton tolerance in LU.
  const double altitude_slack_km = options_.polisher.newton_tolerance * case_.units.lu_km;
  return s.MaxTerminalError() < options_.feasibility_tolerance &&
         (!case_.approx.min_altitude_km ||
          s.min_altitude.earth_km >= *case_.approx.min_altitude_km - altitude_slack_km);
}

ApproxSolution ApproxSolver::PolishLevel(int n_rev,
                                         double tf,
                                         const FourierLaw& law,
                                         std::optional<double> tau,
                                         Level* level,
                                         const Progress& progress) const {
  const auto start = std::chrono::steady_clock::now();
  std::optional<double> required_distance;
  if (case_.approx.min_altitude_km) {
    required_distance = (cr3bp::kEarthRadiusKm + *case_.approx.min_altitude_km) / case_.units.lu_km;
  }
  const bool raised =
      law.delta.order() > options_.order_delta || law.phi.order() > options_.order_phi;
  const Polisher polisher(
      &polish_propagator_,
      &sensitivity_propagator_,
      initial_,
      law.delta.order(),
      law.phi.order(),
      [this, n_rev](
          const PolarState& final_state, const double* parameters, Eigen::MatrixXd* jacobian) {
        const std::optional<double> phase =
            options_.arrival ? std::optional<double>(parameters[0]) : std::nullopt;
        return TerminalError(final_state, n_rev, phase, jacobian);
      },
      required_distance,
      raised ? options_.elevation_polisher : options_.polisher);
  Eigen::VectorXd p(1 + law.size() + (tau ? 1 : 0));
  p[0] = tf;
  const std::vector<double> coefficients = law.Coefficients();
  std::copy(coefficients.begin(), coefficients.end(), p.data() + 1);
  if (tau) p[p.size() - 1] = *tau;
  const auto phase_of = [&](const Eigen::VectorXd& q) {
    return tau ? std::optional<double>(q[q.size() - 1]) : std::nullopt;
  };
  level->order_delta = law.delta.order();
  level->order_phi = law.phi.order();
  ApproxSolution solution;
  if (polisher.Restore(&p, &level->report, progress)) {
    polisher.MinimizeTime(&p, &level->report, progress);
    solution = Evaluate(n_rev, p[0], polisher.LawOf(p), phase_of(p));
    solution.polished = IsFeasible(solution);
  } else {
    level->report.stop = Polisher::Stop::kRestoreFailed;
    solution = Evaluate(n_rev, tf, law, tau);
  }
  level->tf = solution.polished ? solution.tf : std::numeric_limits<double>::infinity();
  level->wall_s = Seconds(start);
  return solution;
}

ApproxSolution ApproxSolver::Polish(int n_rev,
                                    double tf,
                                    FourierLaw law,
                                    std::optional<double> tau,
                                    Summary* summary,
                                    const Progress& progress) const {
  const auto polish_start = std::chrono::steady_clock::now();
  summary->levels.clear();
  Level level;
  ApproxSolution solution = PolishLevel(n_rev, tf, law, PhaseOrTarget(tau), &level, progress);
  summary->levels.push_back(level);
  // The report of the level that gave the solution.
  summary->polish = level.report;
  // Each raise starts from the best feasible law so far, padded: the same trajectory, so its
  // restoration is free, and the new harmonics give the descent room. While no level is feasible
  // each raise restores the input anew with more terms to do it with.
  FourierLaw start = std::move(law);
  while (options_.order_cap) {
    const FourierLaw& from = solution.polished ? solution.law : start;
    const int nd = from.delta.order();
    const int np = from.phi.order();
    const std::array<int, 2> raised = RaisedOrders(nd, np, *options_.order_cap);
    if (raised[0] == nd && raised[1] == np) break;
    if (progress) {
      progress(Format("polish: orders (%d, %d) -> (%d, %d) %s",
                      nd,
                      np,
                      raised[0],
                      raised[1],
                      solution.polished ? Format("from tf %.6f", solution.tf).c_str()
                                        : "to restore feasibility"));
    }
    FourierLaw raised_law = from.Raised(raised[0], raised[1]);
    Level up;
    ApproxSolution next = PolishLevel(
        n_rev, solution.polished ? solution.tf : tf, raised_law, solution.tau, &up, progress);
    summary->levels.push_back(up);
    const bool none_feasible_yet = !solution.polished;
    if (none_feasible_yet) start = std::move(raised_law);
    if (!none_feasible_yet && (!next.polished || !(next.tf < solution.tf))) break;
    const double gain = none_feasible_yet ? 1.0 : (solution.tf - next.tf) / solution.tf;
    solution = std::move(next);
    summary->polish = up.report;
    if (gain < options_.elevation_min_gain) break;
  }
  summary->polish_wall_s = Seconds(polish_start);
  summary->termination = IsFeasible(solution) ? Termination::kFeasible : Termination::kInfeasible;
  solution.evaluations = 0;
  for (const Level& l : summary->levels) solution.evaluations += l.report.linearizations;
  solution.wall_s = summary->polish_wall_s;
  return solution;
}

void ApproxSolver::ScreenFamilies(const std::map<int, Candidate>& best_of,
                                  Summary* summary,
                                  const Progress& progress,
                                  Choice* choice,
                                  std::int64_t* evaluations) const {
  // The families are compared at the case's orders, with the exact Hessians of the final
  // polish: the quasi-Newton polish (0.5x the screening's time at 10 N) ranked 5 N seed 1's
  // families otherwise and went on with N_rev 10 at tf 3.149064, where these give N_rev 9.
  ApproxSolver::Options screening = options_;
  screening.order_cap.reset();
  screening.polisher.max_descent_steps = options_.screening_steps;
  const ApproxSolver screener(case_, screening);
  // The families are independent and each one's restoration is serial Newton steps, so they
  // run side by side (their Hessians then serially inside each); every family's result is
  // the same whatever the thread count, and they are compared in N_rev order.
  // Each family's restoration can take minutes at low thrust: its lines say which family
  // they are from, and the lock keeps the calls serial, as Progress promises.
  std::mutex progress_mutex;
  const auto family_progress = [&](int n) -> Progress {
    if (!progress) return {};
    return [&, n](const std::string& line) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(Format("screening N_rev %d: %s", n, line.c_str()));
    };
  };
  const int threads =
      options_.dpso.num_threads > 0 ? options_.dpso.num_threads : omp_get_max_threads();
  double best_tf = std::numeric_limits<double>::infinity();
  const auto screen = [&](const std::vector<std::pair<int, const Candidate*>>& families) {
    std::vector<ApproxSolution> screened(families.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
    for (std::size_t i = 0; i < families.size(); ++i) {
      const std::vector<double>& x = families[i].second->x;
      Summary scratch;
      screened[i] = screener.Polish(families[i].first,
                                    x[1],
                                    LawOf(x.data() + 2),
                                    TauOf(x),
                                    &scratch,
                                    family_progress(families[i].first));
    }
    for (std::size_t i = 0; i < families.size(); ++i) {
      const auto [n, candidate] = families[i];
      ApproxSolution& s = screened[i];
      *evaluations += s.evaluations;
      const double screened_tf = IsFeasible(s) ? s.tf : std::numeric_limits<double>::infinity();
      summary->screening.push_back({n, candidate->value, screened_tf});
      if (progress) {
        progress(Format("screening N_rev %d: swarm J %.4f, tf %.6f after %d polish steps",
                        n,
                        candidate->value,
                        screened_tf,
                        options_.screening_steps));
      }
      if (screened_tf < best_tf) {
        best_tf = screened_tf;
        *choice = {n, s.tf, std::move(s.law), s.tau};
      }
    }
  };
  // The box's fewest revolutions are screened only when no other count restores: at the
  // case's orders their laws lost every screening measured (10 N seeds 1-5: 1.9387 TU
  // against 1.69-1.76; 5 N seeds 1 and 2, 2 N and 1 N: infeasible), and their restorations
  // were the longest (618-1175 Newton iterations at 10 N against 5-459): a law of a few
  // harmonics held on turns about as the transverse spiral does, and the box's lowest count
  // asks for fewer turns (docs/results.md, "The screening's lowest count").
  std::vector<std::pair<int, const Candidate*>> families, fewest;
  for (const auto& [n, candidate] : best_of) {
    const bool lowest = n == bounds_.n_rev[0] && best_of.size() > 2;
    (lowest ? fewest : families).emplace_back(n, &candidate);
  }
  screen(families);
  if (!std::isfinite(best_tf) && !fewest.empty()) screen(fewest);
}

ApproxSolution ApproxSolver::Solve(Summary* summary, const Progress& progress) const {
  const auto start = std::chrono::steady_clock::now();
  *summary = Summary{};
  const Dpso::Problem problem = SwarmProblem();
  Dpso::Callback on_iteration;
  if (progress) {
    on_iteration = [&](const Dpso::IterationLog& log) {
      constexpr int kEvery = 10;
      if (log.iteration % kEvery != 0 && log.iteration != options_.dpso.max_iterations) return;
      const Penalty p = PenaltyOf(log.best_x);
      progress(Format("swarm %4d: J %.6f  N_rev %ld  tf %.6f  worst violation %.3e",
                      log.iteration,
                      log.best_value,
                      std::lround(log.best_x[0]),
                      log.best_x[1],
                      p.worst_violation));
    };
  }
  // The best point the swarm evaluated for each revolution count, whichever particle found it:
  // the minimum over a deterministic set of evaluations, ties broken by the point itself, so it
  // does not depend on the order the threads finish in.
  std::map<int, Candidate> best_of;
  std::mutex best_of_mutex;
  Dpso::Problem recording = problem;
  recording.objective = [&](const std::vector<double>& x) {
    const double value = Objective(x);
    if (std::isfinite(value)) {
      const std::lock_guard<std::mutex> lock(best_of_mutex);
      Candidate& c = best_of[static_cast<int>(std::lround(x[0]))];
      if (value < c.value || (value == c.value && x < c.x)) c = {value, x};
    }
    return value;
  };
  summary->optimizer = options_.optimizer;
  summary->swarm = Minimize(options_.optimizer, recording, options_.dpso, on_iteration);
  const std::vector<double>& best = summary->swarm.best_x;
  Choice choice{
      static_cast<int>(std::lround(best[0])), best[1], LawOf(best.data() + 2), TauOf(best)};
  summary->swarm_nrev = choice.n_rev;
  summary->swarm_tf = choice.tf;
  summary->swarm_terminal_error =
      Evaluate(choice.n_rev, choice.tf, choice.law, choice.tau).terminal_error;

  // An interrupted swarm's best so far is returned as it is: the caller wants control back, not
  // the seconds the screening and the polish would take.
  const bool interrupted = summary->swarm.termination == Dpso::Termination::kInterrupted;
  const bool polish = options_.polish && !interrupted;
  std::int64_t screening_evaluations = 0;
  if (polish && options_.screening_steps > 0 && best_of.size() > 1) {
    ScreenFamilies(best_of, summary, progress, &choice, &screening_evaluations);
  }

  ApproxSolution solution =
      polish ? Polish(choice.n_rev, choice.tf, std::move(choice.law), choice.tau, summary, progress)
             : Evaluate(choice.n_rev, choice.tf, choice.law, choice.tau);
  solution.seed = options_.dpso.seed;
  solution.optimizer = options_.optimizer;
  solution.evaluations += summary->swarm.evaluations + screening_evaluations;
  solution.wall_s = Seconds(start);
  if (interrupted) {
    summary->termination = Termination::kInterrupted;
  } else if (!options_.polish) {
    summary->termination = IsFeasible(solution) ? Termination::kFeasible : Termination::kSwarmOnly;
  }  // else Polish set it
  return solution;
}

}  // namespace lt3b::approx
