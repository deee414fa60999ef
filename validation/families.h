#ifndef LT3B_VALIDATION_FAMILIES_H_
#define LT3B_VALIDATION_FAMILIES_H_

// The revolution families of one case side by side (lt3b scan), and what they say of a published
// result: whether its tf is reachable in the family of its revolution count, and how far the
// fastest family is from it. METHOD.md §5: minimum-time extremals come one family per revolution
// count, some faster than the published value, some through the Earth.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/trajectory.h"

namespace lt3b::validation {

// A converged extremal of a scan.
struct FamilyExtremal {
  int n_rev = 0;    // the extremal's own count (METHOD.md §3.3), not the one its seed was fixed at
  double tf = 0.0;  // TU
  double m_p = 0.0;
  cr3bp::Altitudes min_altitude;
};

// One extremal per distinct solution, in N_rev then tf order: two seeds often shoot to the same
// extremal (same N_rev, SameExtremal tf), which then counts once.
std::vector<FamilyExtremal> DistinctExtremals(std::vector<FamilyExtremal> extremals);

// Which column of the paper's table a published result is: an approximate tf is a flown path, so
// it cannot beat the minimum time of its family; an indirect one is an extremal, reproduced or
// not.
enum class PublishedKind { kApproximate, kIndirect };
std::string_view ToString(PublishedKind kind);  // "approximate", "indirect"

// A published result against the extremals of a scan. Every field is read in our revolution
// counting; the published N_rev is the paper's own.
struct PublishedAssessment {
  PublishedKind kind = PublishedKind::kApproximate;
  cr3bp::PublishedResult published;
  std::optional<FamilyExtremal> reproduced;   // the extremal whose tf is the published one
  std::optional<FamilyExtremal> same_count;   // the extremal with N_rev = published.n_rev
  std::optional<FamilyExtremal> fastest;      // fastest that holds the required altitude
  std::optional<FamilyExtremal> fastest_any;  // fastest of all, when it is not `fastest`
  // The verdict in plain words, one sentence each, for the scan's table and report.
  std::vector<std::string> statements;
};

// extremals as DistinctExtremals returns them; required_km is the case's minimum altitude over
// the Earth (nullopt: the surface).
PublishedAssessment AssessPublished(PublishedKind kind,
                                    const cr3bp::PublishedResult& published,
                                    const std::vector<FamilyExtremal>& extremals,
                                    const std::optional<double>& required_km);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_FAMILIES_H_
