// `tendril gui`: the interactive application, a composition of parts with one job each — the
// window (GLFW), the renderer and ImGui layer, the planner worker, the camera, the interaction
// state machine, the panels, the plots and the session record. The loop is the one place where
// they meet: snapshot in, intents out.
#pragma once

#include <memory>
#include <string>

#include "app/gui/gui_context.h"

namespace tendril::app {

struct GuiOptions {
  std::string scenario = "wholebody-demo";  // the whole-body mode
  std::vector<std::string> sets;            // --set KEY=VALUE on the first scenario
  bool paused = false;
  double rate_hz = 1000;        // planner rate
  std::string dump_state;       // JSON session record (every 0.5 s and at exit)
  std::string plant = "sim";    // sim | emulator | prototype (switched to before the first cycle)
  std::string tracker, motors;  // prototype serial devices
  std::string record;           // binary recording of every cycle and event (tendril replay/plot)
  int width = 1280;
  int height = 800;
  bool vsync = true;
  double quit_after_s = 0;  // close by itself after this many wall seconds (0 = never)
  std::string screenshot_dir = ".";
  TimedScreenshot screenshot_at;  // --screenshot-at S:FILE
  double overrun_hold_ms = 0;     // HOLD when a planner cycle wakes this late (0 = never)
  int realtime_priority = 10;     // SCHED_FIFO priority of the planner thread (0 = normal)
  std::string slice = "xz";       // field slice: none | xy | xz | yz
  int msaa = -1;                  // MSAA samples; -1 = 4, or 0 on a software rasteriser
  bool spacemouse = true;         // look for spacenavd (docs/TELEOP.md)
  bool spacemouse_orbit = false;  // the cap's rotations orbit the camera
  // The network interface (docs/INTERFACE.md): HOST:PORT, or "" for none.
  std::string listen;
  double state_rate_hz = 250;
};

// Runs the GUI until the window closes or Ctrl+Q; returns the process exit code.
int RunGui(const GuiOptions& options);

}  // namespace tendril::app
