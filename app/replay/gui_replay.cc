#include "app/replay/gui_replay.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/gui/gui_context.h"
#include "app/gui/gui_panels.h"
#include "app/gui/gui_scene.h"
#include "app/gui/session_record.h"
#include "app/replay/replay_timeline.h"
#include "app/scene/panels.h"
#include "app/scene/scene_builder.h"
#include "core/base/exit_codes.h"
#include "core/base/json_writer.h"
#include "core/record/recorded_world.h"
#include "platform/png_io.h"
#include "render/image.h"

namespace tendril::app {
namespace {

constexpr double kDumpPeriod = 0.2;     // state dump [wall s]
constexpr size_t kTrailStride = 20;     // cycles between target-trail points
constexpr int kOverviewPoints = 600;    // samples of the whole-recording plots
constexpr float kTimelineHeight = 225;  // the timeline window at the bottom [px]

// The recording's events on the timeline, at the first cycle after each.
std::vector<TimelineEvent> TimelineEvents(const Recording& rec) {
  std::vector<TimelineEvent> out;
  for (const RecordedEvent& e : rec.events) {
    out.push_back({e.cycle_index, e.time, e.name + (e.detail.empty() ? "" : ": " + e.detail)});
  }
  return out;
}

// The recording's parts with their planner periods.
std::vector<TimelinePart> TimelineParts(const Recording& rec, const std::vector<Scenario>& parts) {
  std::vector<TimelinePart> out;
  for (size_t k = 0; k < rec.scenarios.size() && k < parts.size(); ++k) {
    out.push_back({rec.scenarios[k].first_cycle, parts[k].sim.dt});
  }
  return out;
}

class ReplayApp {
 public:
  ReplayApp(const Recording& rec, const std::vector<Scenario>& parts,
            const ReplayGuiOptions& options)
      : rec_(rec),
        parts_(parts),
        options_(options),
        timeline_(rec.cycles.size(), TimelineParts(rec, parts), TimelineEvents(rec)) {}
  int Run();

 private:
  bool Init();
  void Frame();
  void HandleKeys();
  void DrawTimeline();
  void DrawTransport();
  void DrawScrubBar();
  void DrawOverviewPlots();
  void DrawEventList();
  // x [px] of a cycle on the scrub bar drawn last.
  float ScrubX(size_t cycle) const;
  void DrawInfo(const RecordedCycle& c, const Scenario& sc);
  SceneInputs InputsAt(size_t cycle, const Scenario& sc) const;
  void Screenshot(const std::string& path);
  void DumpState();
  void BuildOverview();

