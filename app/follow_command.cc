// lt3b follow: a family of minimum-time extremals followed in thrust from an indirect file to
// another thrust level (shooting/thrust_continuation.h), the case's altitude bound applied there.

#include <cstdio>
#include <string>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/json_io.h"
#include "shooting/shoot_pipeline.h"
#include "shooting/solution_io.h"

namespace lt3b::app {
namespace {

// The thrust path, one row per accepted point.
std::string PathCsv(const shooting::ThrustContinuationSummary& summary) {
  std::string out = "thrust_n,tf_tu,dtf_dthrust_tu_per_n,corrector_iterations,turning\n";
  for (const shooting::ThrustPathPoint& p : summary.path) {
    out += Format("%.17g,%.17g,%.17g,%d,%d\n",
                  p.thrust_n,
                  p.tf,
                  p.dtf_dthrust,
                  p.corrector_iterations,
                  p.turning ? 1 : 0);
  }
  return out;
}

}  // namespace

Action AddFollowCommand(CLI::App& app) {
  struct Flags {
    std::string case_name, from, out, path_csv;
    double to_thrust_n = 0.0;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "follow", "follow the family of an indirect file in thrust to another thrust level");
  AddCaseOption(cmd, &flags->case_name)->required();
  cmd->add_option("--from",
                  flags->from,
                  "converged indirect file of the case without touches (lt3b shoot --out, or the "
                  "_unconstrained file beside a bounded one)")
      ->required();
  cmd->add_option("--to-thrust-n", flags->to_thrust_n, "the thrust to reach, N, in (0.5, 50]")
      ->required();
  cmd->add_option("--out", flags->out, "write the indirect solution at the new thrust here");
  cmd->add_option("--path-csv", flags->path_csv, "write the thrust path (T, tf, dtf/dT) here");

  return [flags]() {
    CaseOptions case_options;
    case_options.case_name = flags->case_name;
    const cr3bp::Case from_case = ResolveCase(case_options);
    const cr3bp::Case at = cr3bp::CaseAtThrust(from_case, flags->to_thrust_n, "--to-thrust-n");
    const shooting::RecordedExtremal start = ReadFollowStart(from_case, flags->from, "--from");
    const double from_thrust_n = from_case.spacecraft.thrust_n;
    std::printf("case %s from %s: N_rev %d, tf %.9f TU at %g N, to %g N\n",
                from_case.name.c_str(),
                flags->from.c_str(),
                start.solution.reintegration.n_rev,
                start.solution.tf,
                from_thrust_n,
                flags->to_thrust_n);
    shooting::PipelineOptions options = shooting::ShootSettings{}.ToPipelineOptions();
    options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    shooting::ThrustFollowSummary summary;
    const shooting::IndirectSolution solution =
        shooting::FollowInThrust(shooting::ShootingProblem::FromCase(at),
                                 start.solution,
                                 from_thrust_n,
                                 flags->to_thrust_n,
                                 options,
                                 shooting::ThrustContinuationOptions{},
                                 &summary);
    if (!flags->path_csv.empty()) WriteFileAtomically(flags->path_csv, PathCsv(summary.thrust));
    const shooting::ThrustContinuationTermination end = summary.thrust.termination;
    if (end != shooting::ThrustContinuationTermination::kConverged &&
        end != shooting::ThrustContinuationTermination::kNotConverged) {
      std::printf("%s\n", summary.thrust.message.c_str());
      return kExitRunFailed;  // the curve did not reach the thrust: nothing to write
    }
    shooting::SolveRecord record = summary.record;
    record.source = flags->from;
    std::printf("%s: %s, N_rev %d, tf %.9f TU, m_p %.6f\n",
                record.method.c_str(),
                std::string(shooting::ToString(record.status)).c_str(),
                solution.reintegration.n_rev,
                solution.tf,
                solution.m_p);
    if (!flags->out.empty()) {
      WriteFileAtomically(flags->out, json_io::Dump(shooting::ToJson(solution, record, at)));
      // The family's extremal without the bound, from which the next level is followed.
      if (summary.unconstrained) {
        std::string beside = flags->out;
        if (beside.size() > 5 && beside.ends_with(".json")) beside.resize(beside.size() - 5);
        beside += "_unconstrained.json";
        WriteFileAtomically(
            beside,
            json_io::Dump(shooting::UnconstrainedToJson(*summary.unconstrained, record, at)));
        std::printf("the extremal without the bound: %s\n", beside.c_str());
      }
    }
    return summary.IsSolutionUsable() ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
