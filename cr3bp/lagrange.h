#ifndef LT3B_CR3BP_LAGRANGE_H_
#define LT3B_CR3BP_LAGRANGE_H_

namespace lt3b::cr3bp {

// Synodic x of the collinear Lagrange points for 0 < mu <= 1/2: L1 between the Earth and the Moon,
// L2 beyond the Moon. Both lie on y = z = 0, where the effective gravity of eq. 8 vanishes.
double LagrangeL1(double mu);
double LagrangeL2(double mu);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_LAGRANGE_H_
