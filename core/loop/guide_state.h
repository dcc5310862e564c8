// What a Simulation keeps for the global guide (docs/CONVENTIONS.md, Global guide: in the loop):
// the path in effect, a plan that waits for its simulated latency, why a new plan is wanted, the
// counts the run's JSON reports and the events it lists.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/guide/global_guide.h"
#include "core/guide/planning_space.h"
#include "core/loop/events.h"
#include "core/loop/guide_clearance.h"
#include "core/planner/guided_attraction.h"
#include "core/planner/planner.h"

namespace tendril {

// Why the guide wants a new path (kNone: the path in effect is fine).
enum class GuideReplanReason {
  kNone,
  kNoPath,          // no path yet, or the last plan found none
  kTargetMoved,     // the target moved more than guide_replan_distance from the path's
  kObstacleOnPath,  // an obstacle crosses what is left of the path
  kLocalMinimum,    // the planner's local-minimum detector fired since the path was planned, or
                    // the follower made no progress along the path for kGuideStallTime
  kStale,           // a plan arrived for a world that moved and its path is blocked now
};
const char* GuideReplanReasonName(GuideReplanReason r);

inline constexpr double kGuideStallTime = 2.0;  // [s]

struct GuideStats {
  int plans = 0;                // PlanGuidePath calls
  int replans = 0;              // of them, for a reason other than "no path yet"
  int failures = 0;             // of them, without a path
  int over_budget = 0;          // of them, slower than guide_latency (headless runs)
  std::vector<double> plan_ms;  // wall time of every call
  double MedianPlanMs() const;
};

// A guide event of the run: a plan, a replan and its reason, or a no-path state.
struct GuideEvent {
  double time_s = 0;
  EventKind kind = EventKind::kGuidePlan;  // kGuidePlan, kGuideNoPath, kGuideStale
  std::string detail;  // "target-moved: 42 waypoints, 12.3 ms", "no path: target inside ..."
};

struct GuideState {
  std::shared_ptr<const GuidePath> path;  // in effect (found) or null
  std::unique_ptr<PlanningSpace> space;   // the path's, for re-checks
  Vec3 path_target = Vec3::Zero();        // the target the path was planned for
  int progress = 0;                       // the follower's piece
  double progress_s = 0;                  // when it last advanced [s]
  GuideCarrot carrot;
  // A headless plan waiting for its latency.
  std::shared_ptr<const GuidePath> pending;
  double pending_apply_s = 0;
  Vec3 pending_target = Vec3::Zero();
  ObstaclePlaces pending_world;  // where the obstacles were when it was planned
  GuideReplanReason pending_reason = GuideReplanReason::kNone;
  // When the next plan may start [s] (after a failure: a retry interval).
  double next_plan_s = 0;
  long long minimum_events = 0;  // the detector's events when the path was planned
  ObstaclePlaces checked_world;  // where they were when the path was last checked
  std::string last_message;      // of the last failure (events only on change)
  bool external = false;         // an outside thread plans and calls SetGuidePath
  GuideReplanReason reason = GuideReplanReason::kNoPath;
  GuideStats stats;
  std::vector<GuideEvent> events;
};

}  // namespace tendril
