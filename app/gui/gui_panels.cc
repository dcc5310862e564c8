#include "app/gui/gui_panels.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/base/overloaded.h"
#include "core/planner/param_table.h"
#include "core/planner/planner_presets.h"

namespace tendril::app {
namespace {

void Tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

bool DragDouble(const char* label, double* v, double speed, double lo, double hi,
                const char* format, const char* tip) {
  const bool changed = ImGui::DragScalar(label, ImGuiDataType_Double, v, static_cast<float>(speed),
                                         &lo, &hi, format, ImGuiSliderFlags_AlwaysClamp);
  Tip(tip);
  return changed;
}

bool DragVec3(const char* label, Vec3* v, double speed, const char* tip) {
  double a[3] = {v->x(), v->y(), v->z()};
  const bool changed = ImGui::DragScalarN(label, ImGuiDataType_Double, a, 3,
                                          static_cast<float>(speed), nullptr, nullptr, "%.4f");
  Tip(tip);
  if (changed) *v = Vec3(a[0], a[1], a[2]);
  return changed;
}

// The labels right of the Controls panel's fields (without ImGui's "##id" suffixes): the
// panel is as wide as its fields and the widest of them, so that no label is cut.
float ControlsLabelWidth() {
  std::vector<const char*> labels = {"speed [m/s]", "line end",     "radius [m]", "normal",
                                     "centre",      "point radius", "velocity",   "scale",
                                     "length",      "box size",     "mesh scale", "field slice",
                                     "target"};
  for (const ParamRow& row : PlannerParamTable()) {
    if (row.gui.section != GuiSection::kHidden && !(row.choice && row.choice->checkbox))
      labels.push_back(row.gui.label ? row.gui.label : row.name);
  }
  float width = 0;
  for (const char* l : labels) width = std::max(width, ImGui::CalcTextSize(l, nullptr, true).x);
  return width;
}

constexpr float kControlsFieldWidth = 170;  // the value part of every field [px]

}  // namespace

GuiPanels::GuiPanels() { scenarios_ = ListScenarios(); }

void GuiPanels::Remember(const char* name) { rects_.Item(name); }

void GuiPanels::DrawRunBar(const Snapshot& s, PanelActions* out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + 8, vp->Pos.y + 6), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.9f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove;
  ImGui::Begin("##runbar", nullptr, flags);
  rects_.Panel("runbar");
  // HOLD / e-stop: red while armed, green re-arm while holding. Space does the same.
  if (!s.holding) {
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.1f, 0.1f, 1));
    ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.9f, 0.15f, 0.15f, 1));
    if (ImGui::Button("  HOLD / E-STOP  ")) out->hold = true;
    Tip("Ramp every tendon velocity to zero and stay stopped until re-armed (space bar)");
  } else {
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.1f, 0.55f, 0.2f, 1));
    ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.15f, 0.7f, 0.25f, 1));
    if (ImGui::Button("  RE-ARM  ")) out->rearm = true;
    Tip("Leave HOLD and let the planner move the arm again (space bar)");
  }
  ImGui::PopStyleColor(2);
  ImGui::SameLine();
  if (ImGui::Button(s.paused ? "Run" : "Pause")) out->paused = !s.paused;
  Tip("Pause or resume the simulation (P)");
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.paused);
  if (ImGui::Button("Step")) out->step = true;
  Tip("One planner cycle while paused (N)");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Reset")) out->reset = true;
  Tip("Restart from the initial arm state and t = 0, keeping the world as edited");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::SliderFloat("speed", &speed_, 0.05f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic)) {
    out->speed = speed_;
  }
  Tip("Simulated seconds per wall-clock second");
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) out->screenshot = true;
  Tip("Save the window as a PNG (in the current folder)");
  ImGui::SameLine();
  const char* state = s.holding ? "HOLD" : s.paused ? "PAUSED" : "RUNNING";
  const ImVec4 color = s.holding  ? ImVec4(1, 0.35f, 0.3f, 1)
                       : s.paused ? ImVec4(1, 0.85f, 0.3f, 1)
                                  : ImVec4(0.4f, 1, 0.5f, 1);
  ImGui::TextColored(color, "%s  t = %.2f s", state, s.time_s);
  Remember("runbar-state");
  if (s.holding && s.hold.cause != HoldCause::kNone) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "HOLD: %s %s", HoldCauseName(s.hold.cause),
                       s.hold.detail);
  }
  if (!status_.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("| %s", status_.c_str());
  }
  if (s.recording_failure[0]) {
    // The recording stopped (docs/CONVENTIONS.md, Recordings: failures): a red banner while the
    // run goes on, with what the file holds on its second line (it may be wider than the
    // window), and on its first the button that records on into another file.
    const ImGuiStyle& style = ImGui::GetStyle();
    const float height = ImGui::GetFrameHeightWithSpacing() +
                         ImGui::GetTextLineHeightWithSpacing() + 2 * style.WindowPadding.y;
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.55f, 0.05f, 0.05f, 1));
    ImGui::BeginChild("recording-failed", ImVec2(0, height), false,
                      ImGuiWindowFlags_AlwaysUseWindowPadding);
    ImGui::AlignTextToFramePadding();
    ImGui::TextColored(ImVec4(1, 1, 1, 1), "RECORDING STOPPED");
    Tip("The run goes on without a recording; the file holds what the line below says.");
    ImGui::SameLine();
    if (auto path = record_again_.Draw(s.recording_path, &rects_)) out->record_to = *path;
    ImGui::TextColored(ImVec4(1, 1, 1, 1), "%s", s.recording_failure);
    Remember("recording-banner");
    ImGui::EndChild();
    ImGui::PopStyleColor();
  } else {
    record_again_.Reset();  // recording again (or never failed): the field closes
  }
  ImGui::End();
}

