// The simulated arm: integrates commanded actuator velocities with speed limits and clamps the
// tendons at their physical bounds; optional Gaussian tracker noise, deterministic per seed.
#pragma once

#include <random>

#include "core/loop/plant.h"
#include "core/model/kinematics.h"
#include "core/model/robot_model.h"

namespace tendril {

class SimulatedPlant : public Plant {
 public:
  SimulatedPlant(const RobotModel& model, const VecQ& initial_q, double tracker_noise_m = 0,
                 unsigned long long seed = 1);

  const char* Name() const override { return "sim"; }
  bool Start(std::string* error) override;
  void Stop() override {}
  PlantStatus Read(PlantReading* reading) override;
  PlantStatus Command(const VecQ& qdot, double dt) override;

  const VecQ& q() const { return q_; }
  // Velocity actually applied in the last Command (after limits) [m/s, rad/s].
  const VecQ& applied_qdot() const { return applied_; }
  // Fraction by which the last command was scaled down to respect the speed limits (1 = none).
  double last_scale() const { return last_scale_; }
  // Number of (cycle, tendon) pairs that hit a physical bound.
  long long bound_hits() const { return bound_hits_; }
  void SetState(const VecQ& q) { q_ = q; }

 private:
  const RobotModel& model_;
  VecQ q_;
  VecQ applied_;
  double time_ = 0;
  double noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  KinematicsWorkspace kin_;
  double last_scale_ = 1;
  long long bound_hits_ = 0;
};

}  // namespace tendril
