// `tendril gui [--scenario NAME|FILE] [--paused] [--rate HZ] [--dump-state FILE] ...`: the
// interactive window (docs/CONVENTIONS.md, Command line).
#include <iostream>
#include <memory>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "app/gui/gui_app.h"
#include "app/gui/gui_context.h"

namespace tendril::app {

void AddGuiCommand(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<GuiOptions>();
  auto size = std::make_shared<std::string>("1280x800");
  auto no_vsync = std::make_shared<bool>(false);
  auto plant = std::make_shared<std::string>("sim");
  auto screenshot_at = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("gui", "Open the interactive window (needs a display)");
  cmd->add_option("--scenario", opt->scenario, "Scenario name in config/scenarios, or a file")
      ->capture_default_str();
  AddSetOption(cmd, &opt->sets);
  cmd->add_flag("--paused", opt->paused, "Start with the simulation paused");
  cmd->add_option("--rate", opt->rate_hz, "Planner rate [Hz]")
      ->check(CLI::Range(10.0, 20000.0))
      ->capture_default_str();
  cmd->add_option("--dump-state", opt->dump_state,
                  "Write the session state as JSON to FILE (every 0.5 s and at exit)");
  cmd->add_option("--record", opt->record,
                  "Record every cycle and event (drags, parameters, faults) to FILE");
  cmd->add_option("--plant", *plant, "sim | emulator | prototype (also in the Plant panel)")
      ->check(CLI::IsMember({"sim", "emulator", "prototype"}))
      ->capture_default_str();
  cmd->add_option("--tracker", opt->tracker, "prototype: the NDI Aurora's serial device");
  cmd->add_option("--motors", opt->motors, "prototype: the EPOS4 line's serial device");
  cmd->add_option("--size", *size, "Window size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_flag("--no-vsync", *no_vsync, "Render as fast as possible (for measurements)");
  cmd->add_option("--quit-after", opt->quit_after_s, "Close the window after S seconds");
  cmd->add_option("--screenshot-dir", opt->screenshot_dir, "Folder of the screenshot button")
      ->capture_default_str();
  cmd->add_option("--screenshot-at", *screenshot_at,
                  "S:FILE - save a screenshot of the window S seconds after start");
  cmd->add_option("--overrun-hold-ms", opt->overrun_hold_ms,
                  "HOLD when a planner cycle wakes this many ms late (0 = never)");
  cmd->add_option("--realtime-priority", opt->realtime_priority,
                  "SCHED_FIFO priority of the planner thread, best effort (0 = normal)")
      ->capture_default_str();
  cmd->add_option("--slice", opt->slice, "Potential-field slice: none | xy | xz | yz")
      ->check(CLI::IsMember({"none", "xy", "xz", "yz"}))
      ->capture_default_str();
  cmd->add_option("--msaa", opt->msaa, "MSAA samples (default 4; 0 on software GL)");
  cmd->add_flag("!--no-spacemouse", opt->spacemouse,
                "Do not look for a SpaceMouse (spacenavd; docs/TELEOP.md)");
  cmd->add_flag("--spacemouse-orbit", opt->spacemouse_orbit,
                "The SpaceMouse cap's rotations orbit the camera");
  cmd->add_option("--listen", opt->listen,
                  "Serve the network interface on HOST:PORT (docs/INTERFACE.md; e.g. "
                  "127.0.0.1:5560, loopback only)");
  cmd->add_option("--state-rate", opt->state_rate_hz, "--listen: state publications per second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->callback([opt, size, no_vsync, plant, screenshot_at, exit_code] {
    std::string error;
    if (*plant == "prototype" && (opt->tracker.empty() || opt->motors.empty())) {
      std::cerr << "tendril gui: --plant prototype needs --tracker DEV and --motors DEV\n";
      *exit_code = kExitUsage;
      return;
    }
    opt->plant = *plant;
    if (!ParseSize(*size, &opt->width, &opt->height, &error)) {
      std::cerr << "tendril gui: " << error << "\n";
      *exit_code = kExitUsage;
      return;
    }
    opt->vsync = !*no_vsync;
    if (!screenshot_at->empty() && !ParseScreenshotAt(*screenshot_at, &opt->screenshot_at)) {
      std::cerr << "tendril gui: --screenshot-at '" << *screenshot_at
                << "': expected SECONDS:FILE\n";
      *exit_code = kExitUsage;
      return;
    }
    *exit_code = RunGui(*opt);
  });
}

int RunDefaultGui() { return RunGui(GuiOptions()); }

}  // namespace tendril::app
