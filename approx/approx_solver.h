#ifndef LT3B_APPROX_APPROX_SOLVER_H_
#define LT3B_APPROX_APPROX_SOLVER_H_

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "approx/dpso.h"
#include "approx/fourier_law.h"
#include "approx/optimizer.h"
#include "approx/polar_propagator.h"
#include "approx/polish.h"
#include "approx/search_bounds.h"
#include "cr3bp/case.h"
#include "cr3bp/halo.h"
#include "cr3bp/trajectory.h"

namespace lt3b::approx {

// The result of the approximate method: what the solution file holds.
struct ApproxSolution {
  std::string case_name;
  int n_rev = 0;
  double tf = 0.0;
  double m_p = 0.0;  // consumed mass fraction, (tmax / c) tf for always-on thrust
  FourierLaw law{0, 0};
  TerminalVector terminal_error{};  // final minus target, ECRF, normalised units
  // With the insertion phase free (ApproxSolver::Options::arrival): the arrival phase, TU from
  // the halo's reference crossing, and the target there, X_h(tau), synodic.
  std::optional<double> tau;
  cr3bp::Vector6 arrival_state = cr3bp::Vector6::Zero();
  TerminalVector tolerance{};  // zeta of the swarm's dead-zone penalty
  cr3bp::Altitudes min_altitude;
  std::optional<double> required_min_altitude_km;
  bool polished = false;
  std::uint64_t seed = 0;
  // The swarm (optimiser and seed) that found the law, kept when a file's law is polished again
  // or taken as it is (PolishFile); none for a law no swarm found.
  std::optional<Optimizer> optimizer;
  std::int64_t evaluations = 0;
  double wall_s = 0.0;
  cr3bp::Trajectory trajectory;  // every accepted step of the final re-integration

  double MaxTerminalError() const;
};

// Polisher::Options for the raised orders of the order elevation (ApproxSolver::Options).
Polisher::Options ElevationPolisherOptions();

class ApproxSolver {
 public:
  struct Options {
    int order_delta = 5;  // Nd of eq. 24
    int order_phi = 8;    // Np of eq. 24
    // Order elevation (approx/README.md, "Order elevation"): after the polish at the orders above
    // the law is padded with zero harmonics (the same trajectory) and polished again at orders
    // raised by kElevationFactor, up to this cap, while each raise lowers tf by more than
    // elevation_min_gain relative; none polishes at the orders alone.
    std::optional<std::array<int, 2>> order_cap;
    double elevation_min_gain = 1e-3;
    // Fixes N_rev instead of leaving it to the swarm.
    std::optional<int> fixed_nrev;
    // Set: the insertion phase free on this halo (--arrival halo). The phase tau is the decision
    // vector's last entry (the swarm's box: half a period either side of the fixed target's
    // phase), the target is X_h(tau), and N_rev counts turns to its polar angle taken on the
    // branch nearest the fixed target's (approx/README.md, "The free insertion phase").
    std::optional<cr3bp::HaloArrival> arrival;
    // The swarm only ranks particles, and its evaluations stall at ~1e-2 of terminal error: at
    // 1e-7 a penalty is within 4e-5 of the polish tolerance's at 10 N and 7e-3 at 1 N, and costs
    // 0.66x the evaluation at 1e-9 (bench/approx_profile_bench.cc, bench/README.md); the polish
    // integrates at polish_propagation.
    cr3bp::IntegratorOptions swarm_propagation = PolarIntegratorOptions(1e-7);
    // Above 0: the swarm propagates with PolarPropagator::PropagateRegularized at this many fixed
    // steps per revolution instead (swarm_propagation then gives only the guard spheres and the
    // step limit): 0.64x the time per evaluation at 10 N and 0.54x at 1 N at 16, with the ranking
    // kept, but the swarm's path moves with its 1e-4 differences and 10 N seed 2's polished
    // solution came out 4.1 % slower (approx/README.md, "The swarm's propagation"), so it is not
    // the default.
    int swarm_steps_per_revolution = 0;
    // The polish judges terminal errors, and the solution file reports them, at this tolerance.
    cr3bp::IntegratorOptions polish_propagation = PolarIntegratorOptions(1e-13);
    // Jacobians (Newton, SQP) from the variational equations at this tolerance, and the grid the
    // Hessian's differences of them are taken on. A Jacobian good to ~1e-8 costs Newton nothing
    // (the residuals are the polish propagator's), and on one frozen grid the truncation error
    // nearly cancels in a difference: measured on 10 N seeds 1-5, 1e-9 (233 steps against 521 at
    // 1e-12) ends at the same tf to 1e-6 TU (approx/README.md).
    cr3bp::IntegratorOptions sensitivity_propagation = PolarIntegratorOptions(1e-9);
    // The global optimiser of the decision vector. Every optimiser takes its budget
    // (dpso.swarm_size * (dpso.max_iterations + 1) evaluations), seed and threads from dpso; the
    // PSO coefficients there are the DPSO's own (approx/optimizer.h).
    Optimizer optimizer = Optimizer::kDpso;
    Dpso::Options dpso;
    // Penalty added to tf when a propagation fails (hit a primary, non-finite, step guard,
    // propellant exhausted): larger than any violation a finished trajectory can have, so
    // failures never win. A decision with a non-finite or non-positive tf, or a non-finite N_rev,
    // costs it at the box's longest tf.
    double failure_penalty = 1e3;
    bool polish = true;
    Polisher::Options polisher;
    // The polish of raised orders. An exact Hessian costs one linearisation per unknown, so it
    // is refreshed every 20 steps and updated by quasi-Newton in between; and since the next
    // raise gains more than a level's slow tail, a level stops when tf falls by less than 5e-4
    // TU over 20 steps (approx/README.md, "Order elevation", has the measurements).
    Polisher::Options elevation_polisher = ElevationPolisherOptions();
    // The swarm's penalty is dominated by terminal violations, so its choice among revolution
    // counts is close to chance (approx/README.md). The best point it evaluated for each N_rev
    // is polished for this many steps and the N_rev with the lowest feasible tf goes on to the
    // full polish; 0 keeps the swarm's own N_rev, as the paper does.
    int screening_steps = 25;
    // A solution is feasible when every terminal error is below this (normalised units) and the
    // altitude is held.
    double feasibility_tolerance = 1e-10;

