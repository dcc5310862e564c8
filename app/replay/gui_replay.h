// `tendril replay FILE` with a display: the recording on a timeline in the GUI's window. Play,
// pause, speed, scrub, single steps and jumps to events; the arm, target, trail and obstacles
// of the cycle under the playhead are drawn exactly as recorded, with the scenario in effect
// at that cycle (a GUI session may load others).
#pragma once

#include <string>
#include <vector>

#include "app/gui/gui_context.h"
#include "core/record/recording.h"
#include "core/world/scenario.h"

namespace tendril::app {

struct ReplayGuiOptions {
  std::string file;     // for the title and the state dump
  double at_s = 0;      // start position on the timeline [s]
  bool paused = false;  // start paused (default: playing)
  double speed = 1;     // recorded seconds per wall second
  int width = 1280;
  int height = 800;
  bool vsync = true;
  int msaa = -1;                  // -1: 4, or 0 on a software rasteriser
  std::string slice = "xz";       // none | xy | xz | yz
  double quit_after_s = 0;        // close by itself after this many wall seconds (0 = never)
  TimedScreenshot screenshot_at;  // --screenshot-at S:FILE
  std::string dump_state;         // JSON of the playhead and the cycle shown (every 0.2 s, at exit)
};

// `parts[k]` is the loaded scenario of rec.scenarios[k]. Returns the process exit code.
int RunReplayGui(const Recording& rec, const std::vector<Scenario>& parts,
                 const ReplayGuiOptions& options);

}  // namespace tendril::app