  const Recording& rec_;
  mutable RecordedWorld recorded_world_;  // the recorded obstacles' geometry, loaded once
  const std::vector<Scenario>& parts_;
  ReplayGuiOptions options_;
  ReplayTimeline timeline_;
  GuiContext ctx_;
  GlfwWindow* window_ = nullptr;
  ViewController view_;
  VisToggles vis_;
  std::vector<size_t> trail_cycles_;  // every kTrailStride-th cycle, and each part's first
  std::vector<Vec3> trail_points_;
  std::vector<float> overview_rho_mm_, overview_tip_mm_;
  std::vector<std::string> screenshots_;
  std::string status_;
  std::string screenshot_path_;
  double screenshot_at_s_ = -1;
  bool want_screenshot_ = false;
  double start_time_ = 0, last_frame_ = 0, last_dump_ = -1;
  long long frames_ = 0;
  size_t shown_ = 0;  // the cycle drawn last
  float scrub_bar_[4] = {0, 0, 0, 0};
  int scrolled_to_ = -2;  // the event the list last scrolled to  // its pixel rectangle (x0, y0,
                          // x1, y1), for the dump
  int screenshot_count_ = 0;
};

bool ReplayApp::Init() {
  const char* slices[] = {"none", "xy", "xz", "yz"};
  for (int i = 0; i < 4; ++i) {
    if (options_.slice == slices[i]) vis_.slice = static_cast<SlicePlane>(i);
  }
  screenshot_at_s_ = options_.screenshot_at.at_s;
  screenshot_path_ = options_.screenshot_at.path;
  WindowOptions wo;
  wo.width = options_.width;
  wo.height = options_.height;
  wo.vsync = options_.vsync;
  wo.title = "Tendril replay - " + options_.file;
  std::string error;
  if (!ctx_.Open(wo, options_.msaa, &error)) {
    std::cerr << "tendril replay: " << error
              << "\n  (without a display: --info, --screenshots DIR, or --headless)\n";
    return false;
  }
  window_ = &ctx_.window();

  for (size_t i = 0; i < rec_.cycles.size(); ++i) {
    const bool part_start = i > 0 && rec_.ScenarioIndexOf(i) != rec_.ScenarioIndexOf(i - 1);
    if (i % kTrailStride == 0 || part_start) {
      trail_cycles_.push_back(i);
      trail_points_.push_back(rec_.cycles[i].target);
    }
  }
  BuildOverview();
  timeline_.SetSpeed(options_.speed);
  if (options_.at_s > timeline_.last_position()) {
    std::cerr << "tendril replay: warning: --at " << options_.at_s
              << " s is past the recording's end (" << timeline_.last_position()
              << " s); starting at the end\n";
  }
  timeline_.Seek(options_.at_s);
  if (!options_.paused) timeline_.Play();
  const size_t first = timeline_.cycle();
  const Scenario& sc = parts_[rec_.ScenarioIndexOf(first)];
  view_.SetHome(FrameCamera(sc.robot, rec_.cycles[first].q, InputsAt(first, sc)));
  view_.Reset();
  std::cerr << "tendril replay: " << options_.file << ", " << rec_.cycles.size() << " cycles, "
            << rec_.events.size() << " events, on " << window_->Description() << "\n";
  start_time_ = last_frame_ = window_->Time();
  return true;
}

void ReplayApp::BuildOverview() {
  const size_t n = rec_.cycles.size();
  const size_t points = std::min<size_t>(n, kOverviewPoints);
  for (size_t k = 0; k < points; ++k) {
    // The worst value of each bin, so that a brief close pass is not decimated away.
    const size_t a = k * n / points, b = std::max(a + 1, (k + 1) * n / points);
    float rho = 1e9f, tip = 0;
    for (size_t i = a; i < b; ++i) {
      const RecordedCycle& c = rec_.cycles[i];
      if (!c.obstacles.empty()) rho = std::min(rho, static_cast<float>(c.min_rho * 1e3));
      tip = std::max(tip, static_cast<float>((c.tip - c.target).norm() * 1e3));
    }
    overview_rho_mm_.push_back(rho < 1e8f ? rho : 0.0f);
    overview_tip_mm_.push_back(tip);
  }
}

int ReplayApp::Run() {
  if (!Init()) return kExitFault;
  while (!window_->ShouldClose()) Frame();
  if (!options_.dump_state.empty()) DumpState();
  ctx_.Close();
  return kExitOk;
}

SceneInputs ReplayApp::InputsAt(size_t cycle, const Scenario& sc) const {
  const RecordedCycle& c = rec_.cycles[cycle];
  SceneInputs in;
  in.params = rec_.ParamsAt(cycle, sc.planner);
  in.has_target = true;
  in.target = c.target;
  in.obstacles = recorded_world_.At(rec_, cycle, sc);
  if (vis_.target_path) {
    // The target's trail so far, within this cycle's scenario.
    const size_t part_first = rec_.scenarios[rec_.ScenarioIndexOf(cycle)].first_cycle;
    const auto lo = std::lower_bound(trail_cycles_.begin(), trail_cycles_.end(), part_first);
    const auto hi = std::upper_bound(trail_cycles_.begin(), trail_cycles_.end(), cycle);
    if (lo < hi) {
      in.target_path.assign(trail_points_.begin() + (lo - trail_cycles_.begin()),
                            trail_points_.begin() + (hi - trail_cycles_.begin()));
    }
    in.target_path.push_back(c.target);
  }
  // The guide's path in effect at this cycle (record type 9), as the GUI drew it.
  if (vis_.guide_path) AddRecordedGuide(rec_, cycle, &in);
  return in;
}

void ReplayApp::HandleKeys() {
  GlfwWindow& w = *window_;
  if (w.CtrlDown() && w.KeyPressed(Key::kQ)) w.RequestClose();
  if (w.KeyPressed(Key::kF12)) want_screenshot_ = true;
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  const long long second = std::max(1LL, std::llround(1.0 / timeline_.dt()));
  const long long step = w.ShiftDown() ? second : 1;
  if (w.KeyPressed(Key::kSpace)) timeline_.TogglePlay();
  if (w.KeyPressed(Key::kLeft)) timeline_.Step(-step);
  if (w.KeyPressed(Key::kRight)) timeline_.Step(step);
  if (w.KeyPressed(Key::kPageUp)) timeline_.PreviousEvent();
  if (w.KeyPressed(Key::kPageDown)) timeline_.NextEvent();
  if (w.KeyPressed(Key::kHome)) timeline_.SeekCycle(0);
  if (w.KeyPressed(Key::kEnd)) timeline_.SeekCycle(timeline_.num_cycles() - 1);
  if (w.KeyPressed(Key::kUp)) timeline_.Faster();
  if (w.KeyPressed(Key::kDown)) timeline_.Slower();
  if (w.KeyPressed(Key::kR)) view_.Reset();
  if (w.KeyPressed(Key::k1)) view_.Preset(ViewPreset::kFront);
  if (w.KeyPressed(Key::k2)) view_.Preset(ViewPreset::kSide);
  if (w.KeyPressed(Key::k3)) view_.Preset(ViewPreset::kTop);
  if (w.KeyPressed(Key::k4)) view_.Preset(ViewPreset::kIso);
}

void ReplayApp::DrawTimeline() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float height = kTimelineHeight;
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + 8, vp->Pos.y + vp->Size.y - height - 8),
                          ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x - 16, height), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.9f);
  ImGui::Begin("Timeline", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse);
  DrawTransport();
  DrawScrubBar();
  DrawOverviewPlots();
  DrawEventList();
  ImGui::End();
}

