// Obstacles of every kind and the exact distance queries against the arm's body, with a
// scene-level BVH over the obstacles so that a query costs with what is near
// (docs/ARCHITECTURE.md, Distances).
//
// Usage: add obstacles (allocates), move them with the setters, Commit() (rebuilds the scene BVH
// without allocation), then query as often as needed; queries allocate nothing and take a
// per-caller GeometryScratch.
#pragma once

#include <memory>
#include <vector>

#include "core/geometry/arc_search.h"
#include "core/geometry/shapes.h"

namespace tendril {

enum class ShapeKind { kSphere, kCapsule, kBox, kMesh, kPointSet };

// The closest pair of one obstacle to one arc tube (or ball).
struct GeometryHit {
  int obstacle = -1;
  int primitive = -1;   // triangle or point index; -1 for a solid
  double distance = 0;  // signed: body surface to obstacle surface, negative = penetration [m]
  double sigma = 0;     // arc length of the backbone point [m]
  double xi = 0;        // sigma / length, in [0, 1] (0 for a ball)
  Vec3 backbone_point = Vec3::Zero();  // [m]
  Vec3 body_point = Vec3::Zero();      // on the body surface [m]
  Vec3 obstacle_point = Vec3::Zero();  // on the obstacle surface [m]
  Vec3 normal = Vec3::Zero();  // unit, from the obstacle toward the backbone (0 if undefined)
};

struct GeometryScratch {
  struct Entry {
    int node = 0;
    double bound = 0;
  };
  ArcSampling world, local;
  ArcSearchScratch search;
  Entry outer[2 * Bvh::kMaxDepth];
  Entry inner[2 * Bvh::kMaxDepth];
};

class GeometryScene {
 public:
  // Each returns the obstacle's id (its index). Throws std::invalid_argument for non-finite or
  // negative sizes.
  int AddSphere(const Vec3& centre, double radius);
  int AddCapsule(const Vec3& a, const Vec3& b, double radius);
  int AddBox(const Vec3& size, const Iso3& pose);  // full edge lengths [m], any may be 0
  int AddMesh(std::shared_ptr<const TriangleMesh> mesh, const Iso3& pose);
  int AddPointSet(int capacity, double point_radius);

  void SetSphere(int id, const Vec3& centre, double radius);
  void SetCapsule(int id, const Vec3& a, const Vec3& b, double radius);
  void SetPose(int id, const Iso3& pose);             // box or mesh
  void SetPoints(int id, const Vec3* points, int n);  // point set; see PointSet::Set

  // Rebuilds the scene BVH after adds and setters; no allocation.
  void Commit();

  int size() const { return static_cast<int>(obstacles_.size()); }
  ShapeKind kind(int id) const { return obstacles_[id].kind; }
  const Aabb& box(int id) const { return obstacles_[id].box; }

  // Every obstacle whose surface is closer than `cutoff` to the tube (arc.radius around the
  // arc): its closest pair, into hits[0..max_hits); returns how many (at most max_hits; further
  // ones are dropped). Requires Commit() after the last change (std::logic_error otherwise).
  int QueryArc(const Arc& arc, double cutoff, GeometryScratch* scratch, GeometryHit* hits,
               int max_hits) const;
  // The same for the ball of radius `radius` at p.
  int QueryPoint(const Vec3& p, double radius, double cutoff, GeometryScratch* scratch,
                 GeometryHit* hits, int max_hits) const;

  // One obstacle's closest pair if closer than cutoff; `broad_phase` false checks every
  // triangle or point (the reference the tests compare with).
  bool ArcObstacleDistance(const Arc& arc, int id, double cutoff, GeometryScratch* scratch,
                           GeometryHit* hit, bool broad_phase = true) const;

 private:
  struct Obstacle {
    ShapeKind kind = ShapeKind::kSphere;
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();                    // sphere centre (a); capsule ends
    double radius = 0;                                          // sphere, capsule
    Vec3 half = Vec3::Zero();                                   // box half extents
    Iso3 pose = Iso3::Identity(), pose_inv = Iso3::Identity();  // box, mesh
    std::shared_ptr<const TriangleMesh> mesh;
    std::unique_ptr<PointSet> points;
    Aabb box;  // world
  };
  int Add(Obstacle o);
  void UpdateBox(int id);
  Obstacle& Get(int id, ShapeKind kind, const char* what);
  // stop: in backbone-to-surface distance; s->world holds SampleArc(arc).
  bool ObstacleDistance(const Arc& arc, int id, double stop, GeometryScratch* s, bool broad_phase,
                        GeometryHit* hit) const;
  bool MeshDistance(const Obstacle& o, int id, const Arc& arc, double stop, GeometryScratch* s,
                    bool broad_phase, GeometryHit* hit) const;
  bool PointSetDistance(const Obstacle& o, int id, const Arc& arc, const ArcSampling& sampling,
                        double stop, GeometryScratch* s, bool broad_phase, GeometryHit* hit) const;

  std::vector<Obstacle> obstacles_;
  std::vector<Aabb> scene_boxes_;  // of the non-empty obstacles, in scene_ids_ order
  std::vector<int> scene_ids_;
  Bvh scene_bvh_;
  bool dirty_ = false;
};

}  // namespace tendril
