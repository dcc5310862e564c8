// The guide's view of the world (docs/CONVENTIONS.md, Global guide): the one place where the
// live World becomes a ClearanceField: its spheres, and every other kind through a GeometryScene
// of its own (SceneClearance; exact, docs/ARCHITECTURE.md, Distances).
#pragma once

#include <memory>
#include <vector>

#include "core/guide/clearance.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"
#include "core/world/world.h"

namespace tendril {

// Where the obstacles of a world are, to tell whether it moved since a path was checked: the
// planning spheres (measured centres included) and the frame (origin, roll-pitch-yaw) of every
// other kind.
struct ObstaclePlaces {
  std::vector<Obstacle> spheres;
  std::vector<Vec3> frames;  // two per non-sphere obstacle, in order: origin, rpy
};
// The places of `world` as of its last Advance (allocates only when they grow).
void TakePlaces(const World& world, ObstaclePlaces* out);
// Whether `world`'s obstacles are where `places` says; never allocates.
bool SamePlaces(const ObstaclePlaces& places, const World& world);

// The planner's parameters the guide plans with: with the limit field in the null space below a
// fraction f of the strain limits, the path keeps every tendon within 0.95 f of its limit, so
// that along it the limit field never holds the tip back (docs/CONVENTIONS.md, Global guide).
PlannerParams GuidePlanningParams(const RobotModel& model, const PlannerParams& p);

// Shared by the headless guide and the GUI worker's guide thread: a failed plan is retried after
// kGuideRetryInterval unless another trigger fires, plans start at most every
// kGuideMinPlanInterval [simulated s], and a re-check refuses a path only when an obstacle comes
// nearer than kGuideRecheckFraction of the margin.
inline constexpr double kGuideRetryInterval = 1.0;
inline constexpr double kGuideMinPlanInterval = 0.1;
inline constexpr double kGuideRecheckFraction = 0.5;

// The obstacles of `world` as of its last Advance (allocates: outside the 1 kHz cycle). `model`
// must outlive the result. Nearest-obstacle indices are the world's (World::obstacles()).
std::unique_ptr<ClearanceField> MakeClearanceField(const RobotModel& model, const World& world);

}  // namespace tendril
