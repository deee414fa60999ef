#include "approx/polish.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "cr3bp/format.h"

namespace lt3b::approx {
namespace {

constexpr TerminalVector kZeroGoal{};

}  // namespace

std::string_view ToString(Polisher::Stop stop) {
  switch (stop) {
    case Polisher::Stop::kNotRun:
      return "not run";
    case Polisher::Stop::kRestoreFailed:
      return "feasibility could not be restored at the swarm's tf";
    case Polisher::Stop::kKktPoint:
      return "KKT point: reduced gradient below tolerance";
    case Polisher::Stop::kStalled:
      return "stalled: tf fell by less than stall_tolerance over stall_steps";
    case Polisher::Stop::kStepLimit:
      return "step limit";
    case Polisher::Stop::kMinimumRadius:
      return "no feasible reduction of tf within the minimum trust radius";
    case Polisher::Stop::kPropagationFailed:
      return "propagation failed at a feasible point";
  }
  return "unknown";
}

void DampedBfgsUpdate(const Eigen::VectorXd& s, const Eigen::VectorXd& y, Eigen::MatrixXd* w) {
  const Eigen::VectorXd ws = *w * s;
  const double sws = s.dot(ws);
  const double sy = s.dot(y);
  // W not positive along s (an exact Hessian of an indefinite Lagrangian): left to the trust
  // region, as the exact Hessian is.
  if (!(sws > 0.0)) return;
  const double theta = sy >= 0.2 * sws ? 1.0 : 0.8 * sws / (sws - sy);
  const Eigen::VectorXd r = theta * y + (1.0 - theta) * ws;
  *w += r * r.transpose() / s.dot(r) - ws * ws.transpose() / sws;
}

bool Polisher::Options::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = "Polisher::Options::" + message;
    return false;
  };
  if (!(newton_tolerance > 0.0)) return fail("newton_tolerance must be > 0");
  if (newton_max_iterations < 1) return fail("newton_max_iterations must be >= 1");
  if (max_descent_steps < 0) return fail("max_descent_steps must be >= 0");
  if (!(min_radius > 0.0 && min_radius <= initial_radius && initial_radius <= max_radius)) {
    return fail("radii must satisfy 0 < min_radius <= initial_radius <= max_radius");
  }
  if (hessian_refresh < 1) return fail("hessian_refresh must be >= 1");
  if (stall_steps < 1) return fail("stall_steps must be >= 1");
  if (!(stall_tolerance >= 0.0)) return fail("stall_tolerance must be >= 0");
  if (!(hessian_step > 0.0)) return fail("hessian_step must be > 0");
  if (!(stationarity_tolerance > 0.0)) return fail("stationarity_tolerance must be > 0");
  if (!(active_margin >= 0.0)) return fail("active_margin must be >= 0");
  return true;
}

Polisher::Polisher(const PolarPropagator* evaluation,
                   const PolarPropagator* sensitivity,
                   const PolarState& initial,
                   int order_delta,
                   int order_phi,
                   TerminalErrorFn terminal_error,
                   std::optional<double> required_distance,
                   const Options& options)
    : evaluation_(evaluation),
      sensitivity_(sensitivity),
      initial_(initial),
      order_delta_(order_delta),
      order_phi_(order_phi),
      law_size_(static_cast<int>(FourierLaw(order_delta, order_phi).Coefficients().size())),
      terminal_error_(std::move(terminal_error)),
      required_distance_(required_distance),
      options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

FourierLaw Polisher::LawOf(const Eigen::VectorXd& p) const {
  FourierLaw law(order_delta_, order_phi_);
  law.SetCoefficients(p.data() + 1);
  return law;
}

Polisher::Residual Polisher::Evaluate(const Eigen::VectorXd& p, const TerminalVector& goal) const {
  Residual r;
  const PolarPropagation prop = evaluation_->Propagate(LawOf(p), p[0], initial_, false);
  if (prop.status != PropagationStatus::kReachedEnd) return r;
  r.ok = true;
  const TerminalVector e = terminal_error_(prop.final_state, p.data() + 1 + law_size_, nullptr);
  r.values.resize(6 + (required_distance_ ? prop.perigees.size() : 0));
  for (int i = 0; i < 6; ++i) {
    r.values[i] = e[i] - goal[i];
    r.merit = std::max(r.merit, std::abs(r.values[i]));
  }
  for (int j = 6; j < r.values.size(); ++j) {
    r.values[j] = prop.perigees[j - 6].distance - *required_distance_;
    r.merit = std::max(r.merit, -r.values[j]);
  }
  return r;
}