void GuiPanels::DrawControls(const Snapshot& s, WorldEdit* world, Interaction* interaction,
                             VisToggles* vis, PanelActions* out) {
  // As wide as a field and the widest label, as tall as the window leaves (docs/USER_GUIDE.md,
  // The GUI: readable at 1280 x 800 and up); a narrower saved layout is widened.
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const ImGuiStyle& style = ImGui::GetStyle();
  const float label_w = ControlsLabelWidth() + style.ItemInnerSpacing.x;
  const float width =
      kControlsFieldWidth + label_w + 2 * style.WindowPadding.x + style.ScrollbarSize + 8;
  const float height = std::max(200.0f, vp->Size.y - 64 - 8);
  ImGui::SetNextWindowPos(ImVec2(8, 64), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, height), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 200), ImVec2(FLT_MAX, FLT_MAX));
  ImGui::Begin("Controls");
  rects_.Panel("controls");
  ImGui::PushItemWidth(-label_w);
  ImGui::PushTextWrapPos(0.0f);  // status lines wrap at the panel's edge instead of being cut
  if (ImGui::CollapsingHeader("Scenario", ImGuiTreeNodeFlags_DefaultOpen)) DrawScenario(s, out);
  const bool planner_open = ImGui::CollapsingHeader("Planner", ImGuiTreeNodeFlags_DefaultOpen);
  Remember("planner-header");
  if (planner_open) DrawPlanner(s, out);
  if (ImGui::CollapsingHeader("World", ImGuiTreeNodeFlags_DefaultOpen)) {
    DrawWorld(s, world, interaction, out);
  }
  // A fault's HOLD opens the Plant panel and scrolls to it (not for the operator's own HOLD): it
  // says why and how to re-arm.
  const bool fault_hold =
      s.holding && s.hold.cause != HoldCause::kNone && s.hold.cause != HoldCause::kOperatorHold;
  const bool hold_began = fault_hold && !was_fault_hold_;
  was_fault_hold_ = fault_hold;
  if (hold_began) ImGui::SetNextItemOpen(true);
  if (ImGui::CollapsingHeader("Plant")) {
    if (hold_began) ImGui::SetScrollHereY(0.0f);  // the panel at the top of the window
    DrawPlant(s, out);
  }
  if (ImGui::CollapsingHeader("View")) DrawViewPanel(vis, out);
  ImGui::PopTextWrapPos();
  ImGui::PopItemWidth();
  ImGui::End();
}

