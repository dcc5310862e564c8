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
  // The kinds whose geometry is not in the record: a mesh's triangles, a point set's points.
  MeshShape* mesh = std::get_if<MeshShape>(&o->shape);
  PointSetShape* set = std::get_if<PointSetShape>(&o->shape);
  if (!mesh && !set) return;
  // The scenario's own obstacle of this id, if it is this shape.
  for (const WorldObstacle& s : WithIds(part)) {
    if (s.id != o->id) continue;
    const auto* s_mesh = std::get_if<MeshShape>(&s.shape);
    if (mesh && s_mesh && s_mesh->file == mesh->file && s_mesh->scale == mesh->scale &&
        s_mesh->triangles) {
      mesh->triangles = s_mesh->triangles;
      return;
    }
    const auto* s_set = std::get_if<PointSetShape>(&s.shape);
    if (set && s_set && s_set->file == set->file && s_set->points) {
      set->points = s_set->points;
      return;
    }
  }
  // Else its file, once.
  try {
    if (mesh) {
      auto& triangles = meshes_[{mesh->file, mesh->scale}];
      if (!triangles) triangles = LoadTriangleMesh(mesh->file, mesh->scale);
      mesh->triangles = triangles;
    } else if (!set->file.empty()) {
      auto& pts = points_[set->file];
      if (!pts) {
        pts = std::make_shared<const std::vector<Vec3>>(
            LoadPointFile(set->file, kDefaultPointCapacity));
      }
      set->points = pts;
    }
  } catch (const std::exception& e) {
    warning_ = "recorded obstacle #" + std::to_string(o->id) + ": " + e.what();
  }
  if (set && !set->points) {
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
    const auto* s_sphere = std::get_if<SphereShape>(&s.shape);
    if (!s_sphere || sphere >= out.size()) continue;
    if (auto* drawn = std::get_if<SphereShape>(&out[sphere].shape)) {
      drawn->draw_mesh = s_sphere->draw_mesh;  // the cycle's spheres are spheres
    }
    out[sphere].id = s.id;
    out[sphere].name = s.name;
    ++sphere;
  }
  const double t = cycle < rec.cycles.size() ? rec.cycles[cycle].time : 0;
  for (const WorldObstacle& s : specs) {
    if (s.kind() != ObstacleKind::kSphere) out.push_back(s.AsOf(t));
  }
  return out;
}

}  // namespace tendril
