#ifndef LT3B_APP_COMMANDS_H_
#define LT3B_APP_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <functional>

namespace lt3b::app {

// Each subcommand registers itself and returns the action to run once parsing succeeded; the
// action returns the process exit code and throws InputError for bad input.
using Action = std::function<int()>;

// The process's exit codes.
inline constexpr int kExitRunFailed = 1;  // a numerical failure the run reports, or its budget
inline constexpr int kExitBadInput = 2;   // InputError: the file, the field, what is allowed
// An exception other than InputError (out of memory, say): a bug or a resource limit, never the
// input's or the numerics' fault that 1 and 2 report.
inline constexpr int kExitUnforeseen = 3;

Action AddApproxCommand(CLI::App& app);
Action AddGuessCommand(CLI::App& app);
Action AddShootCommand(CLI::App& app);
Action AddScanCommand(CLI::App& app);
Action AddVerifyCommand(CLI::App& app);
Action AddPlotCommand(CLI::App& app);
Action AddHaloCommand(CLI::App& app);
Action AddFuelCommand(CLI::App& app);
Action AddSweepCommand(CLI::App& app);
Action AddFollowCommand(CLI::App& app);
Action AddExportCommand(CLI::App& app);
Action AddEphemerisCommand(CLI::App& app);
Action AddLadderCommand(CLI::App& app);

}  // namespace lt3b::app

#endif  // LT3B_APP_COMMANDS_H_