void GuiPanels::DrawPlant(const Snapshot& s, PanelActions* out) {
  ImGui::Text("plant: %s%s%s", s.plant.c_str(), s.plant_devices.empty() ? "" : "  ",
              s.plant_devices.c_str());
  if (s.plant != "sim" && s.plant_time_s > 0) DrawLink(s);
  DrawHoldReason(s);
  ImGui::TextDisabled("Switches only at rest: HOLD, let it stop, switch, re-arm.");
  if (ImGui::Button("Simulated")) out->plant = "sim";
  ImGui::SameLine();
  if (ImGui::Button("Emulated prototype")) out->plant = "emulator";
  Tip("The built-in NDI Aurora and EPOS4 emulators on pseudo-terminals, behind the same\n"
      "serial protocols as the real devices (single-segment robots only).");
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("tracker", tracker_dev_, sizeof tracker_dev_);
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("motors", motors_dev_, sizeof motors_dev_);
  if (ImGui::Button("Connect prototype")) {
    out->plant = "prototype";
    out->plant_tracker = tracker_dev_;
    out->plant_motors = motors_dev_;
  }
  for (auto it = s.events.rbegin(); it != s.events.rend(); ++it) {
    if (it->kind == EventKind::kPlant) {
      ImGui::TextWrapped("%.2f s  %s", it->time_s, it->detail.c_str());
      break;
    }
  }
}

// Counts and ages of the device links against their budget (docs/DEVICES.md, Timing).
void GuiPanels::DrawLink(const Snapshot& s) {
  const LinkStats& l = s.link;
  auto n = [](uint64_t count) { return static_cast<unsigned long long>(count); };
  ImGui::Text("tracker %llu frames (%.1f Hz)  CRC errors %llu", n(l.tracker_frames),
              l.tracker_frames / s.plant_time_s, n(l.crc_errors));
  ImGui::Text("drives %llu commands (%.0f Hz)  reconnects %llu", n(l.motor_commands),
              l.motor_commands / s.plant_time_s, n(l.reconnects));
  ImGui::Text("drive replies: late %llu  lost %llu  skipped %llu", n(l.drive_late_replies),
              n(l.drive_lost_replies), n(l.drive_missed_exchanges));
  Tip("Late: the reply came after drives.reply_timeout and was discarded. Lost: no reply\n"
      "within the late window. Either skips that drive's exchange for one period; HOLD comes\n"
      "only when a drive's state gets older than drives.stale_limit.");
  ImGui::Text("tracker replies: late %llu  lost %llu", n(l.tracker_late_replies),
              n(l.tracker_lost_replies));
  Tip("Late: a BX reply slower than 30 ms. Lost: a poll without reply.");
  ImGui::Text("host stalls: drive link %llu  tracker link %llu", n(l.drive_host_stalls),
              n(l.tracker_host_stalls));
  Tip("A link's own thread was not scheduled for over 10 ms (a loaded machine), not a device.");
  // Near the limit in orange; not while held, when the stopped drives are not all read.
  const bool drive_old = !s.holding && l.drive_state_age_ms > 0.75 * s.drive_stale_limit_ms;
  const ImVec4 warn(1, 0.7f, 0.3f, 1), normal = ImGui::GetStyleColorVec4(ImGuiCol_Text);
  ImGui::TextColored(drive_old ? warn : normal, "drive state age %.0f ms  max %.0f  HOLD %.0f",
                     l.drive_state_age_ms, l.drive_max_state_age_ms, s.drive_stale_limit_ms);
  Tip("Age of the oldest of the three drives' last complete exchange; max: the oldest seen\n"
      "while armed; HOLD: drives.stale_limit in the robot file [ms].");
  ImGui::Text("tracker frame age %.1f ms", l.tracker_age_ms);
  Tip("Time since the newest accepted tracker frame (HOLD at tracker.max_frame_age).");
  ImGui::Text("drive exchange %.1f ms (max %.1f)", l.drive_exchange_ms, l.drive_exchange_max_ms);
  Tip("Setpoint, encoder and statusword of all three drives in one drive period.");
}

