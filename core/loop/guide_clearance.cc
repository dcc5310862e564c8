#include "core/loop/guide_clearance.h"

#include <algorithm>

#include "core/guide/scene_clearance.h"

namespace tendril {

void TakePlaces(const World& world, ObstaclePlaces* out) {
  out->spheres = world.spheres();
  out->frames.clear();
  for (const WorldObstacle& o : world.obstacles()) {
    if (o.kind() == ObstacleKind::kSphere) continue;
    out->frames.push_back(o.At(world.time()));
    out->frames.push_back(o.rpy);
  }
}

bool SamePlaces(const ObstaclePlaces& places, const World& world) {
  const std::vector<Obstacle>& s = world.spheres();
  if (places.spheres.size() != s.size()) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    if (places.spheres[i].center != s[i].center || places.spheres[i].radius != s[i].radius)
      return false;
  }
  size_t k = 0;
  for (const WorldObstacle& o : world.obstacles()) {
    if (o.kind() == ObstacleKind::kSphere) continue;
    if (k + 2 > places.frames.size() || places.frames[k] != o.At(world.time()) ||
        places.frames[k + 1] != o.rpy)
      return false;
    k += 2;
  }
  return k == places.frames.size();
}

PlannerParams GuidePlanningParams(const RobotModel& model, const PlannerParams& p) {
  PlannerParams out = p;
  if (!(p.limit_nullspace_below > 0)) return out;
  double zeta = 1;
  for (int s = 0; s < model.num_segments(); ++s) zeta = std::min(zeta, StrainLimit(model, p, s));
  out.zeta = 0.95 * p.limit_nullspace_below * zeta;
  return out;
}

std::unique_ptr<ClearanceField> MakeClearanceField(const RobotModel& model, const World& world) {
  // Every obstacle a sphere: SphereClearance's indices are the world's.
  if (!world.scene()) return std::make_unique<SphereClearance>(model, world.spheres());
  // SceneClearance counts the spheres first, then the scene's (the other kinds, in order): its
  // nearest index is mapped back to the world's.
  std::vector<int> names;
  const std::vector<WorldObstacle>& obstacles = world.obstacles();
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < static_cast<int>(obstacles.size()); ++i) {
      if ((obstacles[i].kind() == ObstacleKind::kSphere) == (pass == 0)) names.push_back(i);
    }
  }
  return std::make_unique<SceneClearance>(
      model, world.spheres(), SceneOfObstacles(obstacles, world.time()), std::move(names));
}

}  // namespace tendril
