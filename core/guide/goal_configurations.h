// Goal configurations for a tip target (docs/CONVENTIONS.md, Global guide: goals): damped
// least-squares inverse kinematics of the tip from several seeds (the current state, then
// random states in the planning box), kept when the tip is within tolerance and the body is at
// least the margin from every obstacle. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/base/types.h"
#include "core/guide/clearance.h"
#include "core/guide/planning_space.h"
#include "core/model/robot_model.h"

namespace tendril {

struct IkOptions {
  int max_iterations = 100;
  double tolerance = 0.001;  // tip error accepted [m]
  double max_step = 0.02;    // tip error corrected per iteration at most [m]
  double damping = 0.02;     // lambda of J W^-1 (J W^-1)^T + lambda^2 I, in metric units
};

// Damped least squares on the tip position from `seed`, in the planning metric (a step moves the
// body as little as possible), every step clamped into the box. Returns the tip error [m].
double SolveTipIk(const RobotModel& model, const PlanningSpace& space, const Vec3& target,
                  const IkOptions& options, VecQ* q);

struct GoalSamplingOptions {
  int seeds = 16;          // IK runs: the start, then seeds - 1 random states
  int max_goals = 8;       // stop after this many clear goals
  double margin = 0.005;   // body clearance a goal needs [m]
  std::uint64_t seed = 1;  // random seeds' generator
  IkOptions ik;
};

struct GoalSamplingResult {
  std::vector<VecQ> goals;      // tip within tolerance, clearance >= margin
  int converged = 0;            // IK runs that reached the target (clear or not)
  int blocking_obstacle = -1;   // nearest obstacle of the last converged but blocked goal
  double best_tip_error = 1e9;  // [m]
};

GoalSamplingResult SampleGoalConfigurations(const RobotModel& model, const PlanningSpace& space,
                                            const ClearanceField& field, const Vec3& target,
                                            const VecQ& start, const GoalSamplingOptions& options);

// A uniform double in [0, 1) from a 64-bit generator state (splitmix64): the same numbers on
// every platform and standard library, unlike std::uniform_real_distribution.
double UniformUnit(std::uint64_t* state);

}  // namespace tendril