// While held: the fault that latched the HOLD, when it was seen, and how to leave it.
void GuiPanels::DrawHoldReason(const Snapshot& s) {
  if (!s.holding) {
    ImGui::TextColored(ImVec4(0.4f, 1, 0.5f, 1), "armed");
    return;
  }
  const ImVec4 red(1, 0.45f, 0.4f, 1);
  if (s.hold.cause != HoldCause::kNone) {
    ImGui::TextColored(red, "HOLD: %s at t = %.2f s", HoldCauseName(s.hold.cause),
                       s.hold.detected_s);
    Tip("The fault that latched the HOLD and when the planner saw it (simulated time).");
    ImGui::TextWrapped("%s", s.hold.detail);
  } else {
    ImGui::TextColored(red, "HOLD");
  }
  ImGui::TextWrapped("To re-arm: %s", RearmHint(s.hold.cause));
  // A refused re-arm says what is still wrong.
  for (auto it = s.events.rbegin(); it != s.events.rend(); ++it) {
    if (it->time_s < s.hold.detected_s) break;
    if (it->kind == EventKind::kRearm) {
      ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "%.2f s  re-arm %s", it->time_s,
                         it->detail.c_str());
      break;
    }
  }
}

void GuiPanels::DrawScenario(const Snapshot& s, PanelActions* out) {
  ImGui::Text("%s  (%s)", s.scenario->name.c_str(), s.scenario->robot.name.c_str());
  Remember("scenario-name");
  if (s.scenario.get() != shown_scenario_) {
    // The drop-down names the scenario loaded, or none when it is not a shipped one.
    shown_scenario_ = s.scenario.get();
    scenario_index_ = -1;
    std::error_code ec;
    for (int i = 0; i < static_cast<int>(scenarios_.size()); ++i) {
      if (!s.scenario->file.empty() &&
          std::filesystem::equivalent(ScenarioPath(scenarios_[i]), s.scenario->file, ec)) {
        scenario_index_ = i;
      }
    }
  }
  if (!scenarios_.empty()) {
    scenario_index_ = std::min(scenario_index_, static_cast<int>(scenarios_.size()) - 1);
    scenario_preview_ = scenario_index_ >= 0 ? scenarios_[scenario_index_] : "(own file)";
    ImGui::SetNextItemWidth(200);
    if (ImGui::BeginCombo("##scenarios", scenario_preview_.c_str())) {
      for (int i = 0; i < static_cast<int>(scenarios_.size()); ++i) {
        if (ImGui::Selectable(scenarios_[i].c_str(), i == scenario_index_)) scenario_index_ = i;
      }
      ImGui::EndCombo();
    }
    Remember("scenario-combo");
    ImGui::SameLine();
    ImGui::BeginDisabled(scenario_index_ < 0);
    if (ImGui::Button("Load")) out->load_scenario = scenarios_[scenario_index_];
    ImGui::EndDisabled();
    Remember("scenario-load");
    Tip("Load a shipped scenario from config/scenarios (restarts the run)");
  }
  ImGui::SetNextItemWidth(200);
  ImGui::InputTextWithHint("##loadpath", "file.yaml", load_path_, sizeof load_path_);
  ImGui::SameLine();
  if (ImGui::Button("Open") && load_path_[0]) out->load_scenario = load_path_;
  Remember("scenario-open");
  Tip("Load a scenario file by path");
  if (!save_path_[0])
    std::snprintf(save_path_, sizeof save_path_, "%s-edited.yaml", s.scenario->name.c_str());
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("##savepath", save_path_, sizeof save_path_);
  ImGui::SameLine();
  if (ImGui::Button("Save")) out->save_path = save_path_;
  Remember("scenario-save");
  Tip("Save what is on screen (arm state, target, obstacles, parameters) as a scenario file");
}

