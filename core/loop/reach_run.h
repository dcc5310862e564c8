// A reach task run in a Simulation (docs/CONVENTIONS.md, Global guide: reach benchmark): the
// modes the benchmark compares, the scenario of a task and the outcome of one run. Shared by
// `tendril bench --reach` and the tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/guide/reach_task.h"
#include "core/world/scenario.h"

namespace tendril {

enum class ReachMode { kPaper, kWholeBody, kHardLimit, kNullSpace, kGuided, kWholeBodyNullLimit };
// "pf-paper", "pf-wholebody", "hardlimit", "nullspace", "guided-wholebody",
// "pf-wholebody-nslimit" (whole-body mode with the limit field in the null space, no guide).
const char* ReachModeName(ReachMode m);
const std::vector<ReachMode>& AllReachModes();
// Sets the method and the options of mode `m` (the other parameters stay).
void SetReachMode(ReachMode m, PlannerParams* params);

// The base of every task: wholebody-demo's arm (paper-sim), start state and parameters (mu 0.25),
// no obstacles, a static target, 20 s.
Scenario ReachBaseScenario();
// `base` with the task's obstacles (static spheres) and target.
Scenario ReachTaskScenario(const Scenario& base, const ReachTask& task);

inline constexpr double kReachTolerance = 0.005;  // reached: final tip error at most this [m]

struct ReachOutcome {
  bool reached = false;       // final error <= kReachTolerance and no contact
  bool contact = false;       // body surface touched an obstacle at some cycle
  double final_error = 0;     // [m]
  double time_to_reach = -1;  // first time the error was <= kReachTolerance, or -1 [s]
  double min_clearance = 0;   // [m]
  int plans = 0, replans = 0, failures = 0;
  std::vector<double> plan_ms;
  std::string guide_message;  // the last no-path message, if any
};

// Runs `sc` for its duration.
ReachOutcome RunReach(const Scenario& sc);

}  // namespace tendril
