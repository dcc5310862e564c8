// The one obstacle type of the world (docs/ARCHITECTURE.md, Where to add things: an obstacle
// kind): its geometry, an optional mesh for drawing, and its motion. A scenario file's obstacle,
// the live world's, a snapshot's and a scene's are all this type; only the planner sees spheres
// (`Obstacle`, the planning proxy) and the renderer its own plain data.
#pragma once

#include <string>

#include "core/base/types.h"
#include "core/planner/planner.h"

namespace tendril {

// The geometry's kind. Today every obstacle is a sphere; a capsule, box, mesh or point set would
// add its value here, its own data below, and its planning proxy in PlanningSphere().
enum class ObstacleKind { kSphere };

// How an obstacle moves.
enum class ObstacleMotion {
  kStatic,            // stays at `center`
  kConstantVelocity,  // moves at `velocity` through `center` at `time`
  kDragged,           // held where the operator puts it; `velocity` resumes when dropped
};

struct WorldObstacle {
  ObstacleKind kind = ObstacleKind::kSphere;
  // Where the obstacle is at `time`: the sphere's centre, world frame [m].
  Vec3 center = Vec3::Zero();
  double radius = 0.01;          // kSphere: the sphere's radius [m]
  std::string mesh;              // optional mesh for drawing (assets/ relative or absolute)
  Vec3 velocity = Vec3::Zero();  // [m/s], world frame
  bool dragged = false;          // the operator holds it (see ObstacleMotion::kDragged)
  double time = 0;               // the time `center` refers to [s]; 0 in a scenario file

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
  // The planner's proxy at time t: the sphere itself.
  Obstacle PlanningSphere(double t) const { return {At(t), radius}; }
};

}  // namespace tendril