bool Polisher::Linearize(const Eigen::VectorXd& p,
                         Eigen::MatrixXd* jacobian,
                         Eigen::VectorXd* values,
                         std::vector<int>* perigee_rows,
                         Report* report,
                         std::vector<double>* grid) const {
  ++report->linearizations;
  PolarPropagation prop = sensitivity_->Propagate(LawOf(p), p[0], initial_, true);
  if (prop.status != PropagationStatus::kReachedEnd) return false;
  RowsOf(prop, p, jacobian, values, perigee_rows);
  if (grid != nullptr) *grid = std::move(prop.grid);
  return true;
}

void Polisher::RowsOf(const PolarPropagation& prop,
                      const Eigen::VectorXd& p,
                      Eigen::MatrixXd* jacobian,
                      Eigen::VectorXd* values,
                      std::vector<int>* perigee_rows) const {
  perigee_rows->clear();
  if (required_distance_) {
    for (std::size_t k = 0; k < prop.perigees.size(); ++k) {
      perigee_rows->push_back(static_cast<int>(k));
    }
  }
  const int rows = 6 + static_cast<int>(perigee_rows->size());
  const int law_columns = static_cast<int>(prop.sensitivity.cols());
  const int target_columns = static_cast<int>(p.size()) - law_columns;
  jacobian->setZero(rows, p.size());
  values->resize(rows);
  jacobian->topLeftCorner(6, law_columns) = prop.sensitivity.topRows(6);
  Eigen::MatrixXd target_jacobian;
  const TerminalVector e = terminal_error_(
      prop.final_state, p.data() + law_columns, target_columns > 0 ? &target_jacobian : nullptr);
  if (target_columns > 0) jacobian->topRightCorner(6, target_columns) = target_jacobian;
  for (int i = 0; i < 6; ++i) (*values)[i] = e[i];
  // A perigee depends on the law and tf alone: its target columns stay zero.
  for (std::size_t j = 0; j < perigee_rows->size(); ++j) {
    const Perigee& perigee = prop.perigees[(*perigee_rows)[j]];
    jacobian->block(6 + j, 0, 1, law_columns) = perigee.gradient;
    (*values)[6 + j] = perigee.distance - *required_distance_;
  }
}

