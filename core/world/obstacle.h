// The one obstacle type of the world (docs/ARCHITECTURE.md, Where to add things: an obstacle
// kind): its geometry, an optional mesh for drawing, and its motion. A scenario file's obstacle,
// the live world's, a snapshot's and a scene's are all this type. The planner sees the spheres
// as `Obstacle`s (the paper's code path) and every other kind through the world's
// GeometryScene (exact distances, docs/ARCHITECTURE.md, Distances).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/geometry/shapes.h"
#include "core/planner/planner.h"

namespace tendril {

// The geometry's kind; each has its data below and its place in World::SyncScene.
enum class ObstacleKind { kSphere, kCapsule, kBox, kMesh, kPointSet };
const char* ObstacleKindName(ObstacleKind kind);   // in files and messages ("points")
const char* ObstacleKindLabel(ObstacleKind kind);  // in the GUI ("point set")

// The longest obstacle name [characters].
inline constexpr size_t kMaxObstacleNameLength = 64;
// True if `name` may name an obstacle: 1 to kMaxObstacleNameLength characters of
// [A-Za-z0-9_.-], and not `<kind>-<n>` or `<kind>-i<n>` (the names the network interface gives
// obstacles without one, docs/INTERFACE.md). Else false with *error saying why.
bool ValidObstacleName(const std::string& name, std::string* error);

// How an obstacle moves.
enum class ObstacleMotion {
  kStatic,            // stays at `center`
  kConstantVelocity,  // moves at `velocity` through `center` at `time`
  kDragged,           // held where the operator puts it; `velocity` resumes when dropped
};

struct WorldObstacle {
  // Its stable id in the world's obstacle table (docs/ARCHITECTURE.md, The obstacle table):
  // given by the World, kept across edits, deletes, resets and recordings; -1 until then.
  int id = -1;
  // Its name, "" if it has none (a scenario's optional `name:`): unique within the world, of
  // [A-Za-z0-9_.-] and not of the form `<kind>-<n>` (ValidObstacleName); kept as the id is.
  std::string name;
  ObstacleKind kind = ObstacleKind::kSphere;
  // Where the obstacle is at `time`, world frame [m]: the sphere's centre; for every other kind
  // the origin of its frame (the translation of its pose; 0 unless the file gives a pose).
  Vec3 center = Vec3::Zero();
  double radius = 0.01;  // kSphere, kCapsule: radius; kPointSet: every point's radius [m]
  // kSphere: optional mesh for drawing (assets/ relative or absolute); kMesh: the geometry's
  // file as loaded (an absolute path, or as written when not found relative to a file).
  std::string mesh;
  Vec3 velocity = Vec3::Zero();  // [m/s], world frame
  bool dragged = false;          // the operator holds it (see ObstacleMotion::kDragged)
  double time = 0;               // the time `center` refers to [s]; 0 in a scenario file

  // Every kind but the sphere: orientation of its frame, roll-pitch-yaw (docs/CONVENTIONS.md,
  // Scenario and robot files) [rad].
  Vec3 rpy = Vec3::Zero();
  Vec3 size = Vec3::Zero();  // kBox: full edge lengths in its frame [m]
  Vec3 a = Vec3::Zero();     // kCapsule: the axis' ends in its frame [m]
  Vec3 b = Vec3::Zero();
  double scale = 1;  // kMesh: the file's units to metres (baked into `shape`)
  std::shared_ptr<const TriangleMesh> shape;  // kMesh: the triangles in its frame [m]
  // kPointSet: the points in its frame [m], and the file they came from ("" inline).
  std::shared_ptr<const std::vector<Vec3>> points;
  std::string points_file;

  // A static sphere at `center` [m] of `radius` [m], drawn as `mesh` if given.
  static WorldObstacle Sphere(const Vec3& center, double radius, const std::string& mesh = "") {
    WorldObstacle o;
    o.center = center;
    o.radius = radius;
    o.mesh = mesh;
    return o;
  }

  ObstacleMotion motion() const {
    if (dragged) return ObstacleMotion::kDragged;
    return velocity == Vec3::Zero() ? ObstacleMotion::kStatic : ObstacleMotion::kConstantVelocity;
  }
  // Position at time t [s]. For `time` = 0 this is exactly center + t * velocity.
  Vec3 At(double t) const { return dragged ? center : Vec3(center + (t - time) * velocity); }
  // The same obstacle described at time t (center = At(t), time = t).
  WorldObstacle AsOf(double t) const {
    WorldObstacle o = *this;
    if (t == time) return o;  // exactly as described
    o.center = At(t);
    o.time = t;
    return o;
  }
  // Its frame at time t (world from obstacle): rotation from rpy, translation At(t).
  Iso3 PoseAt(double t) const;
  // Its name, if it has one, and its kind and size in words, e.g. "sphere r 0.0100",
  // "'door' box 0.0400 x 0.0200 x 0.0100", "mesh 'a.stl' x 0.001" (events and logs name
  // obstacles by id and this).
  std::string Describe() const;
  // The planner's proxy at time t (with its id): the sphere itself; for the other kinds a sphere
  // around the obstacle (for picking and overviews; the planner uses their exact geometry).
  Obstacle PlanningSphere(double t) const;
};

}  // namespace tendril
