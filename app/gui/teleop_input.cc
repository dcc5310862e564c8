#include "app/gui/teleop_input.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "core/model/kinematics.h"
#include "core/planner/tip_feedback.h"
#include "platform/glfw_window.h"

namespace tendril::app {
namespace {

teleop::DeviceConfig SpaceMouseConfig() {
  teleop::DeviceConfig c;  // view frame, toggle clutch (button 0), engaged at start
  return c;
}

teleop::DeviceConfig GamepadConfig() {
  teleop::DeviceConfig c;
  c.deadband = 0.15;  // sticks rest less precisely than a cap
  c.clutch = teleop::ClutchMode::kHold;
  return c;
}

teleop::DeviceConfig JogConfig() {
  teleop::DeviceConfig c;
  c.deadband = 0;
  c.clutch = teleop::ClutchMode::kToggle;
  c.engaged_at_start = true;
  return c;
}

const char* Yes(bool b) { return b ? "engaged" : "open"; }

}  // namespace

TeleopInput::TeleopInput(const TeleopInputOptions& options) : options_(options) {
  mouse_ch_ = teleop_.AddChannel(SpaceMouseConfig());
  pad_ch_ = teleop_.AddChannel(GamepadConfig());
  jog_ch_ = teleop_.AddChannel(JogConfig());
  if (options_.spacemouse) {
    spacemouse_ = std::make_unique<input::SpaceMouse>();
    spacemouse_->SetMotionCallback(
        [this](const input::SpaceMouseState& ms) { OnSpaceMouseMotion(ms); });
    spacemouse_->Start("tendril");
  }
}

TeleopInput::~TeleopInput() {
  if (spacemouse_) spacemouse_->Stop();  // before the members its callback uses go
}

void TeleopInput::SetSubmit(Submit submit) {
  std::lock_guard<std::mutex> lock(mutex_);
  submit_ = std::move(submit);
}

TeleopView TeleopInput::view() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return view_;
}

Vec3 TeleopInput::SpaceMouseAxes(const input::SpaceMouseState& ms) const {
  const auto a = input::ViewAxesFromTranslation(ms.translation, options_.spacemouse_full_scale);
  return Vec3(a[0], a[1], a[2]);
}

void TeleopInput::OnSpaceMouseMotion(const input::SpaceMouseState& ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!submit_ || !have_frame_) return;  // the next Update takes the sample
  const double now = input::SteadyNow();
  last_motion_events_ = ms.motion_events;
  view_.spacemouse_axes = SpaceMouseAxes(ms);
  teleop_.channel(mouse_ch_).OnSample({now, view_.spacemouse_axes});
  const teleop::TeleopOutput out = teleop_.Step(now, rot_, target_now_, bound_);
  if (out.active) submit_(out.target);
}

