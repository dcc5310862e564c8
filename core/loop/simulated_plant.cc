#include "core/loop/simulated_plant.h"

#include <algorithm>
#include <cmath>

namespace tendril {

SimulatedPlant::SimulatedPlant(const RobotModel& model, const VecQ& initial_q,
                               double tracker_noise_m, unsigned long long seed)
    : model_(model),
      q_(initial_q),
      applied_(VecQ::Zero(model.dof())),
      noise_(tracker_noise_m),
      rng_(seed) {}

bool SimulatedPlant::Start(std::string* error) {
  if (q_.size() != model_.dof() || !q_.allFinite()) {
    if (error) *error = "simulated plant: initial state has the wrong size or is not finite";
    return false;
  }
  return true;
}

PlantStatus SimulatedPlant::Read(PlantReading* r) {
  r->time_s = time_;
  r->q = q_;
  UpdateKinematics(model_, q_, &kin_);
  r->tip = kin_.frame_o[model_.num_segments()];
  if (noise_ > 0) {
    for (int i = 0; i < 3; ++i) r->tip[i] += noise_ * normal_(rng_);
  }
  r->tip_measured = true;
  r->num_tracked_obstacles = 0;
  return {};
}

PlantStatus SimulatedPlant::Command(const VecQ& qdot, double dt) {
  if (qdot.size() != model_.dof() || !qdot.allFinite() || !(dt > 0)) {
    applied_.setZero(model_.dof());
    return {PlantFault::kBadCommand, "simulated plant: non-finite or mis-sized command refused"};
  }
  // Scale the whole vector so that every actuator respects its speed limit: keeps the
  // direction the planner chose (per-entry clipping would not).
  const ActuatorLimits& lim = model_.limits;
  double scale = 1;
  for (int i = 0; i < model_.dof(); ++i) {
    const double cap = i < 3          ? lim.base_linear_speed
                       : i < kBaseDof ? lim.base_angular_speed
                                      : lim.tendon_speed;
    const double v = std::abs(qdot[i]);
    if (v > cap) scale = std::min(scale, cap / v);
  }
  last_scale_ = scale;
  applied_ = scale * qdot;
  for (int i = 0; i < kBaseDof; ++i) {
    if (model_.base_locked[i]) applied_[i] = 0;
  }
  for (int s = 0; s < model_.num_segments(); ++s) {
    const SegmentSpec& spec = model_.segments[s];
    for (int j = 0; j < 3; ++j) {
      const int i = TendonIndex(s, j);
      const double next = q_[i] + applied_[i] * dt;
      const double clamped = std::clamp(next, spec.MinLength(), spec.MaxLength());
      if (clamped != next) ++bound_hits_;
      applied_[i] = (clamped - q_[i]) / dt;
      q_[i] = clamped;
    }
  }
  for (int i = 0; i < kBaseDof; ++i) q_[i] += applied_[i] * dt;
  time_ += dt;
  return {};
}

}  // namespace tendril