// Start, previous event, step, play/pause, step, next event, end; the speed; where we are.
void ReplayApp::DrawTransport() {
  // A button with its tooltip, the next item on the same line.
  auto button = [](const char* label, const char* tip) {
    const bool pressed = ImGui::Button(label);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
    ImGui::SameLine();
    return pressed;
  };
  if (button("|<", "Start (Home)")) timeline_.SeekCycle(0);
  if (button("<<", "Previous event (Page Up)")) timeline_.PreviousEvent();
  if (button("<", "One cycle back (Left; Shift: 1 s)")) timeline_.Step(-1);
  if (button(timeline_.playing() ? " Pause " : " Play  ", "Play or pause (space)")) {
    timeline_.TogglePlay();
  }
  if (button(">", "One cycle forward (Right; Shift: 1 s)")) timeline_.Step(1);
  if (button(">>", "Next event (Page Down)")) timeline_.NextEvent();
  if (button(">|", "End (End)")) timeline_.SeekCycle(timeline_.num_cycles() - 1);
  ImGui::SetNextItemWidth(110);
  char speed_label[32];
  std::snprintf(speed_label, sizeof speed_label, "%gx", timeline_.speed());
  if (ImGui::BeginCombo("speed", speed_label)) {
    for (double s : ReplayTimeline::kSpeeds) {
      char label[32];
      std::snprintf(label, sizeof label, "%gx", s);
      if (ImGui::Selectable(label, s == timeline_.speed())) timeline_.SetSpeed(s);
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Recorded seconds per wall second (Up/Down)");
  ImGui::SameLine();
  const RecordedCycle& c = rec_.cycles[timeline_.cycle()];
  ImGui::Text("cycle %zu / %zu   t = %.3f s   %s", timeline_.cycle() + 1, timeline_.num_cycles(),
              c.time, timeline_.playing() ? "PLAYING" : "PAUSED");
}

float ReplayApp::ScrubX(size_t cycle) const {
  const float grab = ImGui::GetStyle().GrabMinSize;
  const double f =
      timeline_.num_cycles() > 1 ? static_cast<double>(cycle) / (timeline_.num_cycles() - 1) : 0.0;
  return scrub_bar_[0] + grab / 2 + static_cast<float>(f) * (scrub_bar_[2] - scrub_bar_[0] - grab);
}

// The scrub bar over the whole recording, with a tick per event (red: faults).
void ReplayApp::DrawScrubBar() {
  double pos = timeline_.position();
  const double lo = 0, hi = std::max(timeline_.last_position(), 1e-9);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderScalar("##scrub", ImGuiDataType_Double, &pos, &lo, &hi, "%.3f s")) {
    timeline_.Seek(pos);
  }
  const ImVec2 bar_min = ImGui::GetItemRectMin(), bar_max = ImGui::GetItemRectMax();
  scrub_bar_[0] = bar_min.x, scrub_bar_[1] = bar_min.y, scrub_bar_[2] = bar_max.x,
  scrub_bar_[3] = bar_max.y;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  for (const TimelineEvent& e : timeline_.events()) {
    const bool fault = e.label.rfind("fault", 0) == 0;
    const float x = ScrubX(e.cycle);
    dl->AddLine(ImVec2(x, bar_min.y), ImVec2(x, bar_min.y + 5),
                fault ? IM_COL32(255, 80, 60, 255) : IM_COL32(255, 210, 80, 255), 2);
  }
}

// Whole-recording plots with the playhead: where things happen at a glance.
void ReplayApp::DrawOverviewPlots() {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float plot_w = (ImGui::GetContentRegionAvail().x - 8) * 0.5f;
  const float bar_w = scrub_bar_[2] - scrub_bar_[0];
  auto plot = [&](const char* label, const char* id, const std::vector<float>& v) {
    ImGui::BeginGroup();
    ImGui::TextDisabled("%s", label);
    ImGui::PlotLines(id, v.data(), static_cast<int>(v.size()), 0, nullptr, FLT_MAX, FLT_MAX,
                     ImVec2(plot_w, 40));
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float x = a.x + (ScrubX(timeline_.cycle()) - scrub_bar_[0]) / bar_w * (b.x - a.x);
    dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), IM_COL32(255, 255, 255, 200), 1.5f);
    ImGui::EndGroup();
  };
  ImGui::PushID("plots");
  plot("closest obstacle to body, rho [mm] (whole recording)", "##rho", overview_rho_mm_);
  ImGui::SameLine();
  plot("tip error [mm]", "##tip", overview_tip_mm_);
  ImGui::PopID();
}

