// The one obstacle type of the world (docs/ARCHITECTURE.md, Where to add things: an obstacle
// kind): its id and name, its shape (a variant of one shape per kind), its pose and its motion. A
// scenario file's obstacle, the live world's, a snapshot's and a scene's are all this type. The
// planner sees the spheres as `Obstacle`s (the paper's code path) and every other kind through the
// world's GeometryScene (exact distances, docs/ARCHITECTURE.md, Distances).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/base/types.h"
#include "core/geometry/shapes.h"
#include "core/planner/planner.h"

namespace tendril {

// The geometry's kind; each has its shape below (ObstacleShape alternative i is kind i).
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

// The shapes, one per ObstacleKind, each in the obstacle's frame (its origin `center`, its
// orientation `rpy`; a sphere's frame is only its centre). An obstacle holds one of them in its
// variant `shape`; the kind is which (docs/ARCHITECTURE.md, The obstacle table).
struct SphereShape {
  static constexpr ObstacleKind kKind = ObstacleKind::kSphere;
  double radius = 0.01;  // [m]
  // An optional mesh to draw instead of the ball (assets/ relative or absolute; the planner
  // never sees it): "" for none.
  std::string draw_mesh;
};
struct CapsuleShape {
  static constexpr ObstacleKind kKind = ObstacleKind::kCapsule;
  Vec3 a = Vec3::Zero();  // the axis' ends [m]
  Vec3 b = Vec3::Zero();
  double radius = 0.01;  // [m]
};
struct BoxShape {
  static constexpr ObstacleKind kKind = ObstacleKind::kBox;
  Vec3 size = Vec3::Zero();  // full edge lengths [m]
};
struct MeshShape {
  static constexpr ObstacleKind kKind = ObstacleKind::kMesh;
  // The geometry's file as loaded (an absolute path, or as written when not found relative to
  // a file).
  std::string file;
  double scale = 1;  // the file's units to metres (baked into `triangles`)
  std::shared_ptr<const TriangleMesh> triangles;  // [m]
};
struct PointSetShape {
  static constexpr ObstacleKind kKind = ObstacleKind::kPointSet;
  double radius = 0.01;                             // every point's radius [m]
  std::shared_ptr<const std::vector<Vec3>> points;  // [m]
  std::string file;                                 // the file they came from ("" when inline)
};
// Alternative i is the shape of ObstacleKind i (checked below): a new kind adds its shape here,
// and every std::visit with one overload per shape then fails to compile until it handles it.
using ObstacleShape = std::variant<SphereShape, CapsuleShape, BoxShape, MeshShape, PointSetShape>;

namespace obstacle_internal {
template <size_t... I>
constexpr bool ShapesInKindOrder(std::index_sequence<I...>) {
  return ((static_cast<size_t>(std::variant_alternative_t<I, ObstacleShape>::kKind) == I) && ...);
}
}  // namespace obstacle_internal
static_assert(obstacle_internal::ShapesInKindOrder(
                  std::make_index_sequence<std::variant_size_v<ObstacleShape>>()),
              "ObstacleShape: alternative i is the shape of ObstacleKind i");

// The kind of a shape (its alternative).
inline ObstacleKind KindOf(const ObstacleShape& shape) {
  return static_cast<ObstacleKind>(shape.index());
}

// The radius of a shape that has one (a sphere's, a capsule's, a point set's points'), else
// null (a box, a mesh).
double* RadiusOf(ObstacleShape* shape);
const double* RadiusOf(const ObstacleShape& shape);

struct WorldObstacle {
  // Its stable id in the world's obstacle table (docs/ARCHITECTURE.md, The obstacle table):
  // given by the World, kept across edits, deletes, resets and recordings; -1 until then.
  int id = -1;
  // Its name, "" if it has none (a scenario's optional `name:`): unique within the world, of
  // [A-Za-z0-9_.-] and not of the form `<kind>-<n>` (ValidObstacleName); kept as the id is.
  std::string name;
  // Its geometry in its frame; its kind is which shape (kind()).
  ObstacleShape shape;
  // Where the obstacle is at `time`, world frame [m]: the sphere's centre; for every other kind
  // the origin of its frame (the translation of its pose; 0 unless the file gives a pose).
  Vec3 center = Vec3::Zero();
  // Every kind but the sphere: orientation of its frame, roll-pitch-yaw (docs/CONVENTIONS.md,
  // Scenario and robot files) [rad].
  Vec3 rpy = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();  // [m/s], world frame
  bool dragged = false;          // the operator holds it (see ObstacleMotion::kDragged)
  double time = 0;               // the time `center` refers to [s]; 0 in a scenario file

  ObstacleKind kind() const { return KindOf(shape); }

  // A static obstacle of `shape` with its frame at `center` [m].
  static WorldObstacle Of(ObstacleShape shape, const Vec3& center = Vec3::Zero()) {
    WorldObstacle o;
    o.shape = std::move(shape);
    o.center = center;
    return o;
  }
  // A static sphere at `center` [m] of `radius` [m], drawn as `draw_mesh` if given.
  static WorldObstacle Sphere(const Vec3& center, double radius,
                              const std::string& draw_mesh = "") {
    return Of(SphereShape{radius, draw_mesh}, center);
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

// A mesh's scale; 1 for the other kinds (their numbers are metres already).
double MeshScaleOf(const WorldObstacle& o);

}  // namespace tendril
