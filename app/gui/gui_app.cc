#include "app/gui/gui_app.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/gui/gui_context.h"
#include "app/gui/gui_interface_panel.h"
#include "app/gui/gui_metrics.h"
#include "app/gui/gui_panels.h"
#include "app/gui/gui_scene.h"
#include "app/gui/interaction.h"
#include "app/gui/session_record.h"
#include "app/gui/teleop_input.h"
#include "app/gui/view_controller.h"
#include "app/worker/planner_worker.h"
#include "core/base/config_error.h"
#include "core/base/exit_codes.h"
#include "core/world/scenario_overrides.h"
#include "platform/glfw_window.h"
#include "platform/imgui_layer.h"
#include "platform/png_io.h"
#include "render/image.h"
#include "render/renderer.h"

namespace tendril::app {
namespace {

constexpr double kNudgeMetres = 0.002;  // arrow keys; Shift: x5
constexpr double kRecordPeriod = 0.5;   // session record [s]

class GuiApp {
 public:
  explicit GuiApp(const GuiOptions& options)
      : options_(options),
        teleop_(TeleopInputOptions{options.spacemouse, options.spacemouse_orbit}) {}
  int Run();

 private:
  bool Init();  // false with init_exit_ set
  void Frame();
  void SyncWorld(const Snapshot& s);
  void HandleMouse(const ViewProjection& vp);
  void HandleKeys(const Snapshot& s, const ViewProjection& vp);
  void HandleTeleop(const ViewProjection& vp, const Snapshot& s);
  void Apply(const PanelActions& a, const Snapshot& s);
  // The world as edited to the worker; `continuous`: one step of an ongoing motion (gamepad).
  void SendWorld(bool target, bool continuous = false);
  void SaveScenario(const std::string& path, const Snapshot& s);
  void LoadScenarioFile(const std::string& name);
  void Screenshot(const std::string& path);
  void WriteRecord(const Snapshot& s, const ViewProjection& vp);

