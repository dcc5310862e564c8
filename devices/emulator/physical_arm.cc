#include "devices/emulator/physical_arm.h"

#include <algorithm>
#include <cmath>

#include "core/model/kinematics.h"

namespace tendril::emulator {

PhysicalArm::PhysicalArm(const RobotModel& model, const Vec3& initial, double motor_tau_s)
    : model_(model),
      initial_(initial),
      tau_(motor_tau_s),
      t0_(Clock::now()),
      last_(t0_),
      tendon_side_(initial),
      side_q_(model.NeutralQ()),
      effective_q_(model.NeutralQ()) {}

void PhysicalArm::RealisticTipLocked(const Vec3& motor, ArmTruth* t) {
  const double b = model_.plant_model.backlash;
  for (int i = 0; i < 3; ++i) {
    tendon_side_[i] = std::clamp(tendon_side_[i], motor[i] - b, motor[i] + b);
    side_q_[TendonIndex(0, i)] = tendon_side_[i];
  }
  EffectiveTendons(model_, side_q_, &effective_q_);
  body_.Update(model_, effective_q_, &body_kin_);
  t->tip = body_.tip();
  t->tip_axis = body_.tip_axis();
}

double PhysicalArm::Now() const {
  return std::chrono::duration<double>(Clock::now() - t0_).count();
}

void PhysicalArm::AdvanceLocked(Clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_).count();
  if (dt <= 0) return;
  last_ = now;
  // Exact step of v' = (setpoint - v) / tau and x' = v over dt.
  const double a = std::exp(-dt / tau_);
  for (int i = 0; i < 3; ++i) {
    const double v0 = rpm_[i], c = setpoint_[i];
    const double turns = c * dt + (v0 - c) * tau_ * (1 - a);  // in rpm * s
    counts_[i] += turns / 60.0 * model_.drives.counts_per_turn;
    rpm_[i] = c + (v0 - c) * a;
  }
  obstacle_ += obstacle_velocity_ * dt;
}

ArmTruth PhysicalArm::Sample() {
  ArmTruth t;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = Clock::now();
    AdvanceLocked(now);
    t.time_s = std::chrono::duration<double>(now - t0_).count();
    t.counts = counts_;
    t.velocity_rpm = rpm_;
    t.obstacle = obstacle_;
  }
  const DriveConfig& d = model_.drives;
  const double m_per_count = 2 * M_PI * d.pulley_radius / (d.counts_per_turn * d.gear_ratio);
  for (int i = 0; i < 3; ++i) t.tendons[i] = initial_[i] + t.counts[i] * m_per_count;
  if (!model_.plant_model.Ideal()) {
    std::lock_guard<std::mutex> lock(mu_);
    RealisticTipLocked(t.tendons, &t);
    return t;
  }
  VecQ q = model_.NeutralQ();
  for (int i = 0; i < 3; ++i) q[TendonIndex(0, i)] = t.tendons[i];
  KinematicsWorkspace ws;
  UpdateKinematics(model_, q, &ws);
  const Iso3 tip = PointFrame(ws, model_.num_segments() - 1, 1.0);
  t.tip = tip.translation();
  t.tip_axis = tip.linear().col(2);
  return t;
}

void PhysicalArm::SetMotorSetpoint(int i, double rpm) {
  std::lock_guard<std::mutex> lock(mu_);
  AdvanceLocked(Clock::now());
  setpoint_[i] = rpm;
}

void PhysicalArm::SetObstacle(const Vec3& world, const Vec3& velocity) {
  std::lock_guard<std::mutex> lock(mu_);
  AdvanceLocked(Clock::now());
  obstacle_ = world;
  obstacle_velocity_ = velocity;
}

}  // namespace tendril::emulator