// The events: click one to go there; the current one stays in view as the playhead passes.
void ReplayApp::DrawEventList() {
  ImGui::BeginChild("events", ImVec2(0, 0), true);
  const int current = timeline_.CurrentEvent();
  for (size_t i = 0; i < timeline_.events().size(); ++i) {
    const TimelineEvent& e = timeline_.events()[i];
    char line[320];
    std::snprintf(line, sizeof line, "%8.3f s  %s##%zu", e.time, e.label.c_str(), i);
    if (ImGui::Selectable(line, static_cast<int>(i) == current)) timeline_.SeekCycle(e.cycle);
    if (static_cast<int>(i) == current && current != scrolled_to_) ImGui::SetScrollHereY(0.5f);
  }
  scrolled_to_ = current;
  if (timeline_.events().empty()) ImGui::TextDisabled("no events recorded");
  ImGui::EndChild();
}

void ReplayApp::DrawInfo(const RecordedCycle& c, const Scenario& sc) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(350, 556), ImGuiCond_FirstUseEver);
  // Never over the timeline, whatever the window's height.
  const float free_height = ImGui::GetMainViewport()->Size.y - kTimelineHeight - 24;
  ImGui::SetNextWindowSizeConstraints(ImVec2(200, std::min(100.0f, free_height)),
                                      ImVec2(FLT_MAX, std::max(100.0f, free_height)));
  ImGui::Begin("Recording");
  ImGui::Text("%s", options_.file.c_str());
  ImGui::TextDisabled("%s", rec_.header.build.c_str());
  if (rec_.truncated) ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "cut short (crash or kill?)");
  if (rec_.corrupt_block_at >= 0) {  // docs/CONVENTIONS.md, Recordings: blocks
    ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "damaged at byte %lld: the cycles after it lost",
                       rec_.corrupt_block_at);
  }
  ImGui::Text("scenario %s", sc.name.c_str());
  ImGui::Text("robot %s, %d segments", sc.robot.name.c_str(), sc.robot.num_segments());
  // The parameters this cycle ran with (the operator may have changed them).
  const PlannerParams& p = rec_.ParamsAt(shown_, sc.planner);
  ImGui::Text("planner %s%s%s%s", PlannerMethodName(p.method),
              p.distance_from == DistanceFrom::kSurface ? ", surface" : "",
              p.psp_mode == PspMode::kClosest ? ", closest PSPs" : "",
              p.guide == GuideMode::kGlobal ? ", guided (global path)" : "");
  ImGui::TextDisabled("k %g  eta %.3g  rho0 %g\nsigma %g  mu %g  zeta %g", p.k, p.eta, p.rho0,
                      p.sigma, p.mu, p.zeta);
  ImGui::Separator();
  if (c.hold) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "HOLD");
  ImGui::Text("tip error   %.2f mm", (c.tip - c.target).norm() * 1e3);
  if (!c.obstacles.empty()) ImGui::Text("min rho     %.2f mm", c.min_rho * 1e3);
  ImGui::Text("w(x)        %.4g", c.w);
  ImGui::Text("repulsions  %d", c.active_repulsions);
  if (p.guide == GuideMode::kGlobal) {
    const RecordedGuidePath* g = rec_.GuidePathAt(shown_);
    if (g) {
      ImGui::Text("guide       path of %zu waypoints", g->waypoints.size());
    } else {
      ImGui::Text("guide       no path");
    }
  }
  ImGui::Text("tip    (%.4f, %.4f, %.4f) m", c.tip.x(), c.tip.y(), c.tip.z());
  ImGui::Text("target (%.4f, %.4f, %.4f) m", c.target.x(), c.target.y(), c.target.z());
  ImGui::Text("base   (%.4f, %.4f, %.4f) m", c.q[0], c.q[1], c.q[2]);
  ImGui::TextDisabled("tendon |strain| against its limit");
  for (int s = 0; s < sc.robot.num_segments(); ++s) {
    const double L = sc.robot.segments[s].normal_length;
    const double limit = StrainLimit(sc.robot, p, s);
    for (int j = 0; j < 3; ++j) {
      const double strain = (c.q[TendonIndex(s, j)] - L) / L;
      char overlay[64];
      std::snprintf(overlay, sizeof overlay, "segment %d tendon %d  %+.3f of %.2f", s + 1, j + 1,
                    strain, limit);
      const float frac = static_cast<float>(std::clamp(std::abs(strain) / limit, 0.0, 1.0));
      // Amber past 80 % of the limit, red at it.
      const ImVec4 color = frac >= 1     ? ImVec4(0.9f, 0.2f, 0.15f, 1)
                           : frac >= 0.8 ? ImVec4(0.95f, 0.65f, 0.1f, 1)
                                         : ImVec4(0.25f, 0.6f, 0.35f, 1);
      ImGui::PushStyleColor(ImGuiCol_PlotHistogram, color);
      ImGui::ProgressBar(frac, ImVec2(-1, 0), overlay);
      ImGui::PopStyleColor();
    }
  }
  ImGui::Separator();
  PanelActions view_actions;
  if (ImGui::CollapsingHeader("View")) DrawViewPanel(&vis_, &view_actions);
  if (view_actions.preset) view_.Preset(*view_actions.preset);
  if (view_actions.reset_view) view_.Reset();
  if (ImGui::Button("Screenshot")) want_screenshot_ = true;
  if (!status_.empty()) ImGui::TextDisabled("%s", status_.c_str());
  ImGui::TextDisabled(
      "space play/pause, Left/Right step (Shift 1 s)\n"
      "PgUp/PgDn events, Home/End, Up/Down speed\n"
      "1-4 views, R reset view, F12 screenshot");
  ImGui::End();
}

