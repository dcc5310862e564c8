// The GUI's teleoperation input (docs/TELEOP.md): the SpaceMouse (libspnav), the first gamepad
// (GLFW, polled on the UI thread as GLFW requires) and the jog keys, each a channel of one
// core/teleop Teleop, and the Input panel that shows them. Each frame it turns what the devices
// say into the target's new position, which GuiApp sends as a drag of the target (so recordings,
// replay and replay --verify cover teleop as they cover the mouse).
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "app/gui/picking.h"
#include "app/worker/worker_types.h"
#include "core/teleop/device_mapping.h"
#include "core/teleop/teleop.h"
#include "devices/input/spacemouse.h"

namespace tendril::app {

class GlfwWindow;

struct TeleopInputOptions {
  bool spacemouse = true;              // look for spacenavd
  bool spacemouse_orbit = false;       // cap rotations orbit the camera (CAD habit)
  double spacemouse_full_scale = 350;  // raw value of a full deflection
};

// What the Input panel and the state dump show.
struct TeleopView {
  bool spacemouse_connected = false;
  std::string spacemouse_device, spacemouse_status;
  std::string gamepad;  // "" when none
  Vec3 spacemouse_axes = Vec3::Zero(), gamepad_axes = Vec3::Zero(), jog_axes = Vec3::Zero();
  bool spacemouse_engaged = false, gamepad_engaged = false;
  teleop::ChannelState spacemouse_state = teleop::ChannelState::kIdle;
  teleop::ChannelState gamepad_state = teleop::ChannelState::kIdle;
  teleop::ChannelState jog_state = teleop::ChannelState::kIdle;
  bool at_limit = false;  // the target is held on the workspace bound
  double bound_radius = 0;
  Vec3 bound_center = Vec3::Zero();
};

// What a frame asks of the app.
struct TeleopFrame {
  teleop::TeleopOutput out;
  bool hold = false;                 // the gamepad's Start went down: toggle HOLD
  Vec2 orbit_pixels = Vec2::Zero();  // cap rotation as camera orbit (when enabled)
};

class TeleopInput {
 public:
  explicit TeleopInput(const TeleopInputOptions& options = TeleopInputOptions());
  ~TeleopInput();

  // Where the SpaceMouse's events go without waiting for a UI frame: called on the device's
  // thread with the target's new position while a motion goes on (the GUI submits it to the
  // worker at once, a step of a drag). Without it, events wait for the next Update. Set before
  // the first Update.
  using Submit = std::function<void(const Vec3& target)>;
  void SetSubmit(Submit submit);

  // One UI frame (times are steady-clock seconds, input::SteadyNow). `keys_free`: no text field
  // has focus. `window` may be null (no gamepad, no keys: a headless caller).
  TeleopFrame Update(GlfwWindow* window, bool keys_free, const ViewProjection& vp,
                     const Snapshot& s, const Vec3& target_now);
  // The Input panel (an ImGui window of its own).
  void DrawPanel(const Snapshot& s);
  // Over the view: the workspace bound's outline while the target is held on it, and the nearest
  // clearance beside the target while a device moves it.
  void DrawOverlay(const ViewProjection& vp, const Snapshot& s, const Vec3& target_now) const;

  // A copy of what the panel shows (the device thread updates some of it).
  TeleopView view() const;

 private:
  void OnSpaceMouseMotion(const input::SpaceMouseState& ms);  // on the SpaceMouse's thread
  Vec3 SpaceMouseAxes(const input::SpaceMouseState& ms) const;

  TeleopInputOptions options_;
  // Guards everything below that the SpaceMouse's thread touches: the teleop, the frames and
  // bound of the last UI frame, the view.
  mutable std::mutex mutex_;
  Submit submit_;
  bool have_frame_ = false;
  teleop::FrameRotations rot_;
  teleop::WorkspaceBound bound_;
  Vec3 target_now_ = Vec3::Zero();
  teleop::Teleop teleop_;
  int mouse_ch_ = -1, pad_ch_ = -1, jog_ch_ = -1;
  std::unique_ptr<input::SpaceMouse> spacemouse_;
  uint64_t last_motion_events_ = 0;
  double last_orbit_t_ = 0;
  bool pad_clutch_ = false, pad_start_ = false;
  bool had_pad_ = false;
  bool was_device_ = false, drawn_ = false;  // the panel opens when a device appears
  TeleopView view_;
};

}  // namespace tendril::app