namespace {

// One row of the planner table (core/planner/param_table.h) as its widget, with the row's
// tooltip; true if the operator changed it.
bool DrawParamRowWidget(const ParamRow& row, PlannerParams* p);

bool DrawParamRow(const ParamRow& row, PlannerParams* p, WidgetRects* rects) {
  const bool changed = DrawParamRowWidget(row, p);
  rects->Item(std::string("param-") + (row.group ? std::string(row.group) + "." : "") + row.key);
  return changed;
}

bool DrawParamRowWidget(const ParamRow& row, PlannerParams* p) {
  const ParamGui& g = row.gui;
  const char* label = g.label ? g.label : row.name;
  bool changed = false;
  switch (row.kind) {
    case ParamKind::kReal: {
      double shown = g.scale * (p->*row.real);
      changed = DragDouble(label, &shown, g.speed, g.lo, g.hi, g.format, row.tooltip);
      // Only what a scenario file accepts: a saved scenario must load (k = 0 would not).
      changed = changed && row.InRange(shown / g.scale);
      if (changed) p->*row.real = shown / g.scale;
      return changed;
    }
    case ParamKind::kInteger:
      changed = ImGui::SliderInt(label, &(p->*row.integer), static_cast<int>(g.lo),
                                 static_cast<int>(g.hi));
      break;
    case ParamKind::kChoice: {
      const ParamChoice& c = *row.choice;
      int index = c.get(*p);
      if (c.checkbox) {
        bool on = index == 1;
        changed = ImGui::Checkbox(c.checkbox, &on);
        index = on ? 1 : 0;
      } else {
        const std::vector<const char*>& names = c.labels.empty() ? c.names : c.labels;
        changed = ImGui::Combo(label, &index, names.data(), static_cast<int>(names.size()));
      }
      if (changed) c.set(p, index);
      break;
    }
  }
  Tip(row.tooltip);
  return changed;
}

bool DrawParamSection(GuiSection section, PlannerParams* p, WidgetRects* rects) {
  bool changed = false;
  for (const ParamRow& row : PlannerParamTable()) {
    if (row.gui.section == section) changed |= DrawParamRow(row, p, rects);
  }
  return changed;
}

}  // namespace

void GuiPanels::DrawPlanner(const Snapshot& s, PanelActions* out) {
  // Edit a local copy; follow the planner's values while the operator is not editing.
  if (params_idle_frames_ > 30 || s.scenario.get() == nullptr) params_ = s.params;
  ++params_idle_frames_;
  PlannerParams p = params_;
  bool changed = DrawParamSection(GuiSection::kPaper, &p, &rects_);
  ImGui::Text("w(x) = %.3f   cond(J J^T) = %.1f   lambda = %.4f", s.w, s.tip_condition,
              s.tip_damping);
  Remember("planner-status");

  // Whole-body options (beyond the paper; defaults reproduce it). Open from the start where the
  // window is tall enough for them and the World section below (1080 px, not 800).
  ImGui::Separator();
  const bool tall = ImGui::GetMainViewport()->Size.y >= 1000;
  const bool whole_body =
      ImGui::TreeNodeEx("whole body (beyond the paper)", tall ? ImGuiTreeNodeFlags_DefaultOpen : 0);
  Remember("wholebody-header");
  if (whole_body) {
    changed |= DrawParamSection(GuiSection::kWholeBody, &p, &rects_);
    ImGui::Text("slowdown x%.2f   local minimum: %s%s   events %lld", s.slowdown_scale,
                s.local_minimum ? "YES" : "no", s.escaping ? " (escaping)" : "",
                s.local_minimum_events);
    Remember("wholebody-status");
    ImGui::TreePop();
  }
  if (changed && p.guide == GuideMode::kGlobal && params_.guide != GuideMode::kGlobal) {
    // Switching the guide on brings its companions, as `guide: global` in a file does; a
    // limit field already in the null space keeps its fraction.
    GuideCompanions kept;
    kept.limit_nullspace_below_set = p.limit_nullspace_below > 0;
    ApplyGuideCompanions(kept, &p);
  }
  if (changed) {
    params_ = p;
    params_idle_frames_ = 0;
    out->params = p;
  }
}

