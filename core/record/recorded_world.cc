#include "core/record/recorded_world.h"

#include <exception>

#include "core/world/obstacle_files.h"
#include "core/world/scenario_obstacles.h"
#include "core/world/world.h"

namespace tendril {
namespace {

// The part's obstacles with the ids a World built from it gives them.
std::vector<WorldObstacle> WithIds(const Scenario& part) {
  std::vector<WorldObstacle> obstacles = part.obstacles;
  int next_id = 0;
  AssignObstacleIds(&obstacles, &next_id);
  return obstacles;
}

}  // namespace

void RecordedWorld::Attach(const Scenario& part, WorldObstacle* o) {
  if (o->kind != ObstacleKind::kMesh && o->kind != ObstacleKind::kPointSet) return;
  // The scenario's own obstacle of this id, if it is this shape.
  for (const WorldObstacle& s : WithIds(part)) {
    if (s.id != o->id || s.kind != o->kind) continue;
    if (o->kind == ObstacleKind::kMesh && s.mesh == o->mesh && s.scale == o->scale && s.shape) {
      o->shape = s.shape;
      return;
    }
    if (o->kind == ObstacleKind::kPointSet && s.points_file == o->points_file && s.points) {
      o->points = s.points;
      return;
    }
  }
  // Else its file, once.
  try {
    if (o->kind == ObstacleKind::kMesh) {
      auto& mesh = meshes_[{o->mesh, o->scale}];
      if (!mesh) mesh = LoadTriangleMesh(o->mesh, o->scale);
      o->shape = mesh;
    } else if (!o->points_file.empty()) {
      auto& pts = points_[o->points_file];
      if (!pts) {
        pts = std::make_shared<const std::vector<Vec3>>(
            LoadPointFile(o->points_file, kDefaultPointCapacity));
      }
      o->points = pts;
    }
  } catch (const std::exception& e) {
    warning_ = "recorded obstacle #" + std::to_string(o->id) + ": " + e.what();
  }
  if (o->kind == ObstacleKind::kPointSet && !o->points) {
    if (warning_.empty()) {
      warning_ = "recorded obstacle #" + std::to_string(o->id) +
                 ": its points were inline in a scenario that no longer holds them";
    }
  }
}

std::vector<WorldObstacle> RecordedWorld::At(const Recording& rec, size_t cycle,
                                             const Scenario& part) {
  std::vector<WorldObstacle> out = rec.ObstaclesAt(cycle);
  if (rec.TableAt(cycle)) {
    for (WorldObstacle& o : out) Attach(part, &o);
    return out;
  }
  // No table: the cycle's spheres are the part's sphere obstacles in order (each with its
  // drawing mesh and id); its other kinds moved as the scenario says.
  const std::vector<WorldObstacle> specs = WithIds(part);
  size_t sphere = 0;
  for (const WorldObstacle& s : specs) {
    if (s.kind != ObstacleKind::kSphere || sphere >= out.size()) continue;
    out[sphere].mesh = s.mesh;
    out[sphere].id = s.id;
    out[sphere].name = s.name;
    ++sphere;
  }
  const double t = cycle < rec.cycles.size() ? rec.cycles[cycle].time : 0;
  for (const WorldObstacle& s : specs) {
    if (s.kind != ObstacleKind::kSphere) out.push_back(s.AsOf(t));
  }
  return out;
}

}  // namespace tendril