void ReplayApp::Screenshot(const std::string& path) {
  const render::Image image = render::ReadFramebuffer(window_->width(), window_->height());
  std::string error;
  if (WritePng(path, image, &error)) {
    screenshots_.push_back(path);
    status_ = "screenshot " + path;
    std::cerr << "tendril replay: screenshot " << path << "\n";
  } else {
    status_ = error;
    std::cerr << "tendril replay: " << error << "\n";
  }
}

void ReplayApp::DumpState() {
  const RecordedCycle& c = rec_.cycles[shown_];
  const std::string tmp = options_.dump_state + ".tmp";
  {
    std::ofstream f(tmp);
    JsonWriter w(f);
    w.BeginObject();
    w.Field("file", options_.file);
    w.Field("cycle", shown_).Field("cycles", rec_.cycles.size());
    w.Field("position_s", timeline_.position()).Field("duration_s", timeline_.duration());
    w.Key("time_s").Exact(c.time);
    w.Field("playing", timeline_.playing()).Field("speed", timeline_.speed());
    w.Field("scenario", parts_[rec_.ScenarioIndexOf(shown_)].name);
    w.Key("q").BeginArray();
    for (int i = 0; i < c.q.size(); ++i) w.Exact(c.q[i]);
    w.EndArray();
    w.Key("tip").BeginArray();
    for (int i = 0; i < 3; ++i) w.Exact(c.tip[i]);
    w.EndArray();
    w.Key("target").BeginArray();
    for (int i = 0; i < 3; ++i) w.Exact(c.target[i]);
    w.EndArray();
    // The world drawn (every kind, by id) and the camera, so that a test can compare it with
    // the session's dump and find each obstacle's pixel in a screenshot.
    const Scenario& sc = parts_[rec_.ScenarioIndexOf(shown_)];
    w.Key("obstacles").BeginArray();
    for (const WorldObstacle& o : InputsAt(shown_, sc).obstacles) {
      w.BeginObject().Field("id", o.id).Field("kind", ObstacleKindName(o.kind()));
      w.Key("center").BeginArray();
      for (int i = 0; i < 3; ++i) w.Exact(o.center[i]);
      w.EndArray();
      w.Key("rpy").Vector(o.rpy, 3);
      w.Field("scale", MeshScaleOf(o));
      w.EndObject();
    }
    w.EndArray();
    WriteViewJson(w, view_.Matrices(window_->width(), window_->height()));
    const RecordedGuidePath* guide = rec_.GuidePathAt(shown_);
    w.Field("guide_waypoints", guide ? guide->waypoints.size() : size_t{0});
    const int e = timeline_.CurrentEvent();
    w.Key("event");
    if (e < 0) {
      w.Null();
    } else {
      w.Value(timeline_.events()[e].label);
    }
    w.Field("frames", frames_);
    w.Key("scrub_bar").Vector(scrub_bar_, 4);
    w.Key("screenshots").BeginArray();
    for (const std::string& s : screenshots_) w.Value(s);
    w.EndArray();
    w.EndObject();
    f << "\n";
    if (!f) {
      std::cerr << "tendril replay: " << tmp << ": cannot write\n";
      return;
    }
  }
  if (std::rename(tmp.c_str(), options_.dump_state.c_str()) != 0) {
    std::cerr << "tendril replay: cannot rename " << tmp << " to " << options_.dump_state << "\n";
  }
}

