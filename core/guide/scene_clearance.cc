#include "core/guide/scene_clearance.h"

#include <stdexcept>
#include <string>

#include "core/geometry/arc.h"
#include "core/planner/scene_repulsion.h"

namespace tendril {

SceneClearance::SceneClearance(const RobotModel& model, std::vector<Obstacle> spheres,
                               std::unique_ptr<const GeometryScene> scene, std::vector<int> names)
    : model_(model),
      spheres_(model, std::move(spheres)),
      scene_(std::move(scene)),
      names_(std::move(names)) {
  if (!names_.empty() && static_cast<int>(names_.size()) != num_obstacles())
    throw std::invalid_argument("SceneClearance: " + std::to_string(names_.size()) + " names for " +
                                std::to_string(num_obstacles()) + " obstacles");
}

int SceneClearance::Name(int index) const {
  return index < 0 || names_.empty() ? index : names_[index];
}

int SceneClearance::num_obstacles() const {
  return spheres_.num_obstacles() + (scene_ ? scene_->size() : 0);
}

double SceneClearance::Clearance(const VecQ& q, int* nearest) const {
  KinematicsWorkspace kin;
  UpdateKinematics(model_, q, &kin);
  int index = -1;
  double best = spheres_.Clearance(kin, &index);
  if (scene_) {
    // Per call: the guide may ask from several threads.
    auto scratch = std::make_unique<SceneQueryScratch>();
    for (int s = 0; s < model_.num_segments(); ++s) {
      GeometryHit hit;
      const Arc arc = SegmentArc(kin, s, model_.segments[s].body_radius);
      if (NearestSceneHit(*scene_, arc, best, scratch.get(), &hit) && hit.distance < best) {
        best = hit.distance;
        index = spheres_.num_obstacles() + hit.obstacle;
      }
    }
  }
  if (nearest) *nearest = Name(index);
  return best;
}

double SceneClearance::PointClearance(const Vec3& p, int* nearest) const {
  int index = -1;
  double best = spheres_.PointClearance(p, &index);
  if (scene_) {
    auto scratch = std::make_unique<SceneQueryScratch>();
    GeometryHit hit;
    if (NearestSceneHit(*scene_, PointArc(p, 0), best, scratch.get(), &hit) &&
        hit.distance < best) {
      best = hit.distance;
      index = spheres_.num_obstacles() + hit.obstacle;
    }
  }
  if (nearest) *nearest = Name(index);
  return best;
}

}  // namespace tendril
