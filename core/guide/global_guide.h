// The global guide (docs/CONVENTIONS.md, Global guide): a collision-free path in the actuator
// space from the current state to a configuration whose tip is at the target, planned with
// OMPL's RRTConnect (docs/USER_GUIDE.md, Global guide: why RRTConnect), shortened in the time left.
// Every state on the path, between waypoints too, is at least `margin` from every obstacle.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/guide/clearance.h"
#include "core/guide/goal_configurations.h"
#include "core/guide/planning_space.h"
#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril {

struct GuideParams {
  double margin = 0.005;         // body clearance of every state on the path [m]
  double time_budget = 0.2;      // wall time for goals, search and shortening [s]
  long long max_iterations = 0;  // search iterations at most (0: only the time bounds it)
  std::uint64_t seed = 1;        // goal seeds, sampling and shortening: same seed, same path
  // Smallest piece of a motion the check halves down to, as a fraction of the margin (a motion
  // that comes closer than the margin plus about this much is refused).
  double resolution_fraction = 0.1;
  double range = 0.05;          // RRTConnect's step, in metric units (about metres of body motion)
  int shortcut_attempts = 100;  // random shortcut tries after a path is found
  double waypoint_spacing = 0.005;  // output waypoints at most this far apart (motion bound) [m]
  // A start closer than the margin (an obstacle came near) is first moved up the clearance
  // gradient until it is clear by the margin; that first motion keeps at least the start's
  // clearance minus escape_slack. false: such a start is a failure.
  bool escape_start = true;
  double escape_slack = 0.0005;  // [m]
  PlanningSpaceOptions space;
  GoalSamplingOptions goals;  // its margin and seed are taken from here
};

enum class GuideStatus {
  kFound,
  kTargetInObstacle,  // the target is inside an obstacle or too near it for the tip body
  kStartInCollision,  // the current state touches an obstacle, or is nearer than the margin
                      // and cannot back away (escape_start)
  kOutsideWorkspace,  // no configuration within the limits puts the tip at the target
  kNoClearGoal,       // the tip reaches the target only with the body near an obstacle
  kNoPathInTime,      // goals exist, no path found within the time or iteration budget
};
const char* GuideStatusName(GuideStatus s);

struct GuidePath {
  GuideStatus status = GuideStatus::kNoPathInTime;
  int obstacle = -1;            // the obstacle a status names, or -1
  std::string message;          // "no path: target inside obstacle 2" and the like
  Vec3 target = Vec3::Zero();   // the tip target it was planned for [m]
  std::vector<VecQ> waypoints;  // start first, a goal configuration last
  bool escaped = false;         // the start was nearer than the margin; waypoint 1 backs away
  std::vector<Vec3> tip_curve;  // tip position of every waypoint, world frame [m]
  VecQ metric;                  // PlanningSpace::weights(): the follower's metric
  int goals = 0;                // clear goal configurations the search had
  double plan_ms = 0;           // wall time of the whole call [ms]
  double goals_ms = 0;          // of it: goal configurations [ms]
  double search_ms = 0;         // of it: the search [ms] (the rest: shortening, densifying)
  double length = 0;            // sum of waypoint-to-waypoint motion bounds [m]
  long long evaluations = 0;    // clearance evaluations of the search and the shortening
  bool found() const { return status == GuideStatus::kFound; }
};

// Plans from `start` to the tip target. `field` gives the obstacles; `params_planner` the strain
// limits (zeta). Allocates; never call it in the 1 kHz loop. Throws std::invalid_argument
// ("global guide: ...") for a start of the wrong size, non-finite inputs or bad parameters.
GuidePath PlanGuidePath(const RobotModel& model, const PlannerParams& params_planner,
                        const GuideParams& params, const VecQ& start, const Vec3& target,
                        const ClearanceField& field);

// Checks every motion of a path with the guide's motion check (for a path planned earlier in a
// world that may have moved). Returns the index of the first waypoint whose motion to the next
// is refused, or -1 if the whole path is clear.
int FirstBlockedMotion(const PlanningSpace& space, const ClearanceField& field,
                       const std::vector<VecQ>& waypoints, double margin, double resolution);

}  // namespace tendril
