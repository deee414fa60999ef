#include "approx/solution_io.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <numbers>

#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::approx {
namespace {

using json_io::Json;

Json TerminalJson(const TerminalVector& v) {
  Json j;
  for (int i = 0; i < 6; ++i) j[std::string(cr3bp::kTerminalNames[i])] = v[i];
  return j;
}

}  // namespace

Json ToJson(const ApproxSolution& s,
            const cr3bp::Case& c,
            const cr3bp::IntegratorOptions& integration,
            const cr3bp::HaloArrival* arrival) {
  Json j = json_io::SolutionHeader("approx", c);
  j["description"] =
      "Always-on thrust at engine.tmax / m, m(t) = 1 - (tmax/c) t. Thrust direction in the "
      "Earth-centred rotating polar frame (METHOD.md eq. 28): sin(phi) sin(delta) along the "
      "radial axis, sin(phi) cos(delta) along the transverse axis, cos(phi) along +z, with "
      "delta(t) = a0/2 + sum a_n cos(n pi t/tf) + b_n sin(n pi t/tf) and phi(t) likewise with c, "
      "d. "
      "terminal_error is final minus target in ECRF (r, theta unwrapped from atan2 of the initial "
      "state with target theta + 2 pi n_rev, z and their rates), normalised units. arrival: "
      "where the end point must be: the fixed target (kind point), or X_h(tau) on the halo "
      "(kind halo: the insertion phase free; X_h(tau) is halo_initial propagated tau TU along "
      "the ballistic CR3BP, and the target of terminal_error is its ECRF state, theta on the "
      "branch nearest the fixed target's).";
  // The indirect file's arrival record, so that both kinds of file say where they arrive.
  j["arrival"] = arrival != nullptr && s.tau
                     ? json_io::HaloArrivalJson(*arrival, *s.tau, s.arrival_state)
                     : json_io::PointArrivalJson(c.target);
  j["tf"] = s.tf;
  j["n_rev"] = s.n_rev;
  j["m_p"] = s.m_p;
  const FourierLaw& law = s.law;
  j["fourier"] = {{"a", law.delta.cos_terms},
                  {"b", law.delta.sin_terms},
                  {"c", law.phi.cos_terms},
                  {"d", law.phi.sin_terms}};
  j["order"] = {law.delta.order(), law.phi.order()};
  j["terminal_error"] = TerminalJson(s.terminal_error);
  j["tolerance"] = TerminalJson(s.tolerance);
  j["min_altitude_km"] = {{"earth", s.min_altitude.earth_km}, {"moon", s.min_altitude.moon_km}};
  j["required_min_altitude_km"] =
      s.required_min_altitude_km ? Json(*s.required_min_altitude_km) : Json(nullptr);
  j["polished"] = s.polished;
  j["seed"] = s.seed;
  j["optimizer"] = s.optimizer ? Json(OptimizerName(*s.optimizer)) : Json(nullptr);
  j["evaluations"] = s.evaluations;
  j["wall_s"] = s.wall_s;
  j["integrator"] = {{"method", "RKF78, error per component <= abs + rel |x|"},
                     {"abs_tolerance", integration.abs_tolerance},
                     {"rel_tolerance", integration.rel_tolerance}};
  return j;
}

ApproxSolution ApproxSolutionFromJson(const Json& j,
                                      const cr3bp::Case& c,
                                      const std::string& source) {
  const json_io::Reader file(j, source);
  json_io::CheckSolutionHeader(file, "approx", c);
  const double tf = json_io::FinalTime(file, c);
  const int n_rev = file.Integer("n_rev", 0, json_io::kMaxNrev);
  const json_io::Reader fourier = file.Object("fourier");
  const std::vector<double> a = fourier.Numbers("a");
  const std::vector<double> c_terms = fourier.Numbers("c");
  constexpr std::size_t kMaxTerms = cr3bp::kMaxFourierOrder + 1;  // a0..a_N
  const std::string terms = Format("must hold 1 to %zu numbers", kMaxTerms);
  if (a.empty() || a.size() > kMaxTerms) fourier.Fail("a", terms);
  if (c_terms.empty() || c_terms.size() > kMaxTerms) fourier.Fail("c", terms);
  const std::vector<double> b = fourier.Numbers("b", a.size() - 1);
  const std::vector<double> d = fourier.Numbers("d", c_terms.size() - 1);
  FourierLaw law(static_cast<int>(b.size()), static_cast<int>(d.size()));
  law.delta.cos_terms = a;
  law.delta.sin_terms = b;
  law.phi.cos_terms = c_terms;
  law.phi.sin_terms = d;

  ApproxSolver::Options options = ApproxSolver::Options::FromCase(c);
  options.order_delta = law.delta.order();
  options.order_phi = law.phi.order();
  std::optional<double> tau;
  if (const std::optional<json_io::HaloArrivalRecord> arrival = json_io::ReadArrival(file)) {
    options.arrival = arrival->Arrival(c);
    tau = arrival->tau;
  }
  ApproxSolution solution = ApproxSolver(c, options).Evaluate(n_rev, tf, law, tau);
  // Where the law came from is the file's word, not a figure to recompute: a file taken as it is,
  // or polished again, still holds the law that seed's swarm found.
  solution.polished = file.Boolean("polished");
  solution.seed =
      static_cast<std::uint64_t>(file.Integer("seed", 0, std::numeric_limits<int>::max()));
  if (file.Has("optimizer") && !j["optimizer"].is_null()) {
    const std::string name = file.String("optimizer");
    solution.optimizer = OptimizerFromName(name);
    if (!solution.optimizer)
      file.Fail("optimizer", "is not an optimiser lt3b knows: '" + name + "'");
  }
  return solution;
}