    // The case's settings with the solver's defaults for the rest.
    static Options FromCase(const cr3bp::Case& c);
    bool IsValid(std::string* error) const;
  };

  // How a solve ended.
  enum class Termination {
    kNotRun,       // neither Solve nor Polish was called
    kFeasible,     // every terminal error below feasibility_tolerance and the altitude held
    kInfeasible,   // polished or evaluated, and a terminal error or the altitude not met
    kSwarmOnly,    // Options::polish off: the swarm's point, within its own tolerances at best
    kInterrupted,  // the swarm was interrupted: its best point so far, not polished
  };

  // One polish at one pair of orders: the case's, then each raise of the elevation.
  struct Level {
    int order_delta = 0;
    int order_phi = 0;
    double tf = 0.0;  // infinity where the level could not be made feasible
    Polisher::Report report;
    double wall_s = 0.0;
  };

  // What happened, stage by stage.
  struct Summary {
    Termination termination = Termination::kNotRun;
    Optimizer optimizer = Optimizer::kDpso;
    Dpso::Summary swarm;
    double swarm_tf = 0.0;
    int swarm_nrev = 0;
    TerminalVector swarm_terminal_error{};
    Polisher::Report polish;
    // The screening of revolution counts: the swarm's best J and the screened tf per N_rev
    // (infinity where feasibility was not restored).
    struct Screened {
      int n_rev = 0;
      double swarm_value = 0.0;
      double tf = 0.0;
    };
    std::vector<Screened> screening;
    // The polish's levels in the order run, the case's orders first; the last one that met the
    // constraints gives the solution.
    std::vector<Level> levels;
    double polish_wall_s = 0.0;

    bool IsSolutionUsable() const { return termination == Termination::kFeasible; }
    // One line: the termination and the polish's stop.
    std::string BriefReport() const;
    // The termination, then a line for the swarm, each screened count and the polish.
    std::string FullReport() const;
  };

  // Progress lines for a human; called serially.
  using Progress = std::function<void(const std::string&)>;

  ApproxSolver(const cr3bp::Case& c, const Options& options);

  // The swarm (Options::optimizer), then (unless Options::polish is off) Polish from its best
  // point.
  ApproxSolution Solve(Summary* summary, const Progress& progress = {}) const;

  // Keeps n_rev; restores feasibility at fixed tf, then minimises tf under the terminal equalities
  // and the perigee altitudes (approx::Polisher), tau free too with Options::arrival (nullopt:
  // from the fixed target's phase), at the law's own orders and then, with Options::order_cap,
  // at raised ones. Returns the input re-integrated when feasibility cannot be restored.
  ApproxSolution Polish(int n_rev,
                        double tf,
                        FourierLaw law,
                        std::optional<double> tau,
                        Summary* summary,
                        const Progress& progress = {}) const;

  // The penalty objective of eq. 35 at a decision vector [N_rev, tf, coefficients] (then tau,
  // with Options::arrival): exposed for tests and benchmarks. Thread-safe.
  double Objective(const std::vector<double>& decision) const;

