// Subcommands of the `tendril` executable (docs/CONVENTIONS.md, Command line). Each Add*
// registers one subcommand on `app`; when it runs, its callback stores the process exit code
// (core/base/exit_codes.h) in *exit_code.
#pragma once

#include <CLI/CLI.hpp>

#include "core/base/exit_codes.h"

namespace tendril::app {

void AddFkCommand(CLI::App& app, int* exit_code);
void AddRunCommand(CLI::App& app, int* exit_code);
void AddScreenshotCommand(CLI::App& app, int* exit_code);
void AddGuiCommand(CLI::App& app, int* exit_code);
// The GUI with its defaults (bare `tendril` on a display).
int RunDefaultGui();
// Recordings: `replay` (timeline window, headless frames, --verify) and `plot` (paper figures).
void AddReplayCommand(CLI::App& app, int* exit_code);
void AddPlotCommand(CLI::App& app, int* exit_code);
void AddBenchCommand(CLI::App& app, int* exit_code);
void AddEmulateCommand(CLI::App& app, int* exit_code);
// `--set KEY=VALUE`, repeatable: scenario keys over the file's (docs/USER_GUIDE.md, Quick sweeps).
void AddSetOption(CLI::App* cmd, std::vector<std::string>* sets);
// `serve`: the planner without a window on the network interface (docs/INTERFACE.md).
void AddServeCommand(CLI::App& app, int* exit_code);
void AddCalibrateCommand(CLI::App& app, int* exit_code);

}  // namespace tendril::app