void GuiPanels::DrawWorld(const Snapshot& s, WorldEdit* world, Interaction* interaction,
                          PanelActions* out) {
  // Target motion.
  TargetMotion& t = world->target;
  int mode = static_cast<int>(t.mode);
  const bool mode_changed =
      ImGui::Combo("target", &mode, TargetModeNames(), static_cast<int>(TargetMode::kCount));
  Remember("target-mode");
  if (mode_changed) {
    const TargetMode m = static_cast<TargetMode>(mode);
    if (m != t.mode) {
      t.mode = m;
      t.position = world->target_now;
      if (m == TargetMode::kLine && (t.end - t.position).norm() < 1e-6) {
        t.end = t.position + Vec3(0.05, 0, 0);
      }
      out->target_edited = true;
    }
  }
  Tip("How the target x_d moves: as the scenario says, fixed, back and forth on a line, on a\n"
      "circle, or driven by a gamepad's left stick (x, y) and right stick (z)");
  if (t.mode == TargetMode::kLine || t.mode == TargetMode::kCircle) {
    out->target_edited |= DragDouble("speed [m/s]", &t.speed, 0.0005, 0.0, 0.2, "%.4f",
                                     "Speed of the target along its path");
  }
  if (t.mode == TargetMode::kLine) {
    out->target_edited |= DragVec3("line end", &t.end, 0.001, "Far end of the line [m]");
  }
  if (t.mode == TargetMode::kCircle) {
    out->target_edited |= DragDouble("radius [m]", &t.radius, 0.0005, 0.001, 0.2, "%.4f",
                                     "Radius of the circle around the anchor");
    out->target_edited |= DragVec3("normal", &t.axis, 0.01, "Normal of the circle's plane");
  }

  ImGui::Separator();
  DrawObstacles(s, world, interaction, out);
  DrawAddObstacle(s, world, interaction, out);
  ImGui::TextDisabled(
      "Click to select, drag to move (Shift: depth), handles: along x/y/z, arrows/PgUp/PgDn: "
      "nudge");
  Remember("world-hint");
}

namespace {

// The fields of the selected obstacle that its kind has; true if one changed.
bool DrawObstacleFields(WorldObstacle* o) {
  bool edited =
      DragVec3("centre", &o->center, 0.001,
               o->kind() == ObstacleKind::kSphere ? "Obstacle centre now [m]"
                                                  : "Origin of the obstacle's frame now [m]");
  edited |= std::visit(
      Overloaded{[](SphereShape& sphere) {
                   return DragDouble("radius", &sphere.radius, 0.0005, 0.001, 0.2, "%.4f",
                                     "Radius of the sphere [m]");
                 },
                 [](CapsuleShape& capsule) {
                   return DragDouble("radius", &capsule.radius, 0.0005, 0.001, 0.2, "%.4f",
                                     "Radius around the capsule's axis [m]");
                 },
                 [](BoxShape& box) {
                   Vec3 size = box.size;
                   if (!DragVec3("size", &size, 0.001,
                                 "Edge lengths of the box in its frame [m]") ||
                       size.minCoeff() < 0) {
                     return false;
                   }
                   box.size = size;
                   return true;
                 },
                 [](MeshShape& mesh) {  // its scale: GuiPanels::DrawMeshScale
                   ImGui::TextWrapped("%s  (%d triangles)", mesh.file.c_str(),
                                      mesh.triangles ? mesh.triangles->num_triangles() : 0);
                   return false;
                 },
                 [](PointSetShape& set) {
                   ImGui::Text("%d points", set.points ? static_cast<int>(set.points->size()) : 0);
                   return DragDouble("point radius", &set.radius, 0.0005, 0.0, 0.05, "%.4f",
                                     "Radius of every point of the set [m]");
                 }},
      o->shape);
  edited |= DragVec3("velocity", &o->velocity, 0.0005, "Constant velocity [m/s]");
  return edited;
}

}  // namespace