bool Polisher::Correct(Eigen::VectorXd* p,
                       const TerminalVector& goal,
                       double tolerance,
                       int max_iterations,
                       bool move_tf,
                       const std::vector<int>& pinned,
                       Report* report,
                       Eigen::MatrixXd* chord) const {
  Residual current = Evaluate(*p, goal);
  if (!current.ok) return false;
  // Backtracking down to 1/65536 of the Newton step: a perigee row nearly dependent on the
  // terminal rows gives long steps whose quadratic terms dominate until the step is small.
  constexpr int kMaxHalvings = 16;
  // A chord iteration must at least halve the merit, or the fresh Jacobians take over.
  constexpr double kChordContraction = 0.5;
  bool use_chord = chord != nullptr && chord->rows() == current.values.size();
  for (int it = 0; it < max_iterations; ++it) {
    if (current.merit < tolerance) return true;
    ++report->newton_iterations;
    Eigen::MatrixXd jacobian;
    if (use_chord) {
      jacobian = *chord;
    } else {
      Eigen::VectorXd values;
      std::vector<int> perigee_rows;
      if (!Linearize(*p, &jacobian, &values, &perigee_rows, report)) return false;
      // The two propagations must see the same perigees for their rows to pair up.
      if (values.size() != current.values.size()) return false;
      if (chord != nullptr) *chord = jacobian;
    }
    // Targets come from the evaluation propagator's values (the variational run's own differ by
    // its looser tolerance and would stall the iteration at that level).
    const Eigen::VectorXd& values = current.values;
    // Terminal rows go to the goal; a perigee below the minimum goes up to it, one
    // just above it is held where it is, and a pinned one goes exactly to it. With move_tf the
    // correction is the minimum-norm one over [tf, coefficients] (Miele's restoration phase),
    // else over the coefficients alone.
    Eigen::VectorXd target(values.size());
    for (int i = 0; i < 6; ++i) target[i] = -values[i];
    std::vector<int> rows = {0, 1, 2, 3, 4, 5};
    for (int j = 6; j < values.size(); ++j) {
      const bool is_pinned = std::find(pinned.begin(), pinned.end(), j) != pinned.end();
      if (is_pinned || values[j] < options_.active_margin) {
        target[rows.size()] = is_pinned ? -values[j] : std::max(-values[j], 0.0);
        rows.push_back(j);
      }
    }
    target.conservativeResize(rows.size());
    const Eigen::MatrixXd selected = Select(jacobian, rows);
    const Eigen::MatrixXd a = move_tf ? selected : selected.rightCols(p->size() - 1);
    // Minimum-norm step: the constraints are fewer than the unknowns, and the least change of the
    // law keeps it near the trajectory it starts from.
    const Eigen::VectorXd step = a.completeOrthogonalDecomposition().solve(target);
    if (use_chord) {
      Eigen::VectorXd trial = *p;
      trial.tail(step.size()) += step;
      Residual r = Evaluate(trial, goal);
      if (r.ok && r.values.size() == current.values.size() &&
          r.merit < kChordContraction * current.merit) {
        *p = std::move(trial);
        current = std::move(r);
      } else {
        use_chord = false;
      }
      continue;
    }
    bool accepted = false;
    double scale = 1.0;
    for (int h = 0; h < kMaxHalvings && !accepted; ++h, scale *= 0.5) {
      Eigen::VectorXd trial = *p;
      trial.tail(step.size()) += scale * step;
      Residual r = Evaluate(trial, goal);
      if (r.ok && r.merit < current.merit) {
        *p = std::move(trial);
        current = std::move(r);
        accepted = true;
      }
    }
    if (!accepted) return false;
  }
  return current.merit < tolerance;
}

bool Polisher::Restore(Eigen::VectorXd* p, Report* report, const Progress& progress) const {
  // At fixed tf first, as the paper's swarm chose it; a tf too short to reach the target from
  // this law then fails, and the minimum-norm correction over [tf, coefficients] is tried.
  for (const bool move_tf : {false, true}) {
    if (RestoreOnce(p, move_tf, report, progress)) return true;
  }
  return false;
}

bool Polisher::RestoreOnce(Eigen::VectorXd* p,
                           bool move_tf,
                           Report* report,
                           const Progress& progress) const {
  const PolarPropagation start = evaluation_->Propagate(LawOf(*p), (*p)[0], initial_, false);
  if (start.status != PropagationStatus::kReachedEnd) return false;
  const TerminalVector e0 = terminal_error_(start.final_state, p->data() + 1 + law_size_, nullptr);
  // Continuation on the target: the goal moves from the law's own end point (lambda = 0) to the
  // real target (lambda = 1) along a straight line in ECRF, with Newton corrections on the way.
  // Far from the target one Newton run leaves the region where the linearisation holds; a lambda
  // step that fails is halved. A small step is not a fold's signature: at 10 N seed 2 the
  // winning family's fixed-tf path passes lambda 0.46-0.52 at 1/128 and then reaches 1, and
  // giving up below 1/64 sent it to a 4 % slower basin (approx/README.md).
  constexpr double kMinStep = 1.0 / 1024;
  constexpr int kIterationsPerStep = 8;
  constexpr double kIntermediateTolerance = 1e-8;  // intermediate goals need only hold the path
  double lambda = 0.0;
  double step = 1.0;
  Eigen::VectorXd x = *p;
  // The last Jacobian of the path serves the next goal's first iterations.
  Eigen::MatrixXd chord;
  while (lambda < 1.0) {
    const double next = std::min(1.0, lambda + step);
    const bool last = next == 1.0;
    TerminalVector goal;
    for (int i = 0; i < 6; ++i) goal[i] = (1.0 - next) * e0[i];
    Eigen::VectorXd trial = x;
    if (Correct(&trial,
                goal,
                last ? options_.newton_tolerance : kIntermediateTolerance,
                last ? options_.newton_max_iterations : kIterationsPerStep,
                move_tf,
                /*pinned=*/{},
                report,
                &chord)) {
      x = std::move(trial);
      lambda = next;
      // Doubled after every corrector that passes, slow ones too: doubling only after those
      // that needed at most half their iterations saved 0.79-0.99x of 10 N's wall, but sent
      // 2 N's N_rev 22 to a basin 9 % slower and the solution with it (docs/results.md).
      step *= 2.0;
      if (progress) {
        progress(Format("polish restore%s: lambda %.4f reached after %d Newton iterations",
                        move_tf ? " (tf free)" : "",
                        lambda,
                        report->newton_iterations));
      }
    } else {
      step *= 0.5;
      if (step < kMinStep) {
        if (progress) {
          progress(Format(
              "polish restore%s: failed at lambda %.4f", move_tf ? " (tf free)" : "", lambda));
        }
        return false;
      }
    }
  }
  *p = std::move(x);
  return true;
}

