// Obstacles of every kind and the exact distance queries against the arm's body, with a
// scene-level BVH over the obstacles so that a query costs with what is near
// (docs/ARCHITECTURE.md, Distances).
//
// Usage: add obstacles (allocates), move them with the setters, Commit() (rebuilds the scene BVH
// without allocation), then query as often as needed; queries allocate nothing and take a
// per-caller GeometryScratch.
#pragma once

#include <cstdint>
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

// What an earlier query learnt about one tube (a segment's body), for the next cycle's query of the
// same segment (docs/ARCHITECTURE.md, Distances: coherence): in scene state `generation`, every
// obstacle's surface was at least `lower` from the tube through x[] of radius `radius`.
inline constexpr int kMemoSamples = 16;
// A search's result is within kArcTolerance above the minimum; a memo's bound is the result less
// twice that, which covers rounding too [m].
inline constexpr double kMemoSlack = 2 * kArcTolerance;
// The tolerance of the probes that renew memos: they only bound, so they can stop early [m].
inline constexpr double kProbeTolerance = 1e-5;
struct ArcMemo {
  std::uint64_t generation = 0;  // GeometryScene::generation() it holds for; 0: nothing known
  double lower = 0;              // [m]
  double upper = 0;              // some obstacle's surface at most this far [m] (inf: unknown)
  double radius = 0;             // body radius [m]
  double bend = 0;               // kappa * length^2 of the arc [m]
  double length = 0;             // of the arc (0: a ball) [m]
  Vec3 x[kMemoSamples + 1];      // backbone points at xi = k / kMemoSamples [m]
};
// An upper bound of how far any point of the tube `arc` lies from the memo's tube [m]: the
// largest distance of the samples at equal xi, plus the bound (bend_a + bend_b) h^2 / 8 of the
// difference's second derivative between them, plus the change of radius.
double MemoDisplacement(const ArcMemo& memo, const Arc& arc);

// Where one obstacle is placed (the setters' state), for bounding how far it moves later
// (GeometryScene::Displacement).
struct ObstaclePlacement {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // sphere centre (a); capsule ends [m]
  double radius = 0;                        // sphere, capsule [m]
  Iso3 pose = Iso3::Identity();             // box, mesh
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
  // The planner's closest-point queries, one per segment, and its fixed PSPs' ball queries, by
  // segment and xi (QueryArcCoherent).
  static constexpr int kPspSlotsPerSegment = 11;
  ArcMemo segment_memo[kMaxSegments];
  ArcMemo psp_memo[kMaxSegments * kPspSlotsPerSegment];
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
  // QueryArc's result, the same hits bit for bit, often without its search: `memo` holds what
  // the queries of this tube's segment learnt before (ProbeClear).
  int QueryArcCoherent(const Arc& arc, double cutoff, double margin, GeometryScratch* scratch,
                       GeometryHit* hits, int max_hits, ArcMemo* memo) const;
  // True if every obstacle's surface is provably at least `cutoff` from the tube: by `memo`
  // (the tube moved less since than the memo's bound allows), or else by a search up to
  // cutoff + margin to kProbeTolerance, which renews *memo (unless the memo shows an obstacle
  // surely within cutoff). False: something may be within cutoff.
  bool ProbeClear(const Arc& arc, double cutoff, double margin, GeometryScratch* scratch,
                  ArcMemo* memo) const;
  // True if `memo` alone proves every obstacle's surface at least `cutoff` from the tube `arc`.
  bool ProvablyClear(const ArcMemo& memo, const Arc& arc, double cutoff) const;
  // Renews *memo for `arc`: every obstacle's surface at least `lower` from it, and one at most
  // `upper` (infinity: not known).
  void Remember(const Arc& arc, double lower, double upper, ArcMemo* memo) const;
  // The nearest obstacle to the tube if its surface is closer than cutoff (its hit into *hit,
  // within `tolerance` of the minimum), each obstacle searched below the nearest found so far.
  bool NearestObstacle(const Arc& arc, double cutoff, GeometryScratch* scratch, GeometryHit* hit,
                       double tolerance = kArcTolerance) const;
  // Changes with every Commit(), unique among all scenes of the process.
  std::uint64_t generation() const { return generation_; }
  // Changes with every Add (the ids and the shapes: kinds, box sizes, meshes, point capacities),
  // unique among all scenes of the process; 0 for a scene without obstacles. The setters keep it.
  std::uint64_t layout() const { return layout_; }
  // Where obstacle `id` is now, and an upper bound of how far any point of it lies from where
  // it was at `before` (taken in the same layout) [m]: exact for a rigid motion (the largest
  // displacement of its local box's corners), the ends' and the radius' change for a capsule;
  // infinity for a point set, whose points change freely.
  ObstaclePlacement Placement(int id) const;
  double Displacement(int id, const ObstaclePlacement& before) const;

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
                        GeometryHit* hit, double tolerance = kArcTolerance) const;
  bool MeshDistance(const Obstacle& o, int id, const Arc& arc, double stop, GeometryScratch* s,
                    bool broad_phase, double tolerance, GeometryHit* hit) const;
  // True if the memo says that some obstacle is certainly within cutoff of the tube.
  bool SurelyNear(const ArcMemo& memo, const Arc& arc, double cutoff) const;
  bool PointSetDistance(const Obstacle& o, int id, const Arc& arc, const ArcSampling& sampling,
                        double stop, GeometryScratch* s, bool broad_phase, GeometryHit* hit) const;

  std::vector<Obstacle> obstacles_;
  std::vector<Aabb> scene_boxes_;  // of the non-empty obstacles, in scene_ids_ order
  std::vector<int> scene_ids_;
  Bvh scene_bvh_;
  bool dirty_ = false;
  std::uint64_t generation_ = 0;
  std::uint64_t layout_ = 0;
};

}  // namespace tendril
