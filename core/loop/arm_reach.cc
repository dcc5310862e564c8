#include "core/loop/arm_reach.h"

#include "core/guide/goal_configurations.h"

namespace tendril {

Scenario ArmReachScenario(int segments, std::uint64_t seed, const ArmReachOptions& options) {
  std::uint64_t rng = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(segments);
  Scenario sc;
  sc.robot.name = "arm-" + std::to_string(segments) + "x";
  for (int s = 0; s < segments; ++s) {
    SegmentSpec spec;
    spec.normal_length =
        options.min_length + UniformUnit(&rng) * (options.max_length - options.min_length);
    sc.robot.segments.push_back(spec);
  }
  sc.robot.base_locked.fill(true);
  sc.robot.Validate();
  sc.name = sc.robot.name + "-task-" + std::to_string(seed);
  sc.robot_name = sc.robot.name;
  sc.planner = PresetParams(options.preset, sc.robot);
  sc.sim.duration = options.duration;
  sc.sim.seed = seed;
  sc.initial_q = sc.robot.NeutralQ();
  ReachTaskOptions task;
  task.strain_fraction = options.strain_fraction;
  task.min_obstacles = task.max_obstacles = 0;
  const ReachTask t = GenerateReachTask(sc.robot, sc.planner, sc.initial_q, rng, task);
  sc.target.position = t.target;
  return sc;
}

}  // namespace tendril
