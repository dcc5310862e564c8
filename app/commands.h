// Subcommands of the `tendril` executable (DESIGN.md 5). Each Add* registers one subcommand on
// `app`; when it runs, its callback stores the process exit code in *exit_code
// (0 success, 2 bad usage or bad input file, 3 runtime fault).
#pragma once

#include <CLI/CLI.hpp>

namespace tendril::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitFault = 3;

void AddFkCommand(CLI::App& app, int* exit_code);
void AddRunCommand(CLI::App& app, int* exit_code);
void AddScreenshotCommand(CLI::App& app, int* exit_code);
void AddGuiCommand(CLI::App& app, int* exit_code);
// The GUI with its defaults (bare `tendril` on a display).
int RunDefaultGui();
// `replay` and `plot` (recordings).
void AddReplayCommands(CLI::App& app, int* exit_code);
void AddBenchCommand(CLI::App& app, int* exit_code);
void AddEmulateCommand(CLI::App& app, int* exit_code);

}  // namespace tendril::app
