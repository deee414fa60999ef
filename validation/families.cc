#include "validation/families.h"

#include <algorithm>
#include <cstdio>

#include "cr3bp/format.h"
#include "validation/compare.h"

namespace lt3b::validation {
namespace {

std::string Describe(const FamilyExtremal& e) {
  return Format(
      "N_rev %d, tf %.6f TU, %.1f km over the Earth", e.n_rev, e.tf, e.min_altitude.earth_km);
}

bool Holds(const FamilyExtremal& e, const std::optional<double>& required_km) {
  return CheckAltitudes(e.min_altitude, required_km) == AltitudeStatus::kHeld;
}

}  // namespace

std::string_view ToString(PublishedKind kind) {
  return kind == PublishedKind::kApproximate ? "approximate" : "indirect";
}

std::vector<FamilyExtremal> DistinctExtremals(std::vector<FamilyExtremal> extremals) {
  std::sort(extremals.begin(), extremals.end(), [](const auto& a, const auto& b) {
    return a.n_rev != b.n_rev ? a.n_rev < b.n_rev : a.tf < b.tf;
  });
  std::vector<FamilyExtremal> distinct;
  for (const FamilyExtremal& e : extremals) {
    if (!distinct.empty() && distinct.back().n_rev == e.n_rev &&
        SameExtremal(distinct.back().tf, e.tf)) {
      continue;
    }
    distinct.push_back(e);
  }
  return distinct;
}

PublishedAssessment AssessPublished(PublishedKind kind,
                                    const cr3bp::PublishedResult& published,
                                    const std::vector<FamilyExtremal>& extremals,
                                    const std::optional<double>& required_km) {
  PublishedAssessment a;
  a.kind = kind;
  a.published = published;
  for (const FamilyExtremal& e : extremals) {
    if (SameExtremal(e.tf, published.tf) && !a.reproduced) a.reproduced = e;
    if (e.n_rev == published.n_rev && (!a.same_count || e.tf < a.same_count->tf)) {
      a.same_count = e;
    }
    if (Holds(e, required_km) && (!a.fastest || e.tf < a.fastest->tf)) a.fastest = e;
    if (!a.fastest_any || e.tf < a.fastest_any->tf) a.fastest_any = e;
  }
  if (a.fastest && a.fastest_any && a.fastest_any->tf == a.fastest->tf) a.fastest_any.reset();

  const std::string subject = Format("the published %s tf %.6f TU (paper's N_rev %d)",
                                     std::string(ToString(kind)).c_str(),
                                     published.tf,
                                     published.n_rev);
  std::vector<std::string>& say = a.statements;
  if (a.reproduced) {
    say.push_back(Format("%s is our extremal of %s (%+.4f %%)",
                         subject.c_str(),
                         Describe(*a.reproduced).c_str(),
                         PercentError(published.tf, a.reproduced->tf)));
  }
  const bool same_count_reproduced =
      a.reproduced && a.same_count && a.reproduced->tf == a.same_count->tf;
  if (a.same_count && !same_count_reproduced) {
    const double pct = PercentError(published.tf, a.same_count->tf);
    const std::string against =
        Format("our extremal of the same count (%s)", Describe(*a.same_count).c_str());
    if (kind == PublishedKind::kIndirect) {
      say.push_back(
          Format("%s is %+.4f %% from %s: another extremal, unless the paper counts "
                 "revolutions otherwise",
                 subject.c_str(),
                 pct,
                 against.c_str()));
    } else if (published.tf < a.same_count->tf * (1.0 - kSameExtremalTfTolerance)) {
      say.push_back(
          Format("%s is %.4f %% below %s: no path of that family is faster than its "
                 "minimum-time extremal, so the published value is not achievable with "
                 "N_rev %d as we count revolutions (METHOD.md section 3.3)",
                 subject.c_str(),
                 -pct,
                 against.c_str(),
                 published.n_rev));
    } else {
      say.push_back(
          Format("%s is %+.4f %% from %s: achievable in that family, the extremal "
                 "being %.4f %% faster",
                 subject.c_str(),
                 pct,
                 against.c_str(),
                 -PercentError(a.same_count->tf, published.tf)));
    }
  } else if (!a.same_count) {
    say.push_back(
        Format("no converged extremal of N_rev %d was found: %s is not compared within "
               "its own count",
               published.n_rev,
               subject.c_str()));
  }
  const std::string limit = required_km ? Format("%g km over the Earth", *required_km)
                                        : std::string("above the Earth's surface");
  if (a.fastest) {
    say.push_back(
        Format("the fastest extremal that stays %s is %s: %+.4f %% against the "
               "published tf",
               limit.c_str(),
               Describe(*a.fastest).c_str(),
               PercentError(a.fastest->tf, published.tf)));
    if (a.fastest_any) {
      say.push_back(
          Format("faster still is %s (%+.4f %% against the published tf), but it "
                 "does not stay %s",
                 Describe(*a.fastest_any).c_str(),
                 PercentError(a.fastest_any->tf, published.tf),
                 limit.c_str()));
    }
  } else if (a.fastest_any) {
    say.push_back(
        Format("no converged extremal stays %s; the fastest, %s (%+.4f %% against the "
               "published tf), does not",
               limit.c_str(),
               Describe(*a.fastest_any).c_str(),
               PercentError(a.fastest_any->tf, published.tf)));
  } else {
    say.push_back("no converged extremal was found");
  }
  return a;
}

}  // namespace lt3b::validation