  GuiOptions options_;
  GuiContext ctx_;
  GlfwWindow* window_ = nullptr;  // ctx_'s
  std::unique_ptr<PlannerWorker> worker_;
  std::unique_ptr<InterfaceServer> interface_;  // --listen (docs/INTERFACE.md)
  ViewController view_;
  Interaction interaction_;
  GuiPanels panels_;
  VisToggles vis_;
  WorldEdit world_;
  TimePlots plots_;
  FrameStats frames_;
  FrameStats work_;   // frame start to before the swap (CPU side)
  FrameStats scene_;  // BuildGuiScene
  FrameStats swap_;   // SwapBuffers (llvmpipe rasterises here)
  std::vector<RecordedDrop> drops_;
  std::vector<std::string> screenshots_;
  uint64_t last_world_command_ = 0;
  uint64_t home_after_command_ = 0;
  bool need_home_ = true;
  bool want_screenshot_ = false;
  std::string screenshot_path_;
  double screenshot_at_s_ = -1;
  TeleopInput teleop_;
  double start_time_ = 0;
  double last_frame_start_ = 0;
  double last_record_ = -1;
  std::shared_ptr<const Snapshot> snap_;
  int init_exit_ = kExitFault;
};

bool GuiApp::Init() {
  Scenario sc;
  try {
    sc = LoadScenario(options_.scenario, options_.sets);
  } catch (const ConfigError& e) {
    std::cerr << "tendril gui: " << e.what() << "\n";
    init_exit_ = kExitUsage;  // a bad file or --set, as for run (docs/CONVENTIONS.md, Exit codes)
    return false;
  }
  std::string error;
  WindowOptions wo;
  wo.width = options_.width;
  wo.height = options_.height;
  wo.vsync = options_.vsync;
  wo.title = "Tendril - " + sc.name;
  if (!ctx_.Open(wo, options_.msaa, &error)) {
    std::cerr << "tendril gui: " << error << "\n";
    return false;
  }
  window_ = &ctx_.window();
  const char* slices[] = {"none", "xy", "xz", "yz"};
  for (int i = 0; i < 4; ++i) {
    if (options_.slice == slices[i]) vis_.slice = static_cast<SlicePlane>(i);
  }

  WorkerOptions wopt;
  wopt.rate_hz = options_.rate_hz;
  wopt.paused = options_.paused;
  wopt.overrun_hold_ms = options_.overrun_hold_ms;
  wopt.realtime_priority = options_.realtime_priority;
  wopt.record_path = options_.record;
  if (!options_.listen.empty()) wopt.publish_hz = std::max(wopt.publish_hz, options_.state_rate_hz);
  worker_ = std::make_unique<PlannerWorker>(sc, wopt);
  if (options_.plant != "sim") {
    // Applied at the top of the first cycle, while the arm is still at rest.
    worker_->Submit([this](WorkerCommand* c) {
      c->plant = options_.plant;
      c->plant_tracker = options_.tracker;
      c->plant_motors = options_.motors;
    });
  }
  if (!options_.listen.empty()) {
    InterfaceOptions io;
    io.state_rate_hz = options_.state_rate_hz;
    if (!ParseListenAddress(options_.listen, &io.host, &io.port, &error)) {
      std::cerr << "tendril gui: --listen " << error << "\n";
      init_exit_ = kExitUsage;
      return false;
    }
    interface_ = std::make_unique<InterfaceServer>(worker_.get(), io);
    if (!interface_->Start(&error)) {
      std::cerr << "tendril gui: " << error << "\n";
      init_exit_ = kExitUsage;
      return false;
    }
    std::cout << "tendril gui: listening: state tcp://" << io.host << ":"
              << interface_->state_port() << " commands tcp://" << io.host << ":"
              << interface_->command_port() << std::endl;
  }
  if (!worker_->Start(&error)) {
    std::cerr << "tendril gui: plant: " << error << "\n";
    return false;
  }
  // SpaceMouse events go to the planner at once, on the device's thread, not a frame later
  // (docs/TELEOP.md, Latency); each is a step of the target's drag.
  teleop_.SetSubmit([this](const Vec3& target) {
    worker_->Submit([&target](WorkerCommand* c) {
      TargetMotion t;
      t.mode = TargetMode::kStatic;
      t.position = target;
      c->target = t;
      c->drag = true;
    });
  });
  screenshot_at_s_ = options_.screenshot_at.at_s;
  screenshot_path_ = options_.screenshot_at.path;
  std::cerr << "tendril gui: " << sc.name << " on " << window_->Description() << "\n";
  start_time_ = last_frame_start_ = window_->Time();
  return true;
}

int GuiApp::Run() {
  if (!Init()) return init_exit_;
  while (!window_->ShouldClose()) Frame();
  // Clean exit: the interface and the worker stop before the window and GL go away.
  if (interface_) interface_->Stop();
  worker_->Stop();
  if (!options_.dump_state.empty()) {
    snap_ = worker_->Latest();
    WriteRecord(*snap_, view_.Matrices(window_->width(), window_->height()));
  }
  ctx_.Close();
  return kExitOk;
}

void GuiApp::SyncWorld(const Snapshot& s) {
  const bool applied = s.applied_command >= last_world_command_;
  const PickId dragged = interaction_.dragging() ? interaction_.selected() : PickId();
  if (applied) {
    // Take the planner's world, except what the operator is dragging right now.
    // The dragged one is found by its id (docs/ARCHITECTURE.md, The obstacle table).
    std::vector<WorldObstacle> obs = s.obstacles;
    if (dragged.kind == PickKind::kObstacle &&
        dragged.index < static_cast<int>(world_.obstacles.size())) {
      const WorldObstacle& held = world_.obstacles[dragged.index];
      for (WorldObstacle& o : obs) {
        if (o.id == held.id && held.id >= 0) o = held;
      }
      if (held.id < 0 && dragged.index < static_cast<int>(obs.size())) obs[dragged.index] = held;
    }
    world_.obstacles = std::move(obs);
    if (dragged.kind != PickKind::kTarget) {
      world_.target = s.target_motion;
      world_.target_now = s.target;
      if (world_.target.mode == TargetMode::kScenario) world_.target.position = s.target;
    }
  }
  interaction_.Validate(world_);
  // A new scenario (once the worker has loaded it): frame it in a new home view.
  if (need_home_ && s.applied_command >= home_after_command_) {
    view_.SetHome(GuiHomeCamera(s, world_, vis_));
    need_home_ = false;
  }
}

void GuiApp::SendWorld(bool target, bool continuous) {
  std::vector<WorldObstacle> obs = world_.obstacles;
  const TargetMotion t = world_.target;
  const bool drag = continuous || interaction_.dragging();
  // The obstacle under the mouse stays where the operator holds it until the drop.
  const PickId held = interaction_.dragging() ? interaction_.selected() : PickId();
  if (held.kind == PickKind::kObstacle && held.index < static_cast<int>(obs.size())) {
    obs[held.index].dragged = true;
  }
  last_world_command_ = worker_->Submit([&](WorkerCommand* c) {
    c->obstacles = obs;
    if (target) c->target = t;
    c->drag = drag;
  });
}

void GuiApp::HandleMouse(const ViewProjection& vp) {
  const ImGuiIO& io = ImGui::GetIO();
  MouseInput in;
  in.position = Vec2(io.MousePos.x, io.MousePos.y);
  in.left_pressed = ImGui::IsMouseClicked(ImGuiMouseButton_Left);
  in.left_down = io.MouseDown[ImGuiMouseButton_Left];
  in.left_released = ImGui::IsMouseReleased(ImGuiMouseButton_Left);
  in.over_ui = io.WantCaptureMouse && !interaction_.dragging();
  in.depth_modifier = io.KeyShift;
  bool consumed = false;
  const PickId before = interaction_.selected();
  const bool was_dragging_target = interaction_.dragging() && before.kind == PickKind::kTarget;
  if (interaction_.Update(vp, in, &world_, &consumed)) {
    SendWorld(interaction_.selected().kind == PickKind::kTarget);
  }
  for (const DropEvent& d : interaction_.TakeDrops()) {
    drops_.push_back({d, snap_->time_s});
    SendWorld(was_dragging_target);  // the drop: where it ended, recorded as one event
  }
  if (consumed || in.over_ui) return;
  CameraFromMouse(&view_, vp.height);
}

void GuiApp::HandleKeys(const Snapshot& s, const ViewProjection& vp) {
  GlfwWindow& w = *window_;
  if (w.CtrlDown() && w.KeyPressed(Key::kQ)) w.RequestClose();
  // HOLD / re-arm on space works even while a text field has focus: it is the e-stop.
  if (w.KeyPressed(Key::kSpace)) {
    const bool hold = !s.holding;
    worker_->Submit([hold](WorkerCommand* c) { (hold ? c->hold : c->rearm) = true; });
  }
  if (w.KeyPressed(Key::kF12)) {
    PanelActions a;
    a.screenshot = true;
    Apply(a, s);
  }
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  if (w.KeyPressed(Key::kP)) {
    const bool p = !s.paused;
    worker_->Submit([p](WorkerCommand* c) { c->paused = p; });
  }
  if (w.KeyPressed(Key::kN)) worker_->Submit([](WorkerCommand* c) { c->steps += 1; });
  if (w.KeyPressed(Key::kHome)) view_.Reset();
  if (w.KeyPressed(Key::k1)) view_.Preset(ViewPreset::kFront);
  if (w.KeyPressed(Key::k2)) view_.Preset(ViewPreset::kSide);
  if (w.KeyPressed(Key::k3)) view_.Preset(ViewPreset::kTop);
  if (w.KeyPressed(Key::k4)) view_.Preset(ViewPreset::kIso);
  if (w.KeyDown(Key::kEqual)) view_.ZoomSteps(0.1);
  if (w.KeyDown(Key::kMinus)) view_.ZoomSteps(-0.1);
  if (w.KeyPressed(Key::kDelete) && interaction_.DeleteSelected(&world_)) SendWorld(false);

  // Arrows: nudge the selection in the view's ground-plane directions (PgUp/PgDn: z), or orbit
  // the camera when nothing is selected.
  const Vec3 fwd = ViewForward(vp);
  Vec3 right = fwd.cross(Vec3::UnitZ());
  right = right.norm() > 1e-6 ? right.normalized() : Vec3::UnitX();
  const Vec3 ahead = Vec3::UnitZ().cross(right);
  const double step = kNudgeMetres * (w.ShiftDown() ? 5 : 1);
  Vec3 nudge = Vec3::Zero();
  if (w.KeyPressed(Key::kLeft)) nudge -= right;
  if (w.KeyPressed(Key::kRight)) nudge += right;
  if (w.KeyPressed(Key::kUp)) nudge += ahead;
  if (w.KeyPressed(Key::kDown)) nudge -= ahead;
  if (w.KeyPressed(Key::kPageUp)) nudge += Vec3::UnitZ();
  if (w.KeyPressed(Key::kPageDown)) nudge -= Vec3::UnitZ();
  if (nudge.norm() > 0) {
    if (interaction_.Nudge(step * nudge, &world_)) {
      SendWorld(interaction_.selected().kind == PickKind::kTarget);
    }
  }
  if (interaction_.selected().kind == PickKind::kNone) {
    const double orbit_px = 4;
    if (w.KeyDown(Key::kLeft)) view_.OrbitPixels(-orbit_px, 0);
    if (w.KeyDown(Key::kRight)) view_.OrbitPixels(orbit_px, 0);
    if (w.KeyDown(Key::kUp)) view_.OrbitPixels(0, -orbit_px);
    if (w.KeyDown(Key::kDown)) view_.OrbitPixels(0, orbit_px);
  }
}

void GuiApp::HandleTeleop(const ViewProjection& vp, const Snapshot& s) {
  // SpaceMouse, gamepad and jog keys through the teleop layer (docs/TELEOP.md). The target they
  // move is sent as a drag of the target: the recording marks the motion's start and its stop.
  const bool keys_free = !ImGui::GetIO().WantCaptureKeyboard;
  const TeleopFrame f = teleop_.Update(window_, keys_free, vp, s, world_.target_now);
  if (f.hold) {
    const bool hold = !s.holding;
    worker_->Submit([hold](WorkerCommand* c) { (hold ? c->hold : c->rearm) = true; });
  }
  if (!f.orbit_pixels.isZero(0)) view_.OrbitPixels(f.orbit_pixels.x(), f.orbit_pixels.y());
  const bool mouse_has_target =
      interaction_.dragging() && interaction_.selected().kind == PickKind::kTarget;
  if (mouse_has_target || (!f.out.active && !f.out.stopped)) return;
  world_.target.mode = TargetMode::kStatic;
  world_.target.position = f.out.target;
  world_.target_now = f.out.target;
  SendWorld(true, f.out.active);  // the stop is the drop: one event
}

void GuiApp::Apply(const PanelActions& a, const Snapshot& s) {
  if (a.hold || a.rearm || a.paused || a.step || a.reset || a.speed || a.params || a.plant) {
    worker_->Submit([&](WorkerCommand* c) {
      if (a.plant) {
        c->plant = a.plant;
        c->plant_tracker = a.plant_tracker;
        c->plant_motors = a.plant_motors;
      }
      c->hold |= a.hold;
      c->rearm |= a.rearm;
      if (a.paused) c->paused = a.paused;
      if (a.step) c->steps += 1;
      c->reset |= a.reset;
      if (a.speed) c->speed = a.speed;
      if (a.params) c->params = a.params;
    });
  }
  if (!a.record_to.empty()) {
    worker_->Submit([&](WorkerCommand* c) { c->record_to = a.record_to; });
    panels_.SetStatus("recording to " + a.record_to);
  }
  if (a.world_edited || a.target_edited) SendWorld(a.target_edited);
  if (!a.load_scenario.empty()) LoadScenarioFile(a.load_scenario);
  if (!a.save_path.empty()) SaveScenario(a.save_path, s);
  if (a.preset) view_.Preset(*a.preset);
  if (a.reset_view) view_.Reset();
  if (a.screenshot) {
    char name[64];
    std::snprintf(name, sizeof name, "tendril-%03d.png", static_cast<int>(screenshots_.size()) + 1);
    screenshot_path_ = options_.screenshot_dir + "/" + name;
    want_screenshot_ = true;
  }
  if (a.quit) window_->RequestClose();
}

void GuiApp::LoadScenarioFile(const std::string& name) {
  try {
    auto sc = std::make_shared<const Scenario>(LoadScenario(name));
    home_after_command_ = worker_->Submit([&](WorkerCommand* c) { c->load = sc; });
    last_world_command_ = home_after_command_;
    need_home_ = true;
    interaction_.Select(PickId());
    panels_.SetStatus("loaded " + sc->file);
  } catch (const ConfigError& e) {
    panels_.SetStatus(e.what());
  }
}

void GuiApp::SaveScenario(const std::string& path, const Snapshot& s) {
  // What is on screen: the arm as it is now, the target and obstacles where they are now.
  const Scenario sc = ScenarioOnScreen(s, world_);
  std::ofstream f(path);
  f << ScenarioToYaml(sc);
  panels_.SetStatus(f ? "saved " + path : path + ": cannot write");
}

void GuiApp::Screenshot(const std::string& path) {
  const render::Image image = render::ReadFramebuffer(window_->width(), window_->height());
  std::string error;
  if (WritePng(path, image, &error)) {
    screenshots_.push_back(path);
    panels_.SetStatus("screenshot " + path);
    std::cerr << "tendril gui: screenshot " << path << "\n";
  } else {
    panels_.SetStatus(error);
  }
}

void GuiApp::WriteRecord(const Snapshot& s, const ViewProjection& vp) {
  SessionRecord rec;
  rec.snapshot = &s;
  rec.view = vp;
  rec.drops = drops_;
  rec.frames = frames_.frames();
  rec.frame_ms_mean = frames_.mean_ms();
  rec.frame_ms_p50 = frames_.Percentile(0.5);
  rec.frame_ms_p99 = frames_.Percentile(0.99);
  rec.frame_ms_max = frames_.Percentile(1.0);
  rec.work_ms_mean = work_.mean_ms();
  rec.work_ms_p99 = work_.Percentile(0.99);
  rec.scene_ms_mean = scene_.mean_ms();
  rec.swap_ms_mean = swap_.mean_ms();
  rec.gl = window_->Description();
  rec.screenshots = screenshots_;
  rec.widgets = panels_.widgets();
  rec.widget_panels = panels_.rects()->item_panels();
  rec.panels = panels_.rects()->panels();
  rec.scenario_choice = panels_.scenario_choice();
  rec.panel_error = !panels_.edit_error().empty()  ? panels_.edit_error()
                    : !panels_.add_error().empty() ? panels_.add_error()
                                                   : panels_.record_again_error();
  const TeleopView teleop = teleop_.view();
  rec.teleop = &teleop;
  InterfaceStatus interface_status;
  if (interface_) {
    interface_status = interface_->Status();
    rec.interface = &interface_status;
  }
  std::string error;
  if (!WriteSessionRecord(options_.dump_state, rec, &error)) {
    std::cerr << "tendril gui: " << error << "\n";
  }
}

void GuiApp::Frame() {
  const double t0 = window_->Time();
  if (work_.frames() > 0) frames_.Add((t0 - last_frame_start_) * 1e3);  // frame period
  const double dt = t0 - last_frame_start_;
  last_frame_start_ = t0;
  window_->PollEvents();

  // The one read of the planner's state this frame; nothing below waits for the worker.
  snap_ = worker_->Latest();
  const Snapshot& s = *snap_;
  SyncWorld(s);
  plots_.Push(s, frames_.last_ms());

  const int w = window_->width(), h = window_->height();
  window_->ImGuiNewFrame();
  ctx_.imgui().BeginFrame(w, h, dt);
  const ViewProjection vp = view_.Matrices(w, h);
  HandleMouse(vp);
  HandleKeys(s, vp);
  HandleTeleop(vp, s);

  PanelActions actions;
  panels_.DrawRunBar(s, &actions);
  world_.eye = view_.camera().Eye();  // new obstacles go in front of the arm, toward it
  panels_.DrawControls(s, &world_, &interaction_, &vis_, &actions);
  DrawMetricsWindow(s, frames_, plots_, panels_.rects());
  teleop_.DrawPanel(s);
  if (interface_) DrawInterfaceWindow(interface_->Status(), w, h, panels_.rects());
  Apply(actions, s);

  // Scene from the snapshot (arm) and the UI-side world (what the operator is editing).
  const double ts = window_->Time();
  render::Scene scene = BuildGuiScene(s, world_, vis_, interaction_);
  scene.slice.legend_inset_right = kMetricsWindowWidth + 8;  // its default place, at the right
  scene_.Add((window_->Time() - ts) * 1e3);
  ctx_.renderer().Draw(scene, view_.camera(), w, h);
  DrawSliceLegend(scene, w, h);
  DrawOverlay(view_.Matrices(w, h), world_, vis_, interaction_);
  DrawEstimateGhost(view_.Matrices(w, h), s);
  teleop_.DrawOverlay(view_.Matrices(w, h), s, world_.target_now);
  ctx_.imgui().EndFrame();

  const double elapsed = t0 - start_time_;
  if (screenshot_at_s_ >= 0 && elapsed >= screenshot_at_s_) {
    screenshot_at_s_ = -1;
    want_screenshot_ = true;
  }
  if (want_screenshot_) {
    want_screenshot_ = false;
    Screenshot(screenshot_path_);
  }
  const double tw = window_->Time();
  work_.Add((tw - t0) * 1e3);
  window_->SwapBuffers();
  swap_.Add((window_->Time() - tw) * 1e3);

  if (!options_.dump_state.empty() && (last_record_ < 0 || t0 - last_record_ >= kRecordPeriod)) {
    last_record_ = t0;
    WriteRecord(s, vp);
  }
  if (options_.quit_after_s > 0 && elapsed >= options_.quit_after_s) window_->RequestClose();
}

}  // namespace

int RunGui(const GuiOptions& options) {
  GuiApp app(options);
  return app.Run();
}

}  // namespace tendril::app
