#ifndef LT3B_APPROX_FOURIER_LAW_H_
#define LT3B_APPROX_FOURIER_LAW_H_

#include <vector>

namespace lt3b::approx {

// A finite Fourier series of eq. 24 in the phase x = pi t / tf:
//   f(x) = cos_terms[0]/2 + sum_{n=1..N} cos_terms[n] cos(n x) + sin_terms[n-1] sin(n x).
struct FourierSeries {
  std::vector<double> cos_terms;  // N + 1 values: a_0 .. a_N
  std::vector<double> sin_terms;  // N values:     b_1 .. b_N

  explicit FourierSeries(int order = 0) : cos_terms(order + 1, 0.0), sin_terms(order, 0.0) {}
  int order() const { return static_cast<int>(sin_terms.size()); }
  int size() const { return 2 * order() + 1; }

  double Value(double phase) const;
};

// The thrust-angle law of eq. 24: delta(t) in-plane from the transverse axis toward radial, phi(t)
// from +z. Coefficients are ordered [a_0..a_Nd, b_1..b_Nd, c_0..c_Np, d_1..d_Np] wherever they are
// handled as one vector, which is also the order of the solution file's "fourier" object.
struct FourierLaw {
  FourierSeries delta;
  FourierSeries phi;

  FourierLaw(int order_delta, int order_phi) : delta(order_delta), phi(order_phi) {}

  int size() const { return delta.size() + phi.size(); }

  // delta and phi at one phase, from one walk of the harmonics shared by both series (one cos and
  // one sin of the phase), bit-identical to delta.Value and phi.Value. With basis_delta and
  // basis_phi (delta.size() and phi.size() values) also d delta / d [a_0..a_Nd, b_1..b_Nd] and
  // d phi / d [c_0..c_Np, d_1..d_Np], the series' terms without their coefficients.
  void Evaluate(double phase,
                double* delta_value,
                double* phi_value,
                double* basis_delta = nullptr,
                double* basis_phi = nullptr) const;
  std::vector<double> Coefficients() const;
  void SetCoefficients(const double* coefficients);

  // The same law at orders at least its own, the new harmonics zero: the same angles at every
  // phase, so the same trajectory, with room for the polish to use the new terms.
  FourierLaw Raised(int order_delta, int order_phi) const;
};

}  // namespace lt3b::approx

#endif  // LT3B_APPROX_FOURIER_LAW_H_
