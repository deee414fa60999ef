// lt3b export: a solution file as a CCSDS OEM 2.0 ephemeris at an epoch
// (validation/oem_export.h).

#include <cstdio>

#include "app/commands.h"
#include "app/options.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/json_io.h"
#include "ephemeris/epoch.h"
#include "validation/oem_export.h"

namespace lt3b::app {

Action AddExportCommand(CLI::App& app) {
  struct Flags {
    std::string from, epoch, format, out, case_name;
    validation::OemOptions options;
  };
  auto flags = std::make_shared<Flags>();
  flags->options.step_field = "--step-s";
  flags->options.epoch_field = "--epoch";
  CLI::App* cmd = app.add_subcommand(
      "export", "a transfer as a CCSDS OEM 2.0 (KVN) ephemeris in EME2000 at an epoch (TDB)");
  cmd->add_option("--from", flags->from, "approx or indirect solution file (JSON)")->required();
  cmd->add_option("--epoch", flags->epoch, "departure epoch, TDB, e.g. 2027-01-15T00:00:00")
      ->required();
  cmd->add_option("--format", flags->format, "oem (the only format)")
      ->required()
      ->check(CLI::IsMember({"oem"}));
  cmd->add_option("--out", flags->out, "the OEM file to write")->required();
  cmd->add_option("--step-s",
                  flags->options.step_s,
                  "seconds between data lines (and the end point); default 120");
  AddCaseOption(cmd, &flags->case_name, "default: the file's \"case\"");

  return [flags]() {
    const ephemeris::Epoch epoch = ephemeris::ParseEpoch(flags->epoch, "--epoch");
    const json_io::Json document = json_io::Parse(ReadFile(flags->from), flags->from);
    const cr3bp::Case c = CaseOfFile(flags->case_name, document, flags->from);
    flags->options.creation_date = validation::CreationDateNow();
    const validation::OemExport result =
        validation::ExportOem(document, flags->from, c, epoch, flags->options);
    WriteFileAtomically(flags->out, result.text);
    std::printf("%s: %s, tf %.6f TU, %d states from %s to %s TDB\nwrote %s\n",
                flags->from.c_str(),
                result.kind.c_str(),
                result.tf,
                result.data_lines,
                result.start_time.c_str(),
                result.stop_time.c_str(),
                flags->out.c_str());
    return 0;
  };
}

}  // namespace lt3b::app
