// `tendril gui --dump-state FILE`: the GUI's state as JSON (written every half second and at
// exit, atomically): camera matrices, the world as drawn and as the planner has it, the arm,
// finished drags with their pixels, planner timing and UI frame times. Tests and measurements
// read it; nothing reads it back into the app.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "app/gui/interaction.h"
#include "app/gui/picking.h"
#include "app/gui/teleop_input.h"
#include "app/gui/widget_rects.h"
#include "app/interface/interface_server.h"
#include "app/worker/worker_types.h"
#include "core/base/json_writer.h"

namespace tendril::app {

struct RecordedDrop {
  DropEvent drop;
  double time_s = 0;  // simulated time of the drop [s]
};

struct SessionRecord {
  const Snapshot* snapshot = nullptr;
  ViewProjection view;
  std::vector<RecordedDrop> drops;
  double frame_ms_mean = 0, frame_ms_p50 = 0, frame_ms_p99 = 0, frame_ms_max = 0;
  double work_ms_mean = 0, work_ms_p99 = 0;
  double scene_ms_mean = 0, swap_ms_mean = 0;
  long long frames = 0;
  std::string gl;  // renderer description
  std::vector<std::string> screenshots;
  // Panel widgets by name with their window-pixel rectangles (x0, y0, x1, y1), for a test's
  // clicks (GuiPanels::widgets), and the panel's last error (e.g. a mesh that did not load).
  std::map<std::string, std::array<float, 4>> widgets;
  // Which panel each widget is in, and the panels' rectangles (WidgetRects), for the layout test.
  std::map<std::string, std::string> widget_panels;
  std::map<std::string, PanelRect> panels;
  std::string scenario_choice;  // what the scenario drop-down shows
  std::string panel_error;
  const TeleopView* teleop = nullptr;          // the Input panel's devices and states
  const InterfaceStatus* interface = nullptr;  // the Interface panel's figures (gui --listen)
};

// Writes `record` to `path` (through path.tmp and a rename). False with *error on failure.
bool WriteSessionRecord(const std::string& path, const SessionRecord& record, std::string* error);

// The dump's "view" (width, height, row-major view and projection, eye): also the replay's.
void WriteViewJson(JsonWriter& w, const ViewProjection& vp);

}  // namespace tendril::app
