#include "approx/fourier_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lt3b::approx {
namespace {

// Walks cos(n x), sin(n x) for n = 1..order by the angle-addition recurrence, so that a law
// costs one cos and one sin whatever its orders.
template <typename Visit>
void ForEachHarmonic(double phase, int order, Visit visit) {
  const double c1 = std::cos(phase);
  const double s1 = std::sin(phase);
  double cn = c1;
  double sn = s1;
  for (int n = 1; n <= order; ++n) {
    visit(n, cn, sn);
    const double next_c = cn * c1 - sn * s1;
    sn = sn * c1 + cn * s1;
    cn = next_c;
  }
}

// One series' share of a walk over the harmonics: its value and, when basis is set, its basis.
struct SeriesSum {
  SeriesSum(const FourierSeries& s, double* b) : series(s), basis(b), value(0.5 * s.cos_terms[0]) {
    if (basis != nullptr) basis[0] = 0.5;
  }
  void Add(int n, double cn, double sn) {
    const int order = series.order();
    if (n > order) return;
    value += series.cos_terms[n] * cn + series.sin_terms[n - 1] * sn;
    if (basis != nullptr) {
      basis[n] = cn;
      basis[order + n] = sn;
    }
  }

  const FourierSeries& series;
  double* basis;
  double value;
};

}  // namespace

double FourierSeries::Value(double phase) const {
  SeriesSum sum(*this, nullptr);
  ForEachHarmonic(phase, order(), [&](int n, double cn, double sn) { sum.Add(n, cn, sn); });
  return sum.value;
}

void FourierLaw::Evaluate(double phase,
                          double* delta_value,
                          double* phi_value,
                          double* basis_delta,
                          double* basis_phi) const {
  SeriesSum d(delta, basis_delta);
  SeriesSum p(phi, basis_phi);
  ForEachHarmonic(phase, std::max(delta.order(), phi.order()), [&](int n, double cn, double sn) {
    d.Add(n, cn, sn);
    p.Add(n, cn, sn);
  });
  *delta_value = d.value;
  *phi_value = p.value;
}

std::vector<double> FourierLaw::Coefficients() const {
  std::vector<double> out;
  out.reserve(size());
  for (const FourierSeries* series : {&delta, &phi}) {
    out.insert(out.end(), series->cos_terms.begin(), series->cos_terms.end());
    out.insert(out.end(), series->sin_terms.begin(), series->sin_terms.end());
  }
  return out;
}

void FourierLaw::SetCoefficients(const double* coefficients) {
  for (FourierSeries* series : {&delta, &phi}) {
    std::copy_n(coefficients, series->cos_terms.size(), series->cos_terms.begin());
    coefficients += series->cos_terms.size();
    std::copy_n(coefficients, series->sin_terms.size(), series->sin_terms.begin());
    coefficients += series->sin_terms.size();
  }
}

FourierLaw FourierLaw::Raised(int order_delta, int order_phi) const {
  if (order_delta < delta.order() || order_phi < phi.order()) {
    throw std::invalid_argument("FourierLaw::Raised: orders may only grow");
  }
  FourierLaw raised(order_delta, order_phi);
  std::copy(delta.cos_terms.begin(), delta.cos_terms.end(), raised.delta.cos_terms.begin());
  std::copy(delta.sin_terms.begin(), delta.sin_terms.end(), raised.delta.sin_terms.begin());
  std::copy(phi.cos_terms.begin(), phi.cos_terms.end(), raised.phi.cos_terms.begin());
  std::copy(phi.sin_terms.begin(), phi.sin_terms.end(), raised.phi.sin_terms.begin());
  return raised;
}

}  // namespace lt3b::approx
