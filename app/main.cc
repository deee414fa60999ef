// lt3b: low-thrust minimum-time transfers in the Earth-Moon CR3BP.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/commands.h"
#include "cr3bp/input_error.h"

int main(int argc, char** argv) {
  // Line-buffered even into a file or a pipe: long runs report their progress as it happens.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{"lt3b: minimum-time low-thrust GTO to L1-halo transfers in the Earth-Moon CR3BP"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, lt3b::app::Action>> actions;
  auto add = [&](lt3b::app::Action action) {
    actions.emplace_back(app.get_subcommands({}).back(), std::move(action));
  };
  add(lt3b::app::AddApproxCommand(app));
  add(lt3b::app::AddGuessCommand(app));
  add(lt3b::app::AddShootCommand(app));
  add(lt3b::app::AddScanCommand(app));
  add(lt3b::app::AddVerifyCommand(app));
  add(lt3b::app::AddPlotCommand(app));
  add(lt3b::app::AddHaloCommand(app));
  add(lt3b::app::AddFuelCommand(app));
  add(lt3b::app::AddSweepCommand(app));
  add(lt3b::app::AddFollowCommand(app));
  add(lt3b::app::AddExportCommand(app));
  add(lt3b::app::AddEphemerisCommand(app));
  add(lt3b::app::AddLadderCommand(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "lt3b: error: %s\n", e.what());
    return lt3b::app::kExitBadInput;
  }
  try {
    for (auto& [command, action] : actions) {
      if (command->parsed()) return action();
    }
  } catch (const lt3b::InputError& e) {
    std::fprintf(stderr, "lt3b: error: %s\n", e.what());
    return lt3b::app::kExitBadInput;
  } catch (const lt3b::RunFailure& e) {
    std::fprintf(stderr, "lt3b: error: %s\n", e.what());
    return lt3b::app::kExitRunFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lt3b: internal error: %s\n", e.what());
    return lt3b::app::kExitUnforeseen;
  }
  return lt3b::app::kExitBadInput;
}
