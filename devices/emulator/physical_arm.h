// The emulated prototype's physics: a single-segment arm whose three tendons are wound on
// motor pulleys (first-order motor velocity response), plus the obstacle that carries the
// tracker's second coil. Thread-safe: both device emulators query and drive it. A robot file with
// a `plant_model` block makes the arm move like the RealisticPlant (docs/USER_GUIDE.md, A plant
// that is not the model): friction play, slack and stretch between the motors and the backbone, and
// gravity sag; the tracker then sees that true body's tip.
#pragma once

#include <array>
#include <chrono>
#include <mutex>

#include "core/base/types.h"
#include "core/loop/realistic_plant.h"
#include "core/model/robot_model.h"

namespace tendril::emulator {

struct ArmTruth {
  double time_s = 0;
  std::array<double, 3> counts{};        // motor encoder positions [counts]
  std::array<double, 3> velocity_rpm{};  // motor shaft speeds [rpm]
  Vec3 tendons = Vec3::Zero();           // tendon lengths at the motors [m]
  Vec3 tip = Vec3::Zero();               // tip position, world [m]
  Vec3 tip_axis = Vec3::UnitZ();         // backbone tangent at the tip, world
  Vec3 obstacle = Vec3::Zero();          // obstacle coil position, world [m]
};

class PhysicalArm {
 public:
  using Clock = std::chrono::steady_clock;

  // Tendons start at `initial` lengths (encoder counts 0 there).
  PhysicalArm(const RobotModel& model, const Vec3& initial, double motor_tau_s = 0.015);

  // Advances the motors to now and returns the state.
  ArmTruth Sample();
  // Motor speed setpoint [rpm]; i in 0..2. As an EPOS4 in profile velocity mode does, the
  // drive's demand speed moves to it at `ramp_rpm_s` (its profile acceleration when speeding
  // up, its deceleration when slowing down; 0: at once), and the velocity loop tracks the
  // demand (first order, motor_tau_s) (docs/DEVICES.md, Timing: the profile ramp). Returns the
  // time [s, as Now()] at which the new setpoint took effect.
  double SetMotorSetpoint(int i, double rpm, double ramp_rpm_s = 0);
  void SetObstacle(const Vec3& world, const Vec3& velocity = Vec3::Zero());
  double Now() const;
  const RobotModel& model() const { return model_; }

 private:
  void AdvanceLocked(Clock::time_point now);
  // The true tip and axis for motor-side tendon lengths (RealisticPlant's body); under mu_.
  void RealisticTipLocked(const Vec3& motor_tendons, ArmTruth* t);

  void AddMarkerOffset(ArmTruth* t) const;

  const RobotModel model_;
  const Vec3 initial_;
  const double tau_;
  const Clock::time_point t0_;
  std::mutex mu_;
  Clock::time_point last_;
  std::array<double, 3> counts_{};
  std::array<double, 3> rpm_{};
  std::array<double, 3> setpoint_{};
  std::array<double, 3> demand_{};  // the profile generator's speed, ramping to setpoint_ [rpm]
  std::array<double, 3> ramp_{};    // its rate [rpm/s]; 0: the demand is the setpoint
  Vec3 obstacle_ = Vec3(0.04, 0.0, 0.10);
  Vec3 obstacle_velocity_ = Vec3::Zero();
  // The realistic arm (under mu_): each tendon's side of the friction play band, and scratch.
  Vec3 tendon_side_;
  VecQ side_q_, effective_q_;
  TrueBody body_;
  KinematicsWorkspace body_kin_;
};

}  // namespace tendril::emulator
