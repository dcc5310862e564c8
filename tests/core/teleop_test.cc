// The teleop layer (docs/TELEOP.md): deadband, scale and speed cap, frames, clutch, deadman and
// the workspace bound, checked against closed forms of the target's motion.
#include "core/teleop/teleop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/teleop/device_mapping.h"

namespace tendril::teleop {
namespace {

constexpr double kDt = 1.0 / 60;  // a UI frame

WorkspaceBound Far() { return {Vec3::Zero(), 10.0}; }

DeviceConfig WorldDevice() {
  DeviceConfig c;
  c.frame = Frame::kWorld;
  return c;
}

// Runs `teleop` from t0 to t1 in UI frames with the device held at `axes` (a sample every frame).
TeleopOutput Hold(Teleop* teleop, int ch, const Vec3& axes, double t0, double t1, Vec3* target,
                  const FrameRotations& frames = {}, const WorkspaceBound& bound = Far()) {
  TeleopOutput out;
  for (double t = t0; t < t1 - 1e-12; t += kDt) {
    teleop->channel(ch).OnSample({t, axes});
    out = teleop->Step(t, frames, *target, bound);
    if (out.active || out.stopped) *target = out.target;
  }
  return out;
}

TEST(Teleop, DeadbandIsZeroAndTheShapeRisesFromItsEdge) {
  TeleopChannel ch(WorldDevice());
  ChannelState st;
  ch.OnSample({0, Vec3(0.09, -0.1, 0.0)});
  EXPECT_TRUE(ch.Velocity(0, {}, &st).isZero(0));
  EXPECT_EQ(st, ChannelState::kIdle);
  ch.OnSample({0, Vec3(0.1 + 1e-9, 0, 0)});
  EXPECT_NEAR(ch.Velocity(0, {}, &st).norm(), 0, 1e-9);  // continuous at the band's edge
  ch.OnSample({0, Vec3(0.55, 0, 0)});
  // (0.55 - 0.1) / 0.9 = 0.5 of full deflection; scale 0.5; 20 mm/s.
  EXPECT_NEAR(ch.Velocity(0, {}, &st).x(), 0.5 * 0.5 * 0.02, 1e-12);
  EXPECT_EQ(st, ChannelState::kMoving);
}

TEST(Teleop, FullDeflectionAtScaleOneIsCappedAtTheMaximumSpeed) {
  DeviceConfig c = WorldDevice();
  c.scale = 1.0;
  TeleopChannel ch(c);
  ChannelState st;
  ch.OnSample({0, Vec3(1, 0, 0)});
  EXPECT_NEAR(ch.Velocity(0, {}, &st).norm(), 0.02, 1e-12);
  ch.OnSample({0, Vec3(1, -1, 1)});  // along a diagonal the sum would be sqrt(3) times that
  const Vec3 v = ch.Velocity(0, {}, &st);
  EXPECT_NEAR(v.norm(), 0.02, 1e-12);
  EXPECT_NEAR(v.normalized().dot(Vec3(1, -1, 1).normalized()), 1.0, 1e-12);
}

TEST(Teleop, OutOfRangeAndNonFiniteAxesAreClampedOrIgnored) {
  TeleopChannel ch(WorldDevice());
  ChannelState st;
  ch.OnSample({0, Vec3(std::numeric_limits<double>::quiet_NaN(), 5.0,
                       -std::numeric_limits<double>::infinity())});  // 5: clamped to 1
  const Vec3 v = ch.Velocity(0, {}, &st);
  EXPECT_TRUE(v.allFinite());
  EXPECT_EQ(v.x(), 0);
  EXPECT_NEAR(v.y(), 0.5 * 0.02, 1e-12);  // 5 is full deflection
  EXPECT_EQ(v.z(), 0);                    // -inf is not a deflection
}

TEST(Teleop, TheTargetMovesAtTheCommandedVelocityFromWhereItIs) {
  Teleop teleop;
  const int ch = teleop.AddChannel(WorldDevice());
  Vec3 target(0.01, 0.02, 0.15);
  const Vec3 start = target;
  const double t_end = 1.0 + 1e-9;
  TeleopOutput out = Hold(&teleop, ch, Vec3(0, 0, 1), 0, t_end, &target);
  EXPECT_TRUE(out.active);
  // Integrated over the frames after the first (the first frame starts the motion, from where
  // the target is): 60 more frames of 1/60 s at 0.5 * 20 mm/s.
  EXPECT_NEAR((target - start).z(), 0.01 * 1.0, 1e-9);
  EXPECT_NEAR((target - start).head<2>().norm(), 0, 1e-15);
}

TEST(Teleop, ViewFrameMovesTheTargetAsTheViewerSeesIt) {
  DeviceConfig c;  // view frame by default
  Teleop teleop;
  const int ch = teleop.AddChannel(c);
  // A camera looking along world -x from +x: view z (toward the viewer) is world +x, view x
  // (right on the screen) is world +y, view y (up) is world +z.
  FrameRotations frames;
  frames.world_from_view.col(0) = Vec3::UnitY();
  frames.world_from_view.col(1) = Vec3::UnitZ();
  frames.world_from_view.col(2) = Vec3::UnitX();
  Vec3 target = Vec3::Zero();
  // Pushing the cap away from the viewer (view -z) moves the target away from the camera.
  Hold(&teleop, ch, Vec3(0, 0, -1), 0, 0.5, &target, frames);
  EXPECT_LT(target.x(), -1e-3);
  EXPECT_NEAR(target.y(), 0, 1e-15);
  // Right on the screen is world +y.
  const Vec3 before = target;
  Hold(&teleop, ch, Vec3(1, 0, 0), 0.5, 1.0, &target, frames);
  EXPECT_GT(target.y() - before.y(), 1e-3);
  EXPECT_NEAR(target.x(), before.x(), 1e-15);
}

TEST(Teleop, BaseFrameTurnsWithTheBase) {
  DeviceConfig c;
  c.frame = Frame::kBase;
  TeleopChannel ch(c);
  FrameRotations frames;
  frames.world_from_base = BaseRotation(0, 0, M_PI / 2);  // base x along world y
  ChannelState st;
  ch.OnSample({0, Vec3(1, 0, 0)});
  const Vec3 v = ch.Velocity(0, frames, &st);
  EXPECT_NEAR(v.y(), 0.01, 1e-12);
  EXPECT_NEAR(v.x(), 0, 1e-12);
  EXPECT_EQ(NextFrame(Frame::kBase), Frame::kView);
  EXPECT_EQ(NextFrame(Frame::kView), Frame::kWorld);
}

TEST(Teleop, ToggleClutchHoldsTheTargetAndReengagesWithoutAJump) {
  Teleop teleop;
  const int ch = teleop.AddChannel(WorldDevice());
  Vec3 target = Vec3::Zero();
  Hold(&teleop, ch, Vec3(1, 0, 0), 0, 0.5, &target);
  const double moved = target.x();
  ASSERT_GT(moved, 1e-3);

  teleop.channel(ch).OnClutchButton(true, 0.5);  // press: disengage
  teleop.channel(ch).OnClutchButton(false, 0.55);
  EXPECT_FALSE(teleop.channel(ch).engaged());
  TeleopOutput out = Hold(&teleop, ch, Vec3(1, 0, 0), 0.5, 1.0, &target);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(teleop.state(ch), ChannelState::kDisengaged);
  EXPECT_EQ(target.x(), moved);  // the cap's motion is ignored

  // Meanwhile the operator drags the target elsewhere; engaging again continues from there.
  target = Vec3(0.0, 0.05, 0.1);
  teleop.channel(ch).OnClutchButton(true, 1.0);
  teleop.channel(ch).OnSample({1.0, Vec3(1, 0, 0)});
  out = teleop.Step(1.0, {}, target, Far());
  EXPECT_TRUE(out.started);
  EXPECT_NEAR((out.target - target).norm(), 0, 1e-15);  // no jump at the first frame
  out = teleop.Step(1.0 + kDt, {}, target, Far());
  EXPECT_NEAR((out.target - target).x(), 0.01 * kDt, 1e-12);  // then at the commanded speed
}

TEST(Teleop, HoldClutchMovesOnlyWhileTheButtonIsDown) {
  DeviceConfig c = WorldDevice();
  c.clutch = ClutchMode::kHold;
  Teleop teleop;
  const int ch = teleop.AddChannel(c);
  Vec3 target = Vec3::Zero();
  Hold(&teleop, ch, Vec3(0, 1, 0), 0, 0.3, &target);
  EXPECT_EQ(target.y(), 0);  // not held: disengaged
  teleop.channel(ch).OnClutchButton(true, 0.3);
  Hold(&teleop, ch, Vec3(0, 1, 0), 0.3, 0.6, &target);
  const double moved = target.y();
  EXPECT_GT(moved, 1e-3);
  teleop.channel(ch).OnClutchButton(false, 0.6);
  const TeleopOutput out = Hold(&teleop, ch, Vec3(0, 1, 0), 0.6, 0.9, &target);
  EXPECT_EQ(target.y(), moved);
  EXPECT_FALSE(out.active);
}

TEST(Teleop, DeadmanStopsAMovingDeviceThatFallsSilent) {
  Teleop teleop;
  const int ch = teleop.AddChannel(WorldDevice());
  Vec3 target = Vec3::Zero();
  Hold(&teleop, ch, Vec3(1, 0, 0), 0, 1.0, &target);  // the last sample at about 1 - 1/60
  const double last_sample = 1.0 - kDt;
  // Frames go on without samples: the target keeps moving until the timeout, then stops once.
  bool stopped = false;
  double stop_t = -1, x_at_stop = 0;
  for (double t = 1.0; t < 1.5; t += kDt) {
    const TeleopOutput out = teleop.Step(t, {}, target, Far());
    if (out.active) target = out.target;
    if (out.stopped) {
      ASSERT_FALSE(stopped) << "one stop, not several";
      stopped = true;
      stop_t = t;
      target = out.target;
      x_at_stop = target.x();
    }
  }
  ASSERT_TRUE(stopped);
  EXPECT_GT(stop_t - last_sample, 0.1);
  EXPECT_LE(stop_t - last_sample, 0.1 + kDt + 1e-9);
  EXPECT_EQ(teleop.state(ch), ChannelState::kDeadman);
  EXPECT_EQ(target.x(), x_at_stop);
  // A device at rest that sends nothing is idle, not a deadman stop.
  teleop.channel(ch).OnSample({2.0, Vec3::Zero()});
  teleop.Step(3.0, {}, target, Far());
  EXPECT_EQ(teleop.state(ch), ChannelState::kIdle);
}

TEST(Teleop, DisconnectStopsTheTarget) {
  Teleop teleop;
  const int ch = teleop.AddChannel(WorldDevice());
  Vec3 target = Vec3::Zero();
  Hold(&teleop, ch, Vec3(1, 0, 0), 0, 0.2, &target);
  teleop.channel(ch).OnDisconnect();
  const TeleopOutput out = teleop.Step(0.2, {}, target, Far());
  EXPECT_TRUE(out.stopped);
  EXPECT_FALSE(out.active);
}

TEST(Teleop, TheWorkspaceBoundHoldsTheTargetOnItAndNeverPullsItIn) {
  Teleop teleop;
  DeviceConfig c = WorldDevice();
  c.scale = 1.0;
  const int ch = teleop.AddChannel(c);
  const WorkspaceBound bound{Vec3(0, 0, 0.1), 0.05};
  Vec3 target(0, 0, 0.14);
  TeleopOutput out = Hold(&teleop, ch, Vec3(0, 0, 1), 0, 1.0, &target, {}, bound);
  EXPECT_TRUE(out.at_limit);
  EXPECT_EQ(teleop.state(ch), ChannelState::kAtLimit);
  EXPECT_NEAR((target - bound.center).norm(), 0.05, 1e-12);
  // Sideways along the bound it slides, staying on it.
  Hold(&teleop, ch, Vec3(1, 0, 0), 1.0, 1.5, &target, {}, bound);
  EXPECT_GT(target.x(), 1e-3);
  EXPECT_NEAR((target - bound.center).norm(), 0.05, 1e-12);
  // A target that starts outside (a file put it there) is not pulled in with a jump: it may not
  // go farther out, and may come back in.
  Teleop t2;
  const int c2 = t2.AddChannel(c);
  Vec3 outside(0, 0, 0.3);
  t2.channel(c2).OnSample({0, Vec3(0, 0, 1)});
  out = t2.Step(0, {}, outside, bound);
  EXPECT_NEAR((out.target - outside).norm(), 0, 1e-15);
  out = t2.Step(kDt, {}, outside, bound);
  EXPECT_NEAR(out.target.z(), 0.3, 1e-12);  // outward motion held
  t2.channel(c2).OnSample({kDt, Vec3(0, 0, -1)});
  out = t2.Step(2 * kDt, {}, outside, bound);
  EXPECT_LT(out.target.z(), 0.3);  // inward motion allowed
}

TEST(Teleop, AStalledUiDoesNotMakeTheTargetJump) {
  Teleop teleop;
  const int ch = teleop.AddChannel(WorldDevice());
  Vec3 target = Vec3::Zero();
  teleop.channel(ch).OnSample({0, Vec3(1, 0, 0)});
  teleop.Step(0, {}, target, Far());
  teleop.channel(ch).OnSample({5.0, Vec3(1, 0, 0)});  // five seconds later
  const TeleopOutput out = teleop.Step(5.0, {}, target, Far());
  EXPECT_NEAR(out.target.x(), 0.01 * 0.1, 1e-12);  // at most 0.1 s of motion
}

TEST(Teleop, TwoDevicesAddTheirVelocities) {
  Teleop teleop;
  const int a = teleop.AddChannel(WorldDevice());
  const int b = teleop.AddChannel(WorldDevice());
  ChannelState st;
  teleop.channel(a).OnSample({0, Vec3(1, 0, 0)});
  teleop.channel(b).OnSample({0, Vec3(0, 1, 0)});
  teleop.Step(0, {}, Vec3::Zero(), Far());
  const TeleopOutput out = teleop.Step(0.1, {}, Vec3::Zero(), Far());
  EXPECT_NEAR(out.velocity.x(), teleop.channel(a).Velocity(0.1, {}, &st).x(), 1e-15);
  EXPECT_NEAR(out.velocity.y(), 0.01, 1e-15);
}

TEST(Teleop, SettingsOutOfRangeAreRefusedByName) {
  DeviceConfig c;
  c.scale = 0;
  try {
    TeleopChannel ch(c);
    FAIL() << "scale 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scale"), std::string::npos) << e.what();
  }
  c = DeviceConfig();
  c.max_speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = DeviceConfig();
  c.deadband = 0.95;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

TEST(Teleop, TheBoundIsTheLongestArmThatTheTendonsAllow) {
  const RobotModel model = LoadRobotModel("paper-sim");
  VecQ q = model.NeutralQ();
  q.head<3>() = Vec3(0.1, -0.2, 0.3);
  const WorkspaceBound b = WorkspaceBound::ForRobot(model, q);
  double expected = 0;
  for (const SegmentSpec& s : model.segments) expected += (1 + s.max_strain) * s.normal_length;
  EXPECT_NEAR(b.radius, expected, 1e-15);
  EXPECT_EQ(b.center, Vec3(0.1, -0.2, 0.3));
  // Every tip the tendons can reach lies inside: the corners of the tendon box and a straight arm
  // with every tendon at its longest.
  for (int corner = 0; corner < 8; ++corner) {
    VecQ qc = q;
    for (int i = 0; i < model.num_segments(); ++i) {
      const SegmentSpec& s = model.segments[i];
      for (int j = 0; j < 3; ++j) {
        qc[TendonIndex(i, j)] = (corner >> j) & 1 ? s.MaxLength() : s.MinLength();
      }
    }
    EXPECT_LE((TipPosition(model, qc) - b.center).norm(), b.radius + 1e-12) << corner;
  }
}

}  // namespace
}  // namespace tendril::teleop

