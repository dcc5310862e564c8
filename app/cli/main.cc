// The `tendril` executable: one binary for the GUI, headless runs, tools and emulators.
#include <cstdlib>
#include <iostream>

#include "app/cli/commands.h"

int main(int argc, char** argv) {
  using namespace tendril;
  using namespace tendril::app;
  CLI::App app{"Tendril: real-time planning and teleoperation of continuum robots"};
  app.set_version_flag("--version", std::string("tendril ") + TENDRIL_VERSION);
  app.require_subcommand(0, 1);
  int exit_code = kExitOk;
  AddFkCommand(app, &exit_code);
  AddRunCommand(app, &exit_code);
  AddScreenshotCommand(app, &exit_code);
  AddGuiCommand(app, &exit_code);
  AddReplayCommand(app, &exit_code);
  AddPlotCommand(app, &exit_code);
  AddBenchCommand(app, &exit_code);
  AddEmulateCommand(app, &exit_code);
  AddServeCommand(app, &exit_code);
  AddCalibrateCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  if (app.get_subcommands().empty()) {
    // Bare `tendril`: the GUI on a display, else help and a headless hint.
    if (std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY")) return RunDefaultGui();
    std::cout << app.help();
    std::cout << "\nNo display found: try a headless run, e.g.\n"
                 "  tendril run --scenario a1-moving-obstacles\n";
  }
  return exit_code;
}
