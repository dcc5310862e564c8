// The GUI's ImGui panels: the always-visible run bar (HOLD / e-stop, pause, step, reset, speed,
// screenshot), the scenario and planner panel, the world editor and the view toggles. Panels
// read a snapshot and the UI-side world, and report what the operator asked for in
// PanelActions; they never talk to the worker or the window.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/interaction.h"
#include "app/gui/record_again.h"
#include "app/gui/view_controller.h"
#include "app/gui/widget_rects.h"
#include "app/scene/scene_builder.h"
#include "app/worker/worker_types.h"

namespace tendril::app {

struct VisToggles {
  SlicePlane slice = SlicePlane::kXZ;
  bool slice_arrows = true;
  bool shells = true;
  bool psps = true;
  bool tendons = true;
  bool handles = true;
  bool target_path = true;
  bool guide_path = true;  // the global guide's path in effect: tip curve and ghost arms
  bool ground = true;
  bool axes = true;
};

// What the operator asked for this frame.
struct PanelActions {
  std::string load_scenario;  // name or path
  std::string save_path;
  std::optional<PlannerParams> params;
  std::optional<bool> paused;
  bool step = false;
  bool reset = false;
  std::optional<double> speed;
  bool hold = false;
  bool rearm = false;
  bool screenshot = false;
  bool quit = false;
  bool world_edited = false;  // obstacles added, deleted or edited in the panel
  bool target_edited = false;
  std::optional<ViewPreset> preset;
  bool reset_view = false;
  std::optional<std::string> plant;  // sim | emulator | prototype
  std::string plant_tracker, plant_motors;
  std::string record_to;  // go on recording into this file (the banner's Record to another file)
};

// The view toggles (layers, field slice) and camera presets; also the replay's.
void DrawViewPanel(VisToggles* vis, PanelActions* out);

class GuiPanels {
 public:
  GuiPanels();
  // The run bar at the top: always visible.
  void DrawRunBar(const Snapshot& s, PanelActions* out);
  // The left panel: scenario, planner, world, view.
  void DrawControls(const Snapshot& s, WorldEdit* world, Interaction* interaction, VisToggles* vis,
                    PanelActions* out);
  // A status line (last save / screenshot / error) shown in the run bar.
  void SetStatus(const std::string& status) { status_ = status; }
  // Named widgets' window-pixel rectangles as last drawn (for --dump-state), and the obstacle
  // form's last error ("" when the last Add worked).
  const std::map<std::string, std::array<float, 4>>& widgets() const { return rects_.items(); }
  // Every panel's rectangle and its widgets' (the Metrics window records into it too).
  WidgetRects* rects() { return &rects_; }
  const WidgetRects& rects() const { return rects_; }
  const std::string& add_error() const { return add_error_; }
  // What the scenario drop-down shows (the loaded scenario's name when it is a shipped one).
  const std::string& scenario_choice() const { return scenario_preview_; }
  // Why the last edit of the selected obstacle was refused ("" when it was applied).
  const std::string& edit_error() const { return edit_error_; }
  // Why the banner's Record to another file refused the path typed ("" when it did not).
  const std::string& record_again_error() const { return record_again_.problem(); }

 private:
  void DrawScenario(const Snapshot& s, PanelActions* out);
  void DrawPlanner(const Snapshot& s, PanelActions* out);
  void DrawWorld(const Snapshot& s, WorldEdit* world, Interaction* interaction, PanelActions* out);
  // The obstacle list with the selection's fields, and the form that adds one of any kind.
  void DrawObstacles(const Snapshot& s, WorldEdit* world, Interaction* interaction,
                     PanelActions* out);
  // A mesh's scale (its file loaded again on Enter); true when it changed.
  bool DrawMeshScale(int index, WorldObstacle* o);
  void DrawAddObstacle(const Snapshot& s, WorldEdit* world, Interaction* interaction,
                       PanelActions* out);
  void DrawPlant(const Snapshot& s, PanelActions* out);
  void DrawLink(const Snapshot& s);
  void DrawHoldReason(const Snapshot& s);

  std::vector<std::string> scenarios_;
  int scenario_index_ = 0;                    // -1: the loaded scenario is not a shipped one
  const Scenario* shown_scenario_ = nullptr;  // the scenario the drop-down was set for
  std::string scenario_preview_;
  char load_path_[256] = "";
  char save_path_[256] = "";
  char tracker_dev_[128] = "/dev/ttyUSB0";
  bool was_fault_hold_ = false;  // the Plant panel opens when a fault's HOLD begins
  char motors_dev_[128] = "/dev/ttyUSB1";
  PlannerParams params_;
  uint64_t params_seen_snapshot_ = 0;
  int params_idle_frames_ = 1000;
  float speed_ = 1.0f;
  NewObstacleSpec new_obstacle_;
  char new_obstacle_file_[256] = "";
  std::string add_error_;   // why the last Add failed, shown under the form
  std::string edit_error_;  // why the last edit of the selection failed, shown under its fields
  char scale_text_[32] = "";
  int scale_text_for_ = -1;   // the obstacle scale_text_ shows
  double scale_text_of_ = 0;  // the scale it was filled from
  WidgetRects rects_;
  RecordAgain record_again_;  // the failed recording's banner: record to another file
  // Remembers the last ImGui item's rectangle as rects_'s item `name`.
  void Remember(const char* name);
  std::string status_;
};

}  // namespace tendril::app