TeleopFrame TeleopInput::Update(GlfwWindow* window, bool keys_free, const ViewProjection& vp,
                                const Snapshot& s, const Vec3& target_now) {
  TeleopFrame frame;
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = input::SteadyNow();
  teleop::Teleop& t = teleop_;

  // SpaceMouse: the latest cap state, button 0 the clutch, button 1 the frame.
  if (spacemouse_) {
    const input::SpaceMouseState ms = spacemouse_->State();
    if (view_.spacemouse_connected && !ms.connected) t.channel(mouse_ch_).OnDisconnect();
    view_.spacemouse_connected = ms.connected;
    view_.spacemouse_device = ms.device;
    view_.spacemouse_status = ms.status;
    for (const input::ButtonEvent& b : spacemouse_->TakeButtons()) {
      if (b.button == 0) t.channel(mouse_ch_).OnClutchButton(b.pressed, now);
      if (b.button == 1 && b.pressed) {
        teleop::DeviceConfig c = t.channel(mouse_ch_).config();
        c.frame = teleop::NextFrame(c.frame);
        t.channel(mouse_ch_).Configure(c);
      }
    }
    if (ms.connected && ms.motion_events != last_motion_events_) {
      // An event the device thread did not pass on (no submit yet): a sample now.
      last_motion_events_ = ms.motion_events;
      view_.spacemouse_axes = SpaceMouseAxes(ms);
      t.channel(mouse_ch_).OnSample({now, view_.spacemouse_axes});
    }
    if (ms.connected && ms.motion_t > last_orbit_t_) {
      last_orbit_t_ = ms.motion_t;
      if (options_.spacemouse_orbit) {
        const double k = 4.0 / options_.spacemouse_full_scale;
        frame.orbit_pixels = Vec2(k * ms.rotation[1], -k * ms.rotation[0]);
      }
    } else if (!ms.connected) {
      view_.spacemouse_axes.setZero();
    }
  }

  // Gamepad, polled here as GLFW requires.
  const std::optional<GamepadState> pad = window ? window->Gamepad() : std::nullopt;
  if (pad) {
    teleop::GamepadInput in;
    for (int i = 0; i < teleop::GamepadInput::kNumAxes; ++i) in.axes[i] = pad->axes[i];
    for (int i = 0; i < teleop::GamepadInput::kNumButtons; ++i) in.buttons[i] = pad->buttons[i];
    view_.gamepad = pad->name;
    view_.gamepad_axes = teleop::GamepadAxes(in);
    const bool clutch = teleop::GamepadClutch(in);
    if (clutch != pad_clutch_) t.channel(pad_ch_).OnClutchButton(clutch, now);
    pad_clutch_ = clutch;
    const bool start = teleop::GamepadHold(in);
    frame.hold = start && !pad_start_;
    pad_start_ = start;
    t.channel(pad_ch_).OnSample({now, view_.gamepad_axes});
    had_pad_ = true;
  } else if (had_pad_) {
    t.channel(pad_ch_).OnDisconnect();
    view_.gamepad.clear();
    view_.gamepad_axes.setZero();
    pad_clutch_ = pad_start_ = false;
    had_pad_ = false;
  }

  // Jog keys, while held (not while a text field has the keyboard).
  teleop::JogKeys keys;
  if (window && keys_free) {
    keys.left = window->KeyDown(Key::kJ);
    keys.right = window->KeyDown(Key::kL);
    keys.up = window->KeyDown(Key::kI);
    keys.down = window->KeyDown(Key::kK);
    keys.away = window->KeyDown(Key::kU);
    keys.toward = window->KeyDown(Key::kO);
  }
  view_.jog_axes = teleop::JogAxes(keys);
  t.channel(jog_ch_).OnSample({now, view_.jog_axes});

  teleop::FrameRotations rot;
  rot.world_from_view = vp.view.topLeftCorner<3, 3>().transpose();
  rot.world_from_base = BaseRotation(s.q[3], s.q[4], s.q[5]);
  const teleop::WorkspaceBound bound = teleop::WorkspaceBound::ForRobot(s.scenario->robot, s.q);
  frame.out = t.Step(now, rot, target_now, bound);
  rot_ = rot;
  bound_ = bound;
  target_now_ = frame.out.active || frame.out.stopped ? frame.out.target : target_now;
  have_frame_ = true;

  view_.spacemouse_engaged = t.channel(mouse_ch_).engaged();
  view_.gamepad_engaged = t.channel(pad_ch_).engaged();
  view_.spacemouse_state = t.state(mouse_ch_);
  view_.gamepad_state = t.state(pad_ch_);
  view_.jog_state = t.state(jog_ch_);
  view_.at_limit = frame.out.at_limit;
  view_.bound_radius = bound.radius;
  view_.bound_center = bound.center;
  return frame;
}