void ReplayApp::Frame() {
  const double t0 = window_->Time();
  const double dt = t0 - last_frame_;
  last_frame_ = t0;
  window_->PollEvents();
  timeline_.Advance(dt);

  const int w = window_->width(), h = window_->height();
  window_->ImGuiNewFrame();
  ctx_.imgui().BeginFrame(w, h, dt);
  HandleKeys();
  CameraFromMouse(&view_, h);
  DrawTimeline();
  shown_ = timeline_.cycle();
  const RecordedCycle& c = rec_.cycles[shown_];
  const Scenario& sc = parts_[rec_.ScenarioIndexOf(shown_)];
  DrawInfo(c, sc);

  render::Scene scene = BuildScene(sc.robot, c.q, InputsAt(shown_, sc), GuiSceneStyle(vis_));
  ApplyToggles(vis_, &scene);
  scene.slice.legend_inset_bottom = static_cast<int>(kTimelineHeight) + 16;
  ctx_.renderer().Draw(scene, view_.camera(), w, h);
  DrawSliceLegend(scene, w, h);
  ctx_.imgui().EndFrame();
  ++frames_;

  const double elapsed = t0 - start_time_;
  if (screenshot_at_s_ >= 0 && elapsed >= screenshot_at_s_) {
    screenshot_at_s_ = -1;
    Screenshot(screenshot_path_);
  }
  if (want_screenshot_) {
    want_screenshot_ = false;
    char name[64];
    std::snprintf(name, sizeof name, "tendril-replay-%03d.png", ++screenshot_count_);
    Screenshot(name);
  }
  window_->SwapBuffers();
  if (!options_.dump_state.empty() && (last_dump_ < 0 || t0 - last_dump_ >= kDumpPeriod)) {
    last_dump_ = t0;
    DumpState();
  }
  if (options_.quit_after_s > 0 && elapsed >= options_.quit_after_s) window_->RequestClose();
}

}  // namespace

int RunReplayGui(const Recording& rec, const std::vector<Scenario>& parts,
                 const ReplayGuiOptions& options) {
  ReplayApp app(rec, parts, options);
  return app.Run();
}

}  // namespace tendril::app
