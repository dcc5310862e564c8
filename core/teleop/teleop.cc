#include "core/teleop/teleop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/model/kinematics.h"

namespace tendril::teleop {
namespace {

constexpr double kMaxStep = 0.1;  // a longer UI step is cut to this [s]

void CheckRange(const char* name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    throw std::invalid_argument(std::string("teleop ") + name + " must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                std::to_string(v));
  }
}

// A deflection past the deadband, rescaled so that the output rises from 0 at the band's edge to
// 1 at full deflection (no step at the edge).
double Shape(double a, double deadband) {
  if (!std::isfinite(a)) return 0;
  a = std::clamp(a, -1.0, 1.0);
  const double m = std::abs(a);
  if (m <= deadband) return 0;
  return std::copysign((m - deadband) / (1.0 - deadband), a);
}

}  // namespace

const char* FrameName(Frame frame) {
  switch (frame) {
    case Frame::kView:
      return "view";
    case Frame::kWorld:
      return "world";
    case Frame::kBase:
      return "base";
  }
  return "?";
}

Frame NextFrame(Frame frame) {
  return static_cast<Frame>((static_cast<int>(frame) + 1) % kNumFrames);
}

const char* ChannelStateName(ChannelState state) {
  switch (state) {
    case ChannelState::kIdle:
      return "idle";
    case ChannelState::kMoving:
      return "moving";
    case ChannelState::kDisengaged:
      return "clutch open";
    case ChannelState::kDeadman:
      return "stopped: device silent";
    case ChannelState::kAtLimit:
      return "at the workspace bound";
  }
  return "?";
}

void DeviceConfig::Validate() const {
  CheckRange("deadband", deadband, 0.0, 0.9);
  CheckRange("scale", scale, 0.05, 1.0);
  CheckRange("max_speed [m/s]", max_speed, 1e-4, 0.5);
  CheckRange("deadman_timeout [s]", deadman_timeout, 0.01, 2.0);
  if (static_cast<int>(frame) >= kNumFrames) {
    throw std::invalid_argument("teleop frame must be view, world or base");
  }
}

WorkspaceBound WorkspaceBound::ForRobot(const RobotModel& model, const VecQ& q) {
  WorkspaceBound b;
  b.center = q.head<3>();
  for (const SegmentSpec& s : model.segments) b.radius += s.MaxLength();
  return b;
}

Vec3 WorkspaceBound::Clamp(const Vec3& p, bool* clamped) const {
  const Vec3 d = p - center;
  const double r = d.norm();
  *clamped = r > radius;
  if (!*clamped || r == 0) return p;
  return center + d * (radius / r);
}

TeleopChannel::TeleopChannel(const DeviceConfig& config) : config_(config) {
  config_.Validate();
  engaged_ = config_.clutch == ClutchMode::kHold ? false : config_.engaged_at_start;
}

void TeleopChannel::Configure(const DeviceConfig& config) {
  config.Validate();
  const bool mode_changed = config.clutch != config_.clutch;
  config_ = config;
  if (mode_changed) engaged_ = config_.clutch == ClutchMode::kToggle;
}

void TeleopChannel::OnSample(const DeviceSample& sample) {
  for (int k = 0; k < 3; ++k) shaped_[k] = Shape(sample.axes[k], config_.deadband);
  last_sample_t_ = sample.t;
  have_sample_ = true;
}

void TeleopChannel::OnClutchButton(bool pressed, double /*t*/) {
  if (config_.clutch == ClutchMode::kHold) {
    engaged_ = pressed;
  } else if (pressed) {
    engaged_ = !engaged_;
  }
}

void TeleopChannel::OnDisconnect() {
  have_sample_ = false;
  shaped_.setZero();
  if (config_.clutch == ClutchMode::kHold) engaged_ = false;
}

Vec3 TeleopChannel::Velocity(double t, const FrameRotations& frames, ChannelState* state) const {
  if (!engaged_) {
    *state = ChannelState::kDisengaged;
    return Vec3::Zero();
  }
  if (!have_sample_ || shaped_.isZero(0)) {
    *state = ChannelState::kIdle;
    return Vec3::Zero();
  }
  if (t - last_sample_t_ > config_.deadman_timeout) {
    *state = ChannelState::kDeadman;
    return Vec3::Zero();
  }
  Vec3 v = config_.scale * config_.max_speed * shaped_;
  const double speed = v.norm();
  if (speed > config_.max_speed) v *= config_.max_speed / speed;
  *state = ChannelState::kMoving;
  switch (config_.frame) {
    case Frame::kView:
      return frames.world_from_view * v;
    case Frame::kBase:
      return frames.world_from_base * v;
    case Frame::kWorld:
      break;
  }
  return v;
}

int Teleop::AddChannel(const DeviceConfig& config) {
  if (num_channels_ >= kMaxChannels) throw std::length_error("teleop: too many device channels");
  channels_[num_channels_] = TeleopChannel(config);
  states_[num_channels_] = ChannelState::kIdle;
  return num_channels_++;
}

TeleopOutput Teleop::Step(double t, const FrameRotations& frames, const Vec3& target_now,
                          const WorkspaceBound& bound) {
  TeleopOutput out;
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < num_channels_; ++i) v += channels_[i].Velocity(t, frames, &states_[i]);
  const double dt = have_t_ ? std::clamp(t - last_t_, 0.0, kMaxStep) : 0.0;
  last_t_ = t;
  have_t_ = true;

  if (v.isZero(0)) {
    if (moving_) {
      moving_ = false;
      out.stopped = true;
      out.target = target_;
    }
    return out;
  }
  double step = dt;
  if (!moving_) {
    // Start (or re-start after the clutch) where the target is, from this instant: no jump.
    moving_ = true;
    out.started = true;
    target_ = target_now;
    step = 0;
  }
  const Vec3 next = target_ + v * step;
  // Outside the bound, only motion that does not take the target farther out is allowed (a
  // target that starts outside, put there by a file or a drag, is not pulled in with a jump).
  WorkspaceBound held = bound;
  held.radius = std::max(bound.radius, (target_ - bound.center).norm());
  bool clamped = false;
  target_ = held.Clamp(next, &clamped);
  out.at_limit = clamped;
  if (clamped) {
    for (int i = 0; i < num_channels_; ++i) {
      if (states_[i] == ChannelState::kMoving) states_[i] = ChannelState::kAtLimit;
    }
  }
  out.active = true;
  out.target = target_;
  out.velocity = v;
  return out;
}

}  // namespace tendril::teleop