void GuiPanels::DrawObstacles(const Snapshot& s, WorldEdit* world, Interaction* interaction,
                              PanelActions* out) {
  const PickId sel = interaction->selected();
  if (sel.kind != PickKind::kObstacle) edit_error_.clear();
  for (int i = 0; i < static_cast<int>(world->obstacles.size()); ++i) {
    WorldObstacle& o = world->obstacles[i];
    ImGui::PushID(i);
    char label[160];
    const double clearance =
        i < static_cast<int>(s.obstacle_clearance.size()) ? s.obstacle_clearance[i] : std::nan("");
    // Named by its stable id (docs/ARCHITECTURE.md, The obstacle table), as the recording, the
    // plots and the events name it; a new one has none until the planner took it.
    // A named one shows its name too.
    const std::string named = o.name.empty() ? "" : " '" + o.name + "'";
    if (o.id >= 0) {
      std::snprintf(label, sizeof label, "obstacle %d %s%s  (%.1f mm)", o.id + 1,
                    ObstacleKindLabel(o.kind()), named.c_str(), clearance * 1e3);
    } else {
      std::snprintf(label, sizeof label, "new %s%s", ObstacleKindLabel(o.kind()), named.c_str());
    }
    const bool is_sel = sel == ObstaclePick(*world, i);
    if (ImGui::Selectable(label, is_sel)) interaction->Select(ObstaclePick(*world, i));
    Remember(("obstacle-" + std::to_string(i + 1)).c_str());
    Tip("Body surface to obstacle surface now (exact for every kind)");
    if (is_sel) {
      out->world_edited |= DrawObstacleFields(&o);
      if (o.kind() == ObstacleKind::kMesh) {
        out->world_edited |= DrawMeshScale(i, &o);
      } else {
        edit_error_.clear();  // a refused scale belongs to the mesh it was typed for
        scale_text_for_ = -1;
      }
      if (!edit_error_.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.4f, 0.35f, 1));
        ImGui::TextWrapped("%s", edit_error_.c_str());
        ImGui::PopStyleColor();
      }
      const bool del = ImGui::Button("Delete (Del)");
      Remember("delete-obstacle");
      if (del) {
        interaction->DeleteSelected(world);
        out->world_edited = true;
        ImGui::PopID();
        break;
      }
    }
    ImGui::PopID();
  }
}

bool GuiPanels::DrawMeshScale(int index, WorldObstacle* o) {
  const MeshShape& mesh = std::get<MeshShape>(o->shape);  // the caller's: a mesh
  // Filled from the obstacle when another one is selected or its scale changed; kept as typed
  // while refused, so that the message under it refers to what is in the field.
  if (scale_text_for_ != index || scale_text_of_ != mesh.scale) {
    std::snprintf(scale_text_, sizeof scale_text_, "%.6g", mesh.scale);
    scale_text_for_ = index;
    scale_text_of_ = mesh.scale;
    edit_error_.clear();
  }
  ImGui::SetNextItemWidth(120);
  const bool enter = ImGui::InputText("scale", scale_text_, sizeof scale_text_,
                                      ImGuiInputTextFlags_EnterReturnsTrue);
  Remember("mesh-scale");
  Tip("The mesh file's units to metres: Enter loads the file again at this scale (the planner's\n"
      "distances, the drawing and the rho0 band follow)");
  if (!enter) return false;
  if (!SetMeshScaleFromText(scale_text_, o, &edit_error_)) return false;
  edit_error_.clear();
  scale_text_of_ = mesh.scale;  // as SetMeshScale set it
  return true;
}