Eigen::MatrixXd Polisher::LagrangianHessian(const Eigen::VectorXd& p,
                                            const std::vector<double>& grid,
                                            const Eigen::MatrixXd& jacobian,
                                            const std::vector<int>& rows,
                                            const Eigen::VectorXd& multipliers,
                                            Report* report) const {
  // W = -sum_i lambda_i d2 c_i (tf itself is linear), by forward differences of the exact
  // Jacobians of the variational equations: column j is -(A(p + h e_j) - A(p))^T lambda / h, with
  // A(p + h e_j) on the grid A(p) was integrated on.
  const int n = static_cast<int>(p.size());
  Eigen::MatrixXd w(n, n);
  const Eigen::VectorXd base = Select(jacobian, rows).transpose() * multipliers;
  // The columns are independent propagations: in parallel, each into its own column, so the
  // result does not depend on the thread count.
  std::vector<char> failed(n, 0);
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < n; ++j) {
    const double h = options_.hessian_step * std::max(1.0, std::abs(p[j]));
    Eigen::VectorXd shifted = p;
    shifted[j] += h;
    const PolarPropagation prop =
        sensitivity_->PropagateOnGrid(LawOf(shifted), shifted[0], initial_, true, grid);
    Eigen::MatrixXd a;
    Eigen::VectorXd values;
    std::vector<int> perigee_rows;
    if (prop.status != PropagationStatus::kReachedEnd) {
      failed[j] = 1;
      continue;
    }
    // Its rows must pair up with the linearisation's (the same perigees).
    RowsOf(prop, shifted, &a, &values, &perigee_rows);
    if (a.rows() != jacobian.rows()) {
      failed[j] = 1;
      continue;
    }
    w.col(j) = -(Select(a, rows).transpose() * multipliers - base) / h;
  }
  report->linearizations += n;
  if (std::find(failed.begin(), failed.end(), 1) != failed.end()) {
    w.setZero();  // a model without curvature: the step falls back to projected descent
    return w;
  }
  return 0.5 * (w + w.transpose());
}

