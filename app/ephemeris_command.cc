// lt3b ephemeris: a CR3BP extremal taken to the Earth-Moon-Sun model at an epoch, open loop and
// re-converged (validation/ephemeris_transfer.h).

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "app/commands.h"
#include "app/options.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "ephemeris/epoch.h"
#include "validation/ephemeris_transfer.h"

namespace lt3b::app {

Action AddEphemerisCommand(CLI::App& app) {
  struct Flags {
    std::string from, epoch, out, case_name;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "ephemeris",
      "a CR3BP minimum-time or minimum-fuel extremal in the Earth-Moon-Sun ephemeris model at an "
      "epoch: its open-loop miss, then re-converged by continuation from the CR3BP");
  cmd->add_option("--from",
                  flags->from,
                  "indirect solution file without touches, or a bang-bang fuel file (JSON)")
      ->required();
  cmd->add_option("--epoch", flags->epoch, "departure epoch, TDB, e.g. 2027-01-15T00:00:00")
      ->required();
  cmd->add_option("--out", flags->out, "output directory: ephemeris.json, ephemeris.md, plots")
      ->required();
  AddCaseOption(cmd, &flags->case_name, "default: the file's \"case\"");

  return [flags]() {
    const ephemeris::Epoch epoch = ephemeris::ParseEpoch(flags->epoch, "--epoch");
    const json_io::Json document = json_io::Parse(ReadFile(flags->from), flags->from);
    const cr3bp::Case c = CaseOfFile(flags->case_name, document, flags->from);
    validation::EphemerisTransferOptions options;
    options.epoch_field = "--epoch";
    const json_io::Reader file(document, flags->from);
    const std::string kind = file.String("kind");
    if (kind != "indirect" && kind != "fuel") {
      file.Fail("kind",
                "must be \"indirect\" or \"fuel\" (a CR3BP minimum-time or minimum-fuel "
                "extremal) to be taken to the ephemeris model, got \"" +
                    kind + "\"");
    }
    // Each runner reads and checks its file whole before anything is written.
    std::string json, report;
    std::function<validation::PlotResult(const std::string&)> plot;
    bool usable = false;
    if (kind == "fuel") {
      auto transfer = std::make_shared<validation::EphemerisFuelTransfer>(
          validation::RunEphemerisFuelTransfer(document, flags->from, c, epoch, options));
      json = json_io::Dump(validation::EphemerisFuelTransferToJson(*transfer, c, options));
      report = validation::EphemerisFuelTransferReport(*transfer, c);
      plot = [transfer, &c](const std::string& dir) {
        return validation::PlotEphemerisFuelTransfer(*transfer, c, dir);
      };
      usable = transfer->continuation.IsSolutionUsable();
    } else {
      auto transfer = std::make_shared<validation::EphemerisTransfer>(
          validation::RunEphemerisTransfer(document, flags->from, c, epoch, options));
      json = json_io::Dump(validation::EphemerisTransferToJson(*transfer, c, options));
      report = validation::EphemerisTransferReport(*transfer, c);
      plot = [transfer, &c](const std::string& dir) {
        return validation::PlotEphemerisTransfer(*transfer, c, dir);
      };
      usable = transfer->continuation.IsSolutionUsable();
    }
    const std::filesystem::path dir(flags->out);
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError("--out: cannot create " + dir.string() + ": " + error.message());
    WriteFileAtomically((dir / "ephemeris.json").string(), json);
    WriteFileAtomically((dir / "ephemeris.md").string(), report);
    const validation::PlotResult plots = plot(dir.string());
    std::printf("%s\n", report.c_str());
    if (!plots.message.empty()) std::printf("%s\n", plots.message.c_str());
    std::printf("wrote ephemeris.json, ephemeris.md and the plots in %s\n", dir.string().c_str());
    return usable ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