void TeleopInput::DrawPanel(const Snapshot& s) {
  // At the bottom, beside the Controls panel, collapsed until the operator opens it or a device
  // is found.
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(346, display.y - 8), ImGuiCond_FirstUseEver, ImVec2(0, 1));
  ImGui::SetNextWindowSize(ImVec2(300, 0), ImGuiCond_FirstUseEver);
  const bool any_device = view_.spacemouse_connected || !view_.gamepad.empty();
  if (any_device && !was_device_) ImGui::SetNextWindowCollapsed(false);
  if (!any_device && !drawn_) ImGui::SetNextWindowCollapsed(true);
  was_device_ = any_device;
  drawn_ = true;
  if (!ImGui::Begin("Input")) {
    ImGui::End();
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  teleop::Teleop& t = teleop_;
  auto device = [&](const char* label, int ch, bool found, const std::string& name,
                    const std::string& status, const Vec3& axes, teleop::ChannelState st) {
    ImGui::PushID(label);
    ImGui::TextUnformatted(label);
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", found ? name.c_str() : status.c_str());
    ImGui::PopStyleColor();
    if (found) {
      ImGui::Text("%+.2f %+.2f %+.2f  clutch %s", axes.x(), axes.y(), axes.z(),
                  Yes(t.channel(ch).engaged()));
      ImGui::TextWrapped("%s", teleop::ChannelStateName(st));
      teleop::DeviceConfig c = t.channel(ch).config();
      float scale = static_cast<float>(c.scale);
      ImGui::PushItemWidth(120);
      bool changed = ImGui::SliderFloat("scale", &scale, 0.05f, 1.0f, "%.2f");
      ImGui::SameLine();
      int frame = static_cast<int>(c.frame);
      const char* frames[] = {"view", "world", "base"};
      ImGui::PushItemWidth(70);
      changed |= ImGui::Combo("frame", &frame, frames, 3);
      ImGui::PopItemWidth();
      ImGui::PopItemWidth();
      if (changed) {
        c.scale = scale;
        c.frame = static_cast<teleop::Frame>(frame);
        t.channel(ch).Configure(c);
      }
    }
    ImGui::Separator();
    ImGui::PopID();
  };
  device("SpaceMouse", mouse_ch_, view_.spacemouse_connected, view_.spacemouse_device,
         spacemouse_ ? view_.spacemouse_status : "off (--no-spacemouse)", view_.spacemouse_axes,
         view_.spacemouse_state);
  device("Gamepad", pad_ch_, !view_.gamepad.empty(), view_.gamepad, "none found",
         view_.gamepad_axes, view_.gamepad_state);
  device("Keys", jog_ch_, true, "J L left/right, I K up/down, U O away/toward", "", view_.jog_axes,
         view_.jog_state);
  ImGui::Text("max speed %.0f mm/s x scale; deadman %.0f ms", 1e3 * SpaceMouseConfig().max_speed,
              1e3 * SpaceMouseConfig().deadman_timeout);
  if (view_.at_limit) {
    ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "target at the arm's reach (%.0f mm from base)",
                       1e3 * view_.bound_radius);
  }
  // The field's push on the tip, the quantity a haptic master is sent (docs/INTERFACE.md,
  // Feedback): 0 with no obstacle within rho0 of the tip, 1 at the attraction's strength.
  const Vec3 push = TipFeedback(s.params, s.psps.data(), static_cast<int>(s.psps.size()));
  char push_label[48];
  std::snprintf(push_label, sizeof(push_label), "push on tip %.2f", push.norm());
  ImGui::ProgressBar(static_cast<float>(push.norm()), ImVec2(-1, 0), push_label);
  if (!s.obstacle_clearance.empty()) {
    const double c = s.min_clearance;
    const float frac = static_cast<float>(std::clamp(c / 0.05, 0.0, 1.0));
    char label[48];
    std::snprintf(label, sizeof(label), "clearance %.1f mm", 1e3 * c);
    ImGui::ProgressBar(frac, ImVec2(-1, 0), label);
  }
  ImGui::End();
}

void TeleopInput::DrawOverlay(const ViewProjection& vp, const Snapshot& s,
                              const Vec3& target_now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  if (view_.at_limit) {
    // The bound's silhouette: a circle of its projected radius about its projected centre.
    const std::optional<Vec2> c = ProjectToPixel(vp, view_.bound_center);
    if (c) {
      const float r =
          static_cast<float>(view_.bound_radius / WorldPerPixel(vp, view_.bound_center));
      dl->AddCircle(ImVec2(c->x(), c->y()), r, IM_COL32(255, 150, 40, 220), 96, 2.5f);
    }
  }
  if (!teleop_.moving()) return;
  const std::optional<Vec2> p = ProjectToPixel(vp, target_now);
  if (!p) return;
  // The push on the tip as an arrow from the target handle (60 px at full strength).
  const Vec3 push = TipFeedback(s.params, s.psps.data(), static_cast<int>(s.psps.size()));
  if (push.norm() > 1e-3) {
    const std::optional<Vec2> q = ProjectToPixel(
        vp, target_now + push.normalized() * WorldPerPixel(vp, target_now) * 60.0 * push.norm());
    if (q) {
      dl->AddLine(ImVec2(p->x(), p->y()), ImVec2(q->x(), q->y()), IM_COL32(255, 90, 60, 255), 3);
      dl->AddCircleFilled(ImVec2(q->x(), q->y()), 4, IM_COL32(255, 90, 60, 255));
    }
  }
  if (!s.obstacle_clearance.empty()) {
    char label[40];
    std::snprintf(label, sizeof(label), "%.1f mm", 1e3 * s.min_clearance);
    const ImU32 color =
        s.min_clearance < 0.01 ? IM_COL32(255, 90, 60, 255) : IM_COL32(255, 255, 255, 230);
    dl->AddText(ImVec2(static_cast<float>(p->x()) + 12, static_cast<float>(p->y()) - 18), color,
                label);
  }
}

}  // namespace tendril::app
