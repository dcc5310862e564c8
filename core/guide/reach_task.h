// Random reachable tasks (docs/CONVENTIONS.md, Global guide: reach tasks), deterministic per
// seed: the target is the tip of a random configuration with every tendon within a fraction of
// its strain limit and the base at rest, and spheres lie near the straight line from the start
// tip to the target, each far enough from the body in the start and in that configuration that
// a collision-free goal exists.
#pragma once

#include <cstdint>
#include <vector>

#include "core/base/types.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"
#include "core/planner/planner_params.h"

namespace tendril {

struct ReachTaskOptions {
  double strain_fraction = 0.5;  // goal tendons within this fraction of the strain limit
  int min_obstacles = 2;
  int max_obstacles = 3;
  double obstacle_radius = 0.01;      // [m]
  double min_clearance = 0.012;       // obstacle to body surface in start and goal [m]
  double max_line_offset = 0.02;      // sphere centre to the start-target line at most [m]
  double min_target_distance = 0.03;  // target at least this far from the start tip [m]
  int max_attempts = 200;             // draws per obstacle before a new target is drawn
};

struct ReachTask {
  std::uint64_t seed = 0;
  VecQ start;  // the start configuration (as given)
  VecQ goal;   // the configuration whose tip is the target (collision-free)
  Vec3 target = Vec3::Zero();
  Vec3 start_tip = Vec3::Zero();
  std::vector<Obstacle> obstacles;
};

// Task number `seed` from `start`; zeta from `params` (or the robot's). Throws
// std::invalid_argument when the options leave no room for the obstacles.
ReachTask GenerateReachTask(const RobotModel& model, const PlannerParams& params, const VecQ& start,
                            std::uint64_t seed, const ReachTaskOptions& options = {});

}  // namespace tendril