Eigen::MatrixXd Polisher::Select(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(rows.size(), m.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(i) = m.row(rows[i]);
  return out;
}

Polisher::TrustRegionStep Polisher::ReducedStep(const Eigen::MatrixXd& a,
                                                const Eigen::VectorXd& gradient,
                                                const Eigen::MatrixXd& w,
                                                double radius) {
  const int n = static_cast<int>(gradient.size());
  const int m = static_cast<int>(a.rows());
  // Null-space basis Z of the working set: the last columns of the full Q of A^T.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a.transpose());
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd z = q.rightCols(n - m);
  const Eigen::VectorXd reduced_gradient = z.transpose() * gradient;
  // Trust-region step on the reduced model g.d + d.W.d/2, d = Z u: the eigen-decomposed reduced
  // Hessian is shifted by mu >= 0 (past its lowest eigenvalue) until the step fits the radius.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(z.transpose() * w * z);
  const Eigen::VectorXd coordinates = eigen.eigenvectors().transpose() * reduced_gradient;
  auto step_for = [&](double mu) {
    Eigen::VectorXd scaled(n - m);
    for (int i = 0; i < n - m; ++i) scaled[i] = -coordinates[i] / (eigen.eigenvalues()[i] + mu);
    return Eigen::VectorXd(eigen.eigenvectors() * scaled);
  };
  const double spread = std::max(1.0, eigen.eigenvalues().cwiseAbs().maxCoeff());
  const double mu0 = std::max(0.0, -eigen.eigenvalues().minCoeff()) + 1e-12 * spread;
  TrustRegionStep out;
  out.reduced_gradient_norm = reduced_gradient.norm();
  Eigen::VectorXd u = step_for(mu0);
  if (u.norm() > radius) {
    double lo = mu0;
    double hi = mu0 + reduced_gradient.norm() / radius + 1.0;
    while (step_for(hi).norm() > radius) hi *= 2.0;
    constexpr int kBisections = 60;
    for (int it = 0; it < kBisections; ++it) {
      const double mid = 0.5 * (lo + hi);
      (step_for(mid).norm() > radius ? lo : hi) = mid;
    }
    u = step_for(hi);
    out.on_boundary = true;
  }
  out.d = z * u;
  return out;
}

void Polisher::MinimizeTime(Eigen::VectorXd* p, Report* report, const Progress& progress) const {
  const int n = static_cast<int>(p->size());
  double radius = options_.initial_radius;
  report->stop = Stop::kStepLimit;
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(n);
  gradient[0] = 1.0;
  std::vector<int> pinned;  // perigee rows held at the minimum: the working set
  Eigen::MatrixXd w;
  int steps_since_hessian = 0;
  // The linearisation the last step was taken from, for the quasi-Newton update.
  struct Previous {
    Eigen::VectorXd p;
    Eigen::MatrixXd jacobian;
    std::vector<int> rows;
    Eigen::VectorXd multipliers;
  };
  std::optional<Previous> previous;
  std::vector<double> accepted_tf = {(*p)[0]};
  for (int step = 0; step < options_.max_descent_steps; ++step) {
    Eigen::MatrixXd jacobian;
    Eigen::VectorXd values;
    std::vector<int> perigee_rows;
    std::vector<double> grid;
    if (!Linearize(*p, &jacobian, &values, &perigee_rows, report, &grid)) {
      report->stop = Stop::kPropagationFailed;
      break;
    }
    // Working set: the terminal rows and the perigees at the minimum. A perigee leaves it only
    // when its multiplier is negative and the step computed without it raises it: releasing on
    // the multiplier's sign alone lets the curvature term push it straight back down, and the
    // working set then cycles.
    std::erase_if(pinned, [&](int j) { return j >= values.size(); });
    std::vector<int> rows = {0, 1, 2, 3, 4, 5};
    for (int j = 6; j < values.size(); ++j) {
      if (values[j] < options_.active_margin) pinned.push_back(j);
    }
    std::sort(pinned.begin(), pinned.end());
    pinned.erase(std::unique(pinned.begin(), pinned.end()), pinned.end());
    rows.insert(rows.end(), pinned.begin(), pinned.end());
    Eigen::VectorXd multipliers =
        Select(jacobian, rows).transpose().completeOrthogonalDecomposition().solve(gradient);
    // The Hessian costs one linearisation per unknown; it changes slowly along the path, so it
    // is refreshed every hessian_refresh accepted steps and after a poor model prediction.
    if (w.size() == 0 || steps_since_hessian >= options_.hessian_refresh) {
      w = LagrangianHessian(*p, grid, jacobian, rows, multipliers, report);
      steps_since_hessian = 0;
    } else if (options_.quasi_newton && previous && previous->p != *p &&
               previous->jacobian.rows() == jacobian.rows()) {
      // The same constraints (the last step's working set) and multipliers at both ends.
      const Eigen::VectorXd s_step = *p - previous->p;
      const Eigen::VectorXd y =
          -(Select(jacobian, previous->rows) - Select(previous->jacobian, previous->rows))
               .transpose() *
          previous->multipliers;
      DampedBfgsUpdate(s_step, y, &w);
    }
    if (options_.quasi_newton) previous = Previous{*p, jacobian, rows, multipliers};
    TrustRegionStep trs = ReducedStep(Select(jacobian, rows), gradient, w, radius);
    while (true) {
      int most_negative = -1;
      for (std::size_t j = 6; j < rows.size(); ++j) {
        if (multipliers[j] < 0.0 &&
            (most_negative < 0 || multipliers[j] < multipliers[most_negative])) {
          most_negative = static_cast<int>(j);
        }
      }
      if (most_negative < 0) break;
      std::vector<int> reduced_rows = rows;
      reduced_rows.erase(reduced_rows.begin() + most_negative);
      TrustRegionStep candidate = ReducedStep(Select(jacobian, reduced_rows), gradient, w, radius);
      if (jacobian.row(rows[most_negative]).dot(candidate.d) <= 0.0) break;
      std::erase(pinned, rows[most_negative]);
      rows = std::move(reduced_rows);
      trs = std::move(candidate);
      multipliers =
          Select(jacobian, rows).transpose().completeOrthogonalDecomposition().solve(gradient);
    }
    report->projected_gradient = trs.reduced_gradient_norm;
    if (report->projected_gradient < options_.stationarity_tolerance) {
      report->stop = Stop::kKktPoint;
      break;
    }
    Eigen::VectorXd d = trs.d;
    // Ratio test of active-set methods: stop the step where the first perigee outside the
    // working set reaches the minimum in the linear model; it joins the set at the next step.
    double fraction = 1.0;
    int blocking = -1;
    for (int j = 6; j < values.size(); ++j) {
      if (std::find(rows.begin(), rows.end(), j) != rows.end()) continue;
      const double rate = jacobian.row(j).dot(d);
      if (rate < 0.0 && values[j] / -rate < fraction) {
        fraction = values[j] / -rate;
        blocking = j;
      }
    }
    d *= fraction;
    std::vector<int> trial_pinned = pinned;
    if (blocking >= 0) trial_pinned.push_back(blocking);
    const double predicted = -(gradient.dot(d) + 0.5 * d.dot(w * d));
    Eigen::VectorXd trial = *p + d;
    // The step is short (the trust region), so the step's own Jacobian serves the restoration
    // while it converges.
    Eigen::MatrixXd chord = jacobian;
    const bool restored = Correct(&trial,
                                  kZeroGoal,
                                  options_.newton_tolerance,
                                  options_.newton_max_iterations,
                                  /*move_tf=*/true,
                                  trial_pinned,
                                  report,
                                  &chord);
    const double actual = (*p)[0] - trial[0];
    const double ratio = predicted > 0.0 ? actual / predicted : -1.0;
    if (restored && actual > 0.0 && ratio > 0.1) {
      *p = std::move(trial);
      pinned = std::move(trial_pinned);
      ++report->descent_steps;
      ++steps_since_hessian;
      if (ratio < 0.25 && !options_.quasi_newton) steps_since_hessian = options_.hessian_refresh;
      accepted_tf.push_back((*p)[0]);
      const std::size_t k = accepted_tf.size();
      if (k > static_cast<std::size_t>(options_.stall_steps) &&
          accepted_tf[k - 1 - options_.stall_steps] - accepted_tf[k - 1] <
              options_.stall_tolerance) {
        report->stop = Stop::kStalled;
        break;
      }
      if (ratio > 0.75 && trs.on_boundary) radius = std::min(2.0 * radius, options_.max_radius);
      if (ratio < 0.25) radius *= 0.5;
      if (progress) {
        progress(Format("polish step %3d: tf %.9f  reduced gradient %.3e  radius %.2e  ratio %.2f",
                        report->descent_steps,
                        (*p)[0],
                        report->projected_gradient,
                        radius,
                        ratio));
      }
    } else {
      radius *= 0.25;
      if (radius < options_.min_radius) {
        report->stop = Stop::kMinimumRadius;
        break;
      }
    }
  }
  if (progress) {
    progress(Format("polish: tf %.9f after %d steps (%s)",
                    (*p)[0],
                    report->descent_steps,
                    std::string(ToString(report->stop)).c_str()));
  }
}

}  // namespace lt3b::approx
