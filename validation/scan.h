#ifndef LT3B_VALIDATION_SCAN_H_
#define LT3B_VALIDATION_SCAN_H_

// One minimum-time extremal per revolution count of a range (METHOD.md §5: the families), the
// work of `lt3b scan` and of the Python module's scan():
// 1. the guides: for each count N of the range, the approximate solver with N_rev fixed at N and
//    no altitude constraint (a seed held above the bound would belong to no family), and the
//    pipeline (shooting/shoot_pipeline.h) from it, each row keeping its count when it can;
// 2. the families: the rows' extremals without the bound, by their own count (two rows on one
//    count compared to shooting::kSameFamilyTf), and the counts no guide reached sought by
//    rotation from the nearest family (shooting/revolution_continuation.h);
// 3. under the case's bound, each family's extremal with its touches (the pipeline's last stage,
//    shooting::RespectAltitudeBound), and the fastest feasible one;
// 4. the published results against the families (validation/families.h);
// 5. with shoot.arrival "halo", each family's free-phase extremal from its bounded one
//    (shooting::FreeTheArrivalPhase), and the fastest of those that holds the altitude; the
//    steps above, and their fastest, are the fixed point's.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "approx/optimizer.h"
#include "cr3bp/case.h"
#include "shooting/revolution_continuation.h"
#include "shooting/shoot_pipeline.h"
#include "validation/families.h"

namespace lt3b::validation {

struct ScanOptions {
  int first_n_rev = 0;
  int last_n_rev = 0;
  // The guides' swarm.
  int threads = 0;  // 0: all cores; the result does not depend on it
  approx::Optimizer optimizer = approx::Optimizer::kDpso;
  shooting::ShootSettings shoot;
  bool rotation = true;  // reach the counts the guides missed by rotation
  // The stem of the files' names ("scan" gives scan_n5_approx.json, scan_n5_indirect.json, ...);
  // empty: ScanResult::files stays empty and the tables name no file.
  std::string file_stem;
  // The name InputError gives the directory the rows are resumed from (the command line's "--out").
  std::string out_field = "out";
  // One line as each stage ends (the guide, the shooting), and the long runs' progress (the
  // swarm's iterations, the curves' points).
  std::function<void(const std::string&)> report;
  std::function<void(const std::string&)> progress;
  // With file_stem: each row's files (name, text) handed over as the row ends, then its ledger
  // (<stem>_n<N>_row.json: the row's figures and files), so that a run cut short keeps the rows
  // it finished; and read, the files of an earlier run by name (none when absent): a row whose
  // ledger and files it returns is read back (its extremals re-integrated by their readers), not
  // run again. Both unset: the rows are run, and their files only returned in ScanResult::files.
  std::function<void(const std::string& name, const std::string& text)> write;
  std::function<std::optional<std::string>(const std::string& name)> read;
  // The caller's cancellation (the Python module's Ctrl-C), asked between swarm iterations,
  // pipeline stages and curve steps: once true, what is left is skipped and
  // ScanResult::interrupted says so. None by default.
  std::function<bool()> interrupt;
};

// A guide of the range: the approximate solution with N_rev fixed and the extremal shot from it.
struct ScanRow {
  int n_rev = 0;  // the count the guide was fixed at
  bool approx_feasible = false;
  double approx_tf = 0.0;
  bool shot = false;                    // the pipeline produced an extremal (converged or not)
  shooting::IndirectSolution solution;  // under the case's bound when it has one
  // The family's extremal that knows no bound, when the bound made a difference.
  std::optional<shooting::IndirectSolution> unconstrained;
  std::string method;  // shooting::SolveRecord::method
  std::string file;
};

// A family of the range: family.solution is its extremal as the family knows it (no bound: the
// rotations follow those), bounded the one under the case's bound, the same one when no perigee
// passes below the bound or the case has none. file holds bounded.
struct ScanFamily {
  shooting::Family family;
  shooting::IndirectSolution bounded;
  bool bound_active = false;  // bounded has touches and differs from family.solution
  std::string file;
  std::string unconstrained_file;  // family.solution's, when bound_active
  // With ScanOptions::shoot.arrival "halo": the family's free-phase extremal, freed from its
  // extremal under the case's bound (bounded), and its file.
  std::optional<shooting::IndirectSolution> free_phase;
  std::string free_phase_file;
};

struct ScanResult {
  std::vector<ScanRow> rows;
  std::vector<ScanFamily> families;  // by count
  // The counts no route reached, each with why (the rotations tried and where they stopped).
  std::vector<std::string> unreached;
  std::vector<shooting::Family> rotations_failed;
  std::optional<int> fastest_feasible_n_rev;  // its extremal: FastestFeasible()
  // With the arrival phase free: the family whose converged free-phase extremal is the fastest
  // that holds the case's altitude (its ScanFamily::free_phase).
  std::optional<int> fastest_free_phase_n_rev;
  std::vector<PublishedAssessment> assessments;
  // The rows' and families' files, (name, text), named from ScanOptions::file_stem.
  std::vector<std::pair<std::string, std::string>> files;
  bool interrupted = false;  // ScanOptions::interrupt ended it: rows and families are partial
  // The halo of a scan with the arrival phase free (ScanOptions::shoot.arrival "halo").
  std::optional<shooting::HaloArrival> arrival;

  // The fastest converged extremal that holds the case's altitude (bounded or not), if any.
  const shooting::IndirectSolution* FastestFeasible() const;
};

// Runs the scan on c (its minimum altitude, if any, is the bound). Bad options (an empty range, a
// population too small for the optimiser) are an InputError; numerical failures are rows and
// counts that did not converge.
ScanResult Scan(const cr3bp::Case& c, const ScanOptions& options);

// The scan's file (`lt3b scan --out scan.json`) and its Markdown page; c the case scanned.
nlohmann::json ToJson(const cr3bp::Case& c, const ScanResult& scan);
std::string ToMarkdown(const cr3bp::Case& c, const ScanResult& scan);
// The tables and verdicts as `lt3b scan` prints them at the end.
std::string ToText(const cr3bp::Case& c, const ScanResult& scan);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_SCAN_H_