namespace tendril::teleop {
namespace {

TEST(TeleopDevices, GamepadSticksAndTriggersMapToTheViewFrame) {
  GamepadInput pad;
  pad.axes[GamepadInput::kLeftTrigger] = pad.axes[GamepadInput::kRightTrigger] = -1;  // released
  EXPECT_TRUE(GamepadAxes(pad).isZero(0));
  pad.axes[GamepadInput::kLeftX] = 0.5f;
  pad.axes[GamepadInput::kLeftY] = -1.0f;  // GLFW: stick pushed up is -1
  EXPECT_EQ(GamepadAxes(pad), Vec3(0.5, 1.0, 0.0));
  pad = GamepadInput();
  pad.axes[GamepadInput::kLeftTrigger] = -1;
  pad.axes[GamepadInput::kRightTrigger] = 1;  // fully pulled: away from the viewer
  EXPECT_EQ(GamepadAxes(pad), Vec3(0, 0, -1));
  pad.axes[GamepadInput::kRightY] = -1;  // right stick up too: still a full deflection
  EXPECT_EQ(GamepadAxes(pad), Vec3(0, 0, -1));
  pad.axes[GamepadInput::kRightTrigger] = -1;
  pad.axes[GamepadInput::kLeftTrigger] = 1;
  pad.axes[GamepadInput::kRightY] = 0;
  EXPECT_EQ(GamepadAxes(pad), Vec3(0, 0, 1));  // the left trigger pulls it toward the viewer
  pad.axes[GamepadInput::kLeftX] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(GamepadAxes(pad).x(), 0);
  pad.buttons[GamepadInput::kLeftBumper] = true;
  pad.buttons[GamepadInput::kStart] = true;
  EXPECT_TRUE(GamepadClutch(pad));
  EXPECT_TRUE(GamepadHold(pad));
}

TEST(TeleopDevices, JogKeysGiveFullDeflectionsThatOppositeKeysCancel) {
  JogKeys k;
  EXPECT_TRUE(JogAxes(k).isZero(0));
  k.right = k.up = k.away = true;
  EXPECT_EQ(JogAxes(k), Vec3(1, 1, -1));
  k.left = true;
  EXPECT_EQ(JogAxes(k), Vec3(0, 1, -1));
  k = JogKeys();
  k.toward = k.down = true;
  EXPECT_EQ(JogAxes(k), Vec3(0, -1, 1));
}

}  // namespace
}  // namespace tendril::teleop
