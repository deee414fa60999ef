#ifndef LT3B_CR3BP_LAGRANGE_H_
#define LT3B_CR3BP_LAGRANGE_H_

#include <string>
#include <string_view>

namespace lt3b::cr3bp {

// Synodic x of the collinear Lagrange points for 0 < mu <= 1/2: L1 between the Earth and the Moon,
// L2 beyond the Moon. Both lie on y = z = 0, where the effective gravity of eq. 8 vanishes.
double LagrangeL1(double mu);
double LagrangeL2(double mu);

// The collinear points with the halo families that lt3b builds (cr3bp/halo.h).
enum class LagrangePoint { kL1, kL2 };
// Northern halos have their largest excursion from z = 0 above it, southern ones below (the
// family's mirror images in z = 0; the convention of Howell 1984 and of the L2 "southern" NRHOs).
// The largest |z| falls at the reference crossing about L1 and half a period later about L2.
enum class HaloBranch { kNorthern, kSouthern };
std::string_view ToString(LagrangePoint point);  // "L1", "L2"
std::string_view ToString(HaloBranch branch);    // "north", "south"
// "L1" or "L2"; otherwise an InputError "<field> must be L1 or L2 (the collinear points with halo
// families that lt3b builds), got '<text>'".
LagrangePoint ParseLagrangePoint(std::string_view text, const std::string& field);
// "north" or "south"; otherwise an InputError naming field.
HaloBranch ParseHaloBranch(std::string_view text, const std::string& field);

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_LAGRANGE_H_