std::string TrajectoryCsv(const ApproxSolution& s, double mu) {
  std::string out = "t,x,y,z,vx,vy,vz,rE,thetaE,zE,rE_dot,thetaE_dot,zE_dot,m,delta,phi,ux,uy,uz\n";
  double theta =
      s.trajectory.empty() ? 0.0 : cr3bp::SynodicToPolar(s.trajectory.front().state, mu)[1];
  for (const cr3bp::TrajectorySample& p : s.trajectory.samples) {
    const cr3bp::Vector6 polar = cr3bp::SynodicToPolar(p.state, mu, theta);
    theta = polar[1];
    const double phase = std::numbers::pi * p.t / s.tf;
    out += Format(
        "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
        "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
        p.t,
        p.state[0],
        p.state[1],
        p.state[2],
        p.state[3],
        p.state[4],
        p.state[5],
        polar[0],
        polar[1],
        polar[2],
        polar[3],
        polar[4],
        polar[5],
        p.mass,
        s.law.delta.Value(phase),
        s.law.phi.Value(phase),
        p.thrust[0],
        p.thrust[1],
        p.thrust[2]);
  }
  return out;
}

ApproxSolution PolishFile(const cr3bp::Case& c,
                          const ApproxSolution& file,
                          const std::string& source,
                          const ApproxSolver::Options& options,
                          ApproxSolver::Summary* summary,
                          const ApproxSolver::Progress& progress) {
  // The file's law is padded up to the orders asked for (the same trajectory), so that a file
  // polished at low orders can go on at higher ones; above the orders (and the cap) it cannot.
  const std::array<int, 2> most =
      options.order_cap ? *options.order_cap : std::array{options.order_delta, options.order_phi};
  if (file.law.delta.order() > most[0] || file.law.phi.order() > most[1]) {
    throw InputError(source + ": fourier orders (" + std::to_string(file.law.delta.order()) + ", " +
                     std::to_string(file.law.phi.order()) + ") exceed the orders (" +
                     std::to_string(most[0]) + ", " + std::to_string(most[1]) +
                     ") of the case, --order or --order-cap");
  }
  const FourierLaw law = file.law.Raised(std::max(file.law.delta.order(), options.order_delta),
                                         std::max(file.law.phi.order(), options.order_phi));
  if (options.fixed_nrev && *options.fixed_nrev != file.n_rev) {
    throw InputError(source + ": n_rev is " + std::to_string(file.n_rev) +
                     ", but --nrev asks for " + std::to_string(*options.fixed_nrev));
  }
  const ApproxSolver solver(c, options);
  const std::optional<double> tau = options.arrival ? file.tau : std::nullopt;
  ApproxSolution solution;
  if (options.polish) {
    solution = solver.Polish(file.n_rev, file.tf, law, tau, summary, progress);
  } else {
    *summary = ApproxSolver::Summary{};
    solution = solver.Evaluate(file.n_rev, file.tf, law, tau);
    summary->termination = solver.IsFeasible(solution) ? ApproxSolver::Termination::kFeasible
                                                       : ApproxSolver::Termination::kInfeasible;
    solution.polished = file.polished;
  }
  solution.seed = file.seed;
  solution.optimizer = file.optimizer;
  return solution;
}

}  // namespace lt3b::approx