void GuiPanels::DrawAddObstacle(const Snapshot& s, WorldEdit* world, Interaction* interaction,
                                PanelActions* out) {
  // One button per kind; the sizes and the file of the next one under them.
  NewObstacleSpec& spec = new_obstacle_;
  const char* names[] = {"add-sphere", "add-capsule", "add-box", "add-mesh", "add-points"};
  const char* buttons[] = {"+sphere", "+capsule", "+box", "+mesh", "+points"};
  ImGui::TextUnformatted("Add");
  std::optional<ObstacleKind> add;
  // A button goes on the line while it fits, else starts the next one.
  const ImGuiStyle& style = ImGui::GetStyle();
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  for (int k = 0; k < 5; ++k) {
    const float w = ImGui::CalcTextSize(buttons[k]).x + 2 * style.FramePadding.x;
    if (ImGui::GetItemRectMax().x + style.ItemSpacing.x + w <= right) ImGui::SameLine();
    if (ImGui::SmallButton(buttons[k])) add = static_cast<ObstacleKind>(k);
    Remember(names[k]);
    Tip("A new obstacle of this kind in front of the arm, clear of it by rho0 + 1 cm, of the\n"
        "size (and file) below; drag it where you want it");
  }
  if (add) {
    spec.kind = *add;
    spec.file = new_obstacle_file_;
    std::optional<WorldObstacle> o = MakeNewObstacle(spec, &add_error_);
    if (o) {
      add_error_.clear();
      PlaceInFrontOfArm(s, world->eye, s.params.rho0 + 0.01, &*o);
      world->obstacles.push_back(std::move(*o));
      interaction->Select(ObstaclePick(*world, static_cast<int>(world->obstacles.size()) - 1));
      out->world_edited = true;
    }
  }
  if (!add_error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.4f, 0.35f, 1));
    ImGui::TextWrapped("%s", add_error_.c_str());
    ImGui::PopStyleColor();
  }
  if (ImGui::TreeNode("new obstacle: size and file")) {
    DragDouble("radius##new", &spec.radius, 0.0005, 0.0005, 0.2, "%.4f",
               "Sphere and capsule radius [m]");
    DragDouble("point radius##new", &spec.point_radius, 0.0005, 0.0, 0.05, "%.4f",
               "A point set's every point [m]");
    DragDouble("length##new", &spec.length, 0.001, 0.001, 0.5, "%.4f",
               "Capsule: between the centres of its ends, vertical [m]");
    DragVec3("box size##new", &spec.size, 0.001, "Box: edge lengths [m]");
    ImGui::SetNextItemWidth(200);
    ImGui::InputTextWithHint("file##new", "mesh.obj or cloud.xyz", new_obstacle_file_,
                             sizeof new_obstacle_file_);
    Tip("Mesh (any format assimp reads) or point file (.xyz, ASCII .ply): a path relative to\n"
        "the working directory or to assets/");
    DragDouble("mesh scale##new", &spec.scale, 0.001, 1e-4, 1e3, "%.4g",
               "The mesh file's units to metres");
    ImGui::TreePop();
  }
}

void DrawViewPanel(VisToggles* vis, PanelActions* out) {
  int slice = static_cast<int>(vis->slice);
  const char* slices[] = {"none", "xy", "xz", "yz"};
  ImGui::Combo("field slice", &slice, slices, 4);
  Tip("Potential U(x) of the workspace fields on a plane through the target (log colour)");
  vis->slice = static_cast<SlicePlane>(slice);
  ImGui::Checkbox("slice arrows", &vis->slice_arrows);
  ImGui::SameLine();
  ImGui::Checkbox("shells", &vis->shells);
  Tip("Translucent bands at rho0 from every obstacle's surface: its influence");
  ImGui::Checkbox("PSPs", &vis->psps);
  ImGui::SameLine();
  ImGui::Checkbox("tendons", &vis->tendons);
  ImGui::SameLine();
  ImGui::Checkbox("handles", &vis->handles);
  ImGui::Checkbox("ground", &vis->ground);
  ImGui::SameLine();
  ImGui::Checkbox("axes", &vis->axes);
  ImGui::SameLine();
  ImGui::Checkbox("target path", &vis->target_path);
  ImGui::Checkbox("guide path", &vis->guide_path);
  Tip("The global guide's planned path (guide: global): the tip's curve and ghost arms at a few "
      "of its waypoints");
  for (ViewPreset p : {ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kIso}) {
    if (ImGui::Button(ViewPresetName(p))) out->preset = p;
    ImGui::SameLine();
  }
  if (ImGui::Button("Reset view")) out->reset_view = true;
  ImGui::TextDisabled(
      "Left-drag: orbit, right/Shift-drag: pan, wheel: zoom\n"
      "keys 1-4: presets, Home: reset, +/-: zoom");
}

}  // namespace tendril::app