  // Terminal errors (final minus target, N_rev turns) of a propagated final state; the target is
  // X_h(tau) with Options::arrival (tau required then), and jacobian, if not null, receives
  // d error / d tau (6 x 1). Infinite errors when X_h(tau) cannot be propagated.
  TerminalVector TerminalError(const PolarState& final_state,
                               int n_rev,
                               std::optional<double> tau = std::nullopt,
                               Eigen::MatrixXd* jacobian = nullptr) const;

  // Every terminal error below Options::feasibility_tolerance and the minimum altitude held.
  bool IsFeasible(const ApproxSolution& solution) const;

  // Re-integrates a law at the polish tolerance and fills the solution's derived fields; tau as
  // for Polish.
  ApproxSolution Evaluate(int n_rev,
                          double tf,
                          const FourierLaw& law,
                          std::optional<double> tau = std::nullopt) const;

  const PolarState& initial_polar() const { return initial_; }
  const PolarState& target_polar() const { return target_; }
  // The swarm's box in tf and N_rev, the case's or derived from its thrust level.
  const SearchBounds& search_bounds() const { return bounds_; }

 private:
  struct Penalty {
    double value = 0.0;
    double worst_violation = 0.0;
    bool finished = false;
  };
  Penalty PenaltyOf(const std::vector<double>& decision) const;
  // One level of Polish: restore and minimise at the law's orders. Feasible on return or the
  // input re-integrated; report and wall time into level.
  ApproxSolution PolishLevel(int n_rev,
                             double tf,
                             const FourierLaw& law,
                             std::optional<double> tau,
                             Level* level,
                             const Progress& progress) const;
  FourierLaw LawOf(const double* coefficients) const;
  // The decision's arrival phase: its last entry with Options::arrival, else none.
  std::optional<double> TauOf(const std::vector<double>& decision) const;
  // tau, or the fixed target's phase when tau is none, with Options::arrival; none without.
  std::optional<double> PhaseOrTarget(std::optional<double> tau) const;
  Dpso::Problem SwarmProblem() const;
  // The best point the swarm evaluated for one revolution count.
  struct Candidate {
    double value = std::numeric_limits<double>::infinity();
    std::vector<double> x;
  };
  // What goes on to the full polish.
  struct Choice {
    int n_rev = 0;
    double tf = 0.0;
    FourierLaw law{0, 0};
    std::optional<double> tau;
  };
  // Each family of best_of polished for Options::screening_steps, side by side; choice becomes
  // the one with the lowest feasible tf, and stays as it is when none is feasible. The table goes
  // to summary, the polishes' evaluations are added to evaluations.
  void ScreenFamilies(const std::map<int, Candidate>& best_of,
                      Summary* summary,
                      const Progress& progress,
                      Choice* choice,
                      std::int64_t* evaluations) const;

  cr3bp::Case case_;
  Options options_;
  PolarState initial_;
  PolarState target_;  // thE in [0, 2 pi): the target angle before adding 2 pi N_rev
  PolarPropagator swarm_propagator_;
  PolarPropagator polish_propagator_;
  PolarPropagator sensitivity_propagator_;
  SearchBounds bounds_;
};

// The settings a user gives the solver on top of the case's (`lt3b approx`'s flags, the Python
// module's keywords), turned into Options in one place.
struct ApproxSettings {
  std::optional<int> nrev;  // fixes N_rev (Options::fixed_nrev)
  bool polish = true;
  int threads = 0;  // the swarm's and the screening's (0: all cores)
  Optimizer optimizer = Optimizer::kDpso;
  cr3bp::Arrival arrival = cr3bp::Arrival::kPoint;  // the halo's from cr3bp::ResolveArrival
  // The names InputError gives them (the command line's "--optimizer", "--arrival").
  std::string optimizer_field = "optimizer";
  std::string arrival_field = "arrival";

  // Options::FromCase(c) with these. Throws InputError naming optimizer_field when the case's
  // swarm is smaller than the optimiser's population, or arrival_field for a halo arrival on a
  // target that is no perpendicular crossing (cr3bp::ResolveArrival), and RunFailure when the
  // case's target corrects onto no halo.
  ApproxSolver::Options ToOptions(const cr3bp::Case& c) const;
};

// Each elevation multiplies the orders by this, rounding up (at least one more term), within the
// cap. Measured on 10 N N_rev 5 up to (30, 45): factor 1.5 took 11.1 s, 2 took 9.2 s and one jump
// 7.2 s to the same tf within 5e-4 TU; 2 keeps a raise that no longer pays from being run
// (approx/README.md, "Order elevation").
inline constexpr double kElevationFactor = 2.0;
// The orders after (order_delta, order_phi) under cap; equal to them when the cap is reached.
std::array<int, 2> RaisedOrders(int order_delta, int order_phi, const std::array<int, 2>& cap);

// "feasible: terminal state met, altitude held", ...: the first line of the reports.
std::string_view ToString(ApproxSolver::Termination termination);

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_APPROX_SOLVER_H_
