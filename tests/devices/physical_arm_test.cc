// The emulated motors (devices/emulator/physical_arm.h): the EPOS4's profile ramp and the
// velocity loop's first-order response, checked by the distance a motor travels, which has a
// closed form that does not depend on when the test's thread runs (docs/DEVICES.md, Timing: the
// profile ramp).
#include "devices/emulator/physical_arm.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/model/robot_model.h"

namespace tendril {
namespace {

constexpr double kTau = 0.015;  // [s], the arm's default

// Runs motor 0 at `rpm` until it is steady, then sets zero with `ramp` [rpm/s] and returns the
// turns travelled from then until standstill, with the speed at the last sample before the stop.
double TurnsToStop(double rpm, double ramp, double* speed_before) {
  const RobotModel model = LoadRobotModel("prototype");
  emulator::PhysicalArm arm(model, Vec3::Constant(model.segments[0].normal_length), kTau);
  arm.SetMotorSetpoint(0, rpm);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // 20 tau: steady to 2e-9
  const emulator::ArmTruth before = arm.Sample();
  const double t_set = arm.SetMotorSetpoint(0, 0, ramp);
  *speed_before = before.velocity_rpm[0];
  std::this_thread::sleep_for(std::chrono::milliseconds(
      static_cast<int>(1000 * (ramp > 0 ? rpm / ramp : 0) + 400)));  // the ramp, then 25 tau
  const emulator::ArmTruth after = arm.Sample();
  EXPECT_NEAR(after.velocity_rpm[0], 0.0, 1e-3 * rpm);
  // Less the turns at full speed between the sample and the set (its kinematics take a while,
  // and a loaded machine may pause the thread between them): the arm says when the set took
  // effect, so the correction is exact.
  const double until_set = *speed_before / 60 * (t_set - before.time_s);
  return (after.counts[0] - before.counts[0]) / model.drives.counts_per_turn - until_set;
}

TEST(EmulatedMotor, StopsAtOnceWithoutARampAfterTheVelocityLoopsLag) {
  // Demand zero at once: the motor's speed decays with tau, so it runs on tau * v0.
  double v0 = 0;
  const double turns = TurnsToStop(3000, 0, &v0);
  EXPECT_NEAR(v0, 3000, 1e-3);
  EXPECT_NEAR(turns, v0 / 60 * kTau, 1e-4);
}

TEST(EmulatedMotor, StopsAlongTheProfileDecelerationRamp) {
  // Demand ramps from v0 to zero at a over T = v0 / a; the motor follows it with the lag tau:
  // distance = v0 T / 2 + tau v0 (the lag's tau * (v0 - 0) added to the ramp's area).
  const double a = 20000;  // [rpm/s]
  double v0 = 0;
  const double turns = TurnsToStop(3000, a, &v0);
  const double T = v0 / a;
  EXPECT_NEAR(turns, (v0 * T / 2 + kTau * v0) / 60, 1e-4);
  // Ten times the distance of the stop without a ramp: the ramp is there.
  EXPECT_GT(turns, 5 * v0 / 60 * kTau);
}

}  // namespace
}  // namespace tendril
