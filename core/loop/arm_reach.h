// Reach tasks on arms of any size (docs/CONVENTIONS.md, Scenario and robot files: presets): a
// random arm of 1-5 segments of 50-250 mm on a fixed base, started straight, and a static
// target at the tip of a random in-limit configuration, with no obstacle and the planner's
// defaults for that arm (the arm preset). `tendril bench --arms` and the tests run them.
#pragma once

#include <cstdint>

#include "core/loop/reach_run.h"
#include "core/planner/planner_presets.h"

namespace tendril {

struct ArmReachOptions {
  double min_length = 0.05, max_length = 0.25;  // segment length L [m]
  double strain_fraction = 0.7;                 // target tendons within this of the limit
  double duration = 20;                         // [s]
  PlannerPreset preset = PlannerPreset::kArm;
};

// Task `seed` on an arm of `segments` segments (1..12): deterministic per (segments, seed).
Scenario ArmReachScenario(int segments, std::uint64_t seed, const ArmReachOptions& options = {});

}  // namespace tendril
