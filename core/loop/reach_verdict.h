// Whether a run reached its target, and if not the likely reason (docs/CONVENTIONS.md, Command
// line: run summary). The run JSON's `target_reached`, the warning `tendril run` prints on
// stderr and the GUI's status line all come from here.
#pragma once

#include "core/loop/simulation.h"

namespace tendril {

struct ReachVerdict {
  bool judged = false;   // false: the target still moved at the end (target_reached: null)
  bool reached = false;  // final tip error <= sim.reach_tolerance
  double error = 0;      // final tip error [m]
  double tolerance = 0;  // [m]
  // When judged and not reached: "out of reach", "no path", "obstacle", "limit field" or
  // "not settled", then ": " and what was seen, in one line.
  char reason[256] = {};
};

// The verdict of `sim` as it stands (at the end of a run: the run's). Allocates nothing, so the
// GUI's worker can judge every snapshot.
ReachVerdict JudgeReach(const Simulation& sim);

// How far the arm reaches at most from its base: the sum of (1 + zeta) L [m].
double ArmReach(const RobotModel& robot);

}  // namespace tendril
