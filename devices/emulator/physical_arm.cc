#include "devices/emulator/physical_arm.h"

#include <algorithm>
#include <cmath>

#include "core/model/kinematics.h"

namespace tendril::emulator {
namespace {

// The arm's motors pull their tendons by L - l whatever the host believes its routing to be: the
// host's `routing` is not the arm's (its truth is `plant_model.routing`, docs/CALIBRATION.md).
RobotModel WithoutHostRouting(RobotModel m) {
  m.routing.clear();
  return m;
}

}  // namespace

PhysicalArm::PhysicalArm(const RobotModel& model, const Vec3& initial, double motor_tau_s)
    : model_(WithoutHostRouting(model)),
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

namespace {

// Exact step over h of v' = (d(t) - v) / tau with the demand d(t) = d0 + r t, and x' = v:
// v(t) = d(t) - r tau + (v0 - d0 + r tau) e^(-t/tau). Returns the distance (rpm * s).
double RampStep(double h, double tau, double d0, double r, double* v) {
  const double a = std::exp(-h / tau);
  const double c0 = *v - d0 + r * tau;
  const double turns = d0 * h + 0.5 * r * h * h - r * tau * h + c0 * tau * (1 - a);
  *v = d0 + r * h - r * tau + c0 * a;
  return turns;
}

}  // namespace

void PhysicalArm::AdvanceLocked(Clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_).count();
  if (dt <= 0) return;
  last_ = now;
  // The demand ramps to the setpoint (a linear piece, then constant), the motor follows it;
  // each piece stepped exactly.
  for (int i = 0; i < 3; ++i) {
    const double c = setpoint_[i];
    double& d = demand_[i];
    if (ramp_[i] <= 0) d = c;
    double turns = 0, left = dt;
    if (d != c) {
      const double r = c > d ? ramp_[i] : -ramp_[i];
      const double h = std::min(left, (c - d) / r);
      turns += RampStep(h, tau_, d, r, &rpm_[i]);
      d = h < left ? c : d + r * h;
      left -= h;
    }
    if (left > 0) turns += RampStep(left, tau_, d, 0, &rpm_[i]);
    counts_[i] += turns / 60.0 * model_.drives.counts_per_turn;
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
    AddMarkerOffset(&t);
    return t;
  }
  VecQ q = model_.NeutralQ();
  for (int i = 0; i < 3; ++i) q[TendonIndex(0, i)] = t.tendons[i];
  KinematicsWorkspace ws;
  UpdateKinematics(model_, q, &ws);
  const Iso3 tip = PointFrame(ws, model_.num_segments() - 1, 1.0);
  t.tip = tip.translation();
  t.tip_axis = tip.linear().col(2);
  AddMarkerOffset(&t);
  return t;
}

// The tracked coil sits `tip_marker_offset` beyond the backbone's end along its tangent.
void PhysicalArm::AddMarkerOffset(ArmTruth* t) const {
  if (model_.tracker.tip_marker_offset != 0) {
    t->tip += model_.tracker.tip_marker_offset * t->tip_axis;
  }
}

double PhysicalArm::SetMotorSetpoint(int i, double rpm, double ramp_rpm_s) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  AdvanceLocked(now);
  setpoint_[i] = rpm;
  ramp_[i] = std::max(0.0, ramp_rpm_s);
  return std::chrono::duration<double>(now - t0_).count();
}

void PhysicalArm::SetObstacle(const Vec3& world, const Vec3& velocity) {
  std::lock_guard<std::mutex> lock(mu_);
  AdvanceLocked(Clock::now());
  obstacle_ = world;
  obstacle_velocity_ = velocity;
}

}  // namespace tendril::emulator
