// Teleoperation: device samples (a SpaceMouse's cap, a gamepad's sticks, held keys) turned into
// motion of the planner's target (docs/TELEOP.md). Plain logic: no GLFW, no device or daemon
// code, no clock of its own; the caller passes time. The GUI feeds it samples on the UI thread and
// sends the target it returns through the same command path as a mouse drag.
//
// Rate control, as a SpaceMouse or a stick is used: a deflection a in [-1, 1] per axis, past the
// deadband, moves the target at  v = scale * max_speed * shaped(a),  never faster than max_speed.
// The motion is read in a frame (the camera's view frame by default: x right on the screen, y up,
// z toward the viewer; or the world or the arm's base frame). A clutch lets the operator
// disengage (the target stays) and re-engage (the target continues from where it is, no jump); a
// deadman stops the target when a device that was moving sends nothing for `deadman_timeout`;
// a workspace bound keeps the target within the arm's reach.
#pragma once

#include <cstdint>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril::teleop {

// The frame device axes are read in.
enum class Frame : uint8_t {
  kView,   // the camera: x right on the screen, y up on the screen, z toward the viewer
  kWorld,  // the world frame
  kBase,   // the arm's base frame (it turns with the base)
};
inline constexpr int kNumFrames = 3;
const char* FrameName(Frame frame);  // "view", "world", "base"
Frame NextFrame(Frame frame);        // view -> world -> base -> view

// How a device's clutch button engages motion.
enum class ClutchMode : uint8_t {
  kToggle,  // each press flips engaged / disengaged (SpaceMouse button 0)
  kHold,    // engaged only while the button is held (a gamepad's shoulder button)
};

// One device's settings. Ranges are checked by Validate().
struct DeviceConfig {
  double deadband = 0.1;       // |a| below this counts as 0, per axis, in [0, 0.9]
  double scale = 0.5;          // motion scale in [0.05, 1]
  double max_speed = 0.02;     // target speed at full deflection and scale 1, and the cap [m/s]
  Frame frame = Frame::kView;  // the frame the device's axes are read in
  ClutchMode clutch = ClutchMode::kToggle;
  bool engaged_at_start = true;  // a toggle clutch starts engaged
  double deadman_timeout = 0.1;  // a moving device silent this long stops the target [s]

  // Throws std::invalid_argument naming the field and its range.
  void Validate() const;
};

// One sample from a device, in the device's own axes already mapped to the frame's convention
// (x right, y up, z toward the viewer for the view frame; x, y, z of the world or base frame).
struct DeviceSample {
  double t = 0;              // when it was read [s], on the caller's clock
  Vec3 axes = Vec3::Zero();  // deflections in [-1, 1]; values outside are clamped, NaN is 0
};

// Where the target may go: within the arm's reach of the base. The tip of a constant-curvature
// segment is never farther from the segment's base than its arc length, and an arc is never
// longer than its longest tendon allows ((1 + zeta) L), so the whole arm's tip lies within
// sum((1 + zeta_i) L_i) of the base frame's origin. An outer bound: a target inside may still be
// out of reach in its direction (the run then says the target was not reached).
struct WorkspaceBound {
  Vec3 center = Vec3::Zero();  // the base frame's origin, world [m]
  double radius = 0;           // [m]

  // The bound for `model` with its base where `q` puts it.
  static WorkspaceBound ForRobot(const RobotModel& model, const VecQ& q);
  // `p` moved onto the bound if it lies outside; `*clamped` says whether it did.
  Vec3 Clamp(const Vec3& p, bool* clamped) const;
};

// Why the target does (not) move, as the Input panel shows it.
enum class ChannelState : uint8_t {
  kIdle,        // engaged, no deflection
  kMoving,      // engaged and moving the target
  kDisengaged,  // clutch open: the target stays
  kDeadman,     // the device was moving and has been silent: the target stopped
  kAtLimit,     // moving, but held on the workspace bound
};
const char* ChannelStateName(ChannelState state);  // "idle", "moving", ...

// The rotations that turn a frame's axes into world axes at this instant.
struct FrameRotations {
  Mat3 world_from_view = Mat3::Identity();  // the camera's orientation
  Mat3 world_from_base = Mat3::Identity();  // the arm base's orientation
};

// One device's channel: its settings, its clutch and its last sample.
class TeleopChannel {
 public:
  explicit TeleopChannel(const DeviceConfig& config = DeviceConfig());

  const DeviceConfig& config() const { return config_; }
  // New settings; the clutch and the last sample are kept. Throws as DeviceConfig::Validate.
  void Configure(const DeviceConfig& config);

  // A sample from the device (any rate, in time order).
  void OnSample(const DeviceSample& sample);
  // The clutch button went down (`pressed`) or up at time t.
  void OnClutchButton(bool pressed, double t);
  // The device went away (daemon gone, pad unplugged): the channel stops until new samples come.
  void OnDisconnect();

  bool engaged() const { return engaged_; }
  // The deflection after the deadband, in [-1, 1] per axis, as of the last sample.
  const Vec3& shaped_axes() const { return shaped_; }

  // The velocity this channel asks of the target at time t, world frame [m/s], and its state.
  Vec3 Velocity(double t, const FrameRotations& frames, ChannelState* state) const;

 private:
  DeviceConfig config_;
  bool engaged_ = true;
  bool have_sample_ = false;
  double last_sample_t_ = 0;
  Vec3 shaped_ = Vec3::Zero();
};

// What one Teleop::Step gives the caller.
struct TeleopOutput {
  bool active = false;   // some channel moves the target (or holds it on the bound)
  bool started = false;  // this step began a motion (the drag's first frame)
  bool stopped = false;  // this step ended one (the drag's drop)
  Vec3 target =
      Vec3::Zero();  // where the target is to be, world [m] (valid when active or stopped)
  Vec3 velocity = Vec3::Zero();  // the commanded velocity, world [m/s]
  bool at_limit = false;         // the bound held the target this step
};

// All devices' channels together, integrating one target. The UI calls Step once per frame.
class Teleop {
 public:
  static constexpr int kMaxChannels = 4;

  // A channel for a device; returns its index (at most kMaxChannels).
  int AddChannel(const DeviceConfig& config);
  TeleopChannel& channel(int i) { return channels_[i]; }
  const TeleopChannel& channel(int i) const { return channels_[i]; }
  int num_channels() const { return num_channels_; }

  // Advance to time t: the sum of the channels' velocities moves the target from where it is,
  // `target_now` (so a motion starts, and re-starts after the clutch, where the target is, even
  // if something else moved it meanwhile), kept inside `bound`. Time steps over 0.1 s are cut to
  // 0.1 s (a stalled UI does not make the target jump).
  TeleopOutput Step(double t, const FrameRotations& frames, const Vec3& target_now,
                    const WorkspaceBound& bound);

  // The state of channel i at the last Step.
  ChannelState state(int i) const { return states_[i]; }
  bool moving() const { return moving_; }

 private:
  TeleopChannel channels_[kMaxChannels];
  ChannelState states_[kMaxChannels] = {};
  int num_channels_ = 0;
  bool moving_ = false;
  double last_t_ = 0;
  bool have_t_ = false;
  Vec3 target_ = Vec3::Zero();
};

}  // namespace tendril::teleop
