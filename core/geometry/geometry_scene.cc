#include "core/geometry/geometry_scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tendril {
namespace {

void CheckFinite(const Vec3& v, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(what) + " is not finite");
}
void CheckSize(double r, const char* what) {
  if (!(r >= 0) || !std::isfinite(r)) {
    throw std::invalid_argument(std::string(what) + " must be finite and >= 0");
  }
}
void CheckPose(const Iso3& pose) {
  if (!pose.matrix().allFinite()) throw std::invalid_argument("pose is not finite");
}

// Scene states are numbered across all scenes, so that a memo never mistakes one scene for
// another that took its address (the process's one counter; starts above 0, "nothing known").
std::uint64_t NextGeneration() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

GeometryHit MakeHit(const Arc& arc, int id, int primitive, const ArcEval& e) {
  GeometryHit h;
  h.obstacle = id;
  h.primitive = primitive;
  h.distance = e.s.distance - arc.radius;
  h.sigma = e.sigma;
  h.xi = arc.length > 0 ? std::clamp(e.sigma / arc.length, 0.0, 1.0) : 0.0;
  h.backbone_point = e.x;
  h.normal = e.s.gradient;
  h.body_point = e.x - arc.radius * e.s.gradient;
  h.obstacle_point = e.s.point;
  return h;
}

// The closest point of the arc to the ball (c, r): exact in closed form.
ArcEval BallOnArc(const Arc& arc, const Vec3& c, double r) {
  const ArcPointResult cp = ClosestArcPoint(arc, c);
  ArcEval e;
  e.sigma = cp.sigma;
  e.x = cp.x;
  e.s = PointSphereDistance(cp.x, c, r);
  return e;
}

}  // namespace

int GeometryScene::Add(Obstacle o) {
  obstacles_.push_back(std::move(o));
  const int id = size() - 1;
  UpdateBox(id);
  scene_boxes_.resize(obstacles_.size());
  scene_ids_.resize(obstacles_.size());
  scene_bvh_.Reserve(size());
  dirty_ = true;
  layout_ = NextGeneration();
  return id;
}

int GeometryScene::AddSphere(const Vec3& centre, double radius) {
  CheckFinite(centre, "sphere centre");
  CheckSize(radius, "sphere radius");
  Obstacle o;
  o.kind = ShapeKind::kSphere;
  o.a = centre;
  o.radius = radius;
  return Add(std::move(o));
}

int GeometryScene::AddCapsule(const Vec3& a, const Vec3& b, double radius) {
  CheckFinite(a, "capsule end a");
  CheckFinite(b, "capsule end b");
  CheckSize(radius, "capsule radius");
  Obstacle o;
  o.kind = ShapeKind::kCapsule;
  o.a = a;
  o.b = b;
  o.radius = radius;
  return Add(std::move(o));
}

int GeometryScene::AddBox(const Vec3& size, const Iso3& pose) {
  for (int k = 0; k < 3; ++k) CheckSize(size[k], "box size");
  CheckPose(pose);
  Obstacle o;
  o.kind = ShapeKind::kBox;
  o.half = 0.5 * size;
  o.pose = pose;
  o.pose_inv = pose.inverse();
  return Add(std::move(o));
}

int GeometryScene::AddMesh(std::shared_ptr<const TriangleMesh> mesh, const Iso3& pose) {
  if (!mesh) throw std::invalid_argument("mesh is null");
  CheckPose(pose);
  Obstacle o;
  o.kind = ShapeKind::kMesh;
  o.mesh = std::move(mesh);
  o.pose = pose;
  o.pose_inv = pose.inverse();
  return Add(std::move(o));
}

int GeometryScene::AddPointSet(int capacity, double point_radius) {
  Obstacle o;
  o.kind = ShapeKind::kPointSet;
  o.points = std::make_unique<PointSet>(capacity, point_radius);
  return Add(std::move(o));
}

GeometryScene::Obstacle& GeometryScene::Get(int id, ShapeKind kind, const char* what) {
  if (id < 0 || id >= size() || obstacles_[id].kind != kind) {
    throw std::invalid_argument(std::string(what) + ": obstacle " + std::to_string(id) +
                                " is not of that kind");
  }
  dirty_ = true;
  return obstacles_[id];
}

void GeometryScene::SetSphere(int id, const Vec3& centre, double radius) {
  CheckFinite(centre, "sphere centre");
  CheckSize(radius, "sphere radius");
  Obstacle& o = Get(id, ShapeKind::kSphere, "SetSphere");
  o.a = centre;
  o.radius = radius;
  UpdateBox(id);
}

void GeometryScene::SetCapsule(int id, const Vec3& a, const Vec3& b, double radius) {
  CheckFinite(a, "capsule end a");
  CheckFinite(b, "capsule end b");
  CheckSize(radius, "capsule radius");
  Obstacle& o = Get(id, ShapeKind::kCapsule, "SetCapsule");
  o.a = a;
  o.b = b;
  o.radius = radius;
  UpdateBox(id);
}

void GeometryScene::SetPose(int id, const Iso3& pose) {
  CheckPose(pose);
  const bool mesh = id >= 0 && id < size() && obstacles_[id].kind == ShapeKind::kMesh;
  Obstacle& o = Get(id, mesh ? ShapeKind::kMesh : ShapeKind::kBox, "SetPose");
  o.pose = pose;
  o.pose_inv = pose.inverse();
  UpdateBox(id);
}

void GeometryScene::SetPoints(int id, const Vec3* points, int n) {
  Obstacle& o = Get(id, ShapeKind::kPointSet, "SetPoints");
  o.points->Set(points, n);
  UpdateBox(id);
}

void GeometryScene::UpdateBox(int id) {
  Obstacle& o = obstacles_[id];
  switch (o.kind) {
    case ShapeKind::kSphere:
      o.box = PointBox(o.a, o.radius);
      break;
    case ShapeKind::kCapsule:
      o.box = PointBox(o.a, o.radius);
      o.box.Extend(PointBox(o.b, o.radius));
      break;
    case ShapeKind::kBox: {
      Aabb local;
      local.lo = -o.half;
      local.hi = o.half;
      o.box = TransformAabb(o.pose, local);
      break;
    }
    case ShapeKind::kMesh:
      o.box = TransformAabb(o.pose, o.mesh->box());
      break;
    case ShapeKind::kPointSet:
      o.box = o.points->box();
      break;
  }
}

void GeometryScene::Commit() {
  int n = 0;
  for (int id = 0; id < size(); ++id) {
    if (obstacles_[id].box.Empty()) continue;  // a point set without points
    scene_boxes_[n] = obstacles_[id].box;
    scene_ids_[n] = id;
    ++n;
  }
  scene_bvh_.Build(scene_boxes_.data(), n);
  dirty_ = false;
  generation_ = NextGeneration();
}

namespace {

// Depth-first over `bvh`, the nearer child first so that the best pair is found early and prunes
// the rest: `bound(node)` is a lower bound of the distance inside a node, a node whose bound is
// not below `cutoff()` (read at every visit: leaves lower it) is skipped, and `leaf(item)` sees
// every item of the leaves reached. `stack` holds 2 Bvh::kMaxDepth entries; nothing allocates.
template <typename Bound, typename Cutoff, typename Leaf>
void VisitNearestFirst(const Bvh& bvh, GeometryScratch::Entry* stack, const Bound& bound,
                       const Cutoff& cutoff, const Leaf& leaf) {
  int top = 0;
  stack[top++] = {bvh.root(), bound(bvh.root())};
  while (top > 0) {
    const GeometryScratch::Entry e = stack[--top];
    if (e.bound >= cutoff()) continue;
    const Bvh::Node& n = bvh.node(e.node);
    if (n.left < 0) {
      for (int k = 0; k < n.count; ++k) leaf(bvh.item(n.first + k));
      continue;
    }
    const double bl = bound(n.left);
    const double br = bound(n.right);
    if (bl <= br) {
      stack[top++] = {n.right, br};
      stack[top++] = {n.left, bl};
    } else {
      stack[top++] = {n.left, bl};
      stack[top++] = {n.right, br};
    }
  }
}

}  // namespace

bool GeometryScene::MeshDistance(const Obstacle& o, int id, const Arc& world_arc, double stop,
                                 GeometryScratch* s, bool broad_phase, double tolerance,
                                 GeometryHit* hit) const {
  const TriangleMesh& mesh = *o.mesh;
  const Arc arc = TransformArc(o.pose_inv, world_arc);
  SampleArc(arc, &s->local);
  ArcEval best, cand;
  int best_t = -1;
  auto try_triangle = [&](int t) {
    const double limit = stop - tolerance;
    if (ArcBoxLowerBound(s->local, mesh.triangle_box(t)) >= limit) return;
    const Vec3 &a = mesh.vertex(t, 0), &b = mesh.vertex(t, 1), &c = mesh.vertex(t, 2);
    auto dist = [&](const Vec3& x) { return PointTriangleDistance(x, a, b, c); };
    if (MinimiseOnArc(arc, s->local, mesh.triangle_box(t), dist, stop, &s->search, &cand,
                      tolerance)) {
      best = cand;
      best_t = t;
      stop = cand.s.distance;
    }
  };
  if (!broad_phase) {
    for (int t = 0; t < mesh.num_triangles(); ++t) try_triangle(t);
  } else {
    const Bvh& bvh = mesh.bvh();
    auto bound = [&](int node) {
      return ArcBoxTightBound(s->local, bvh.node(node).box, stop - tolerance);
    };
    VisitNearestFirst(
        bvh, s->inner, bound, [&] { return stop - tolerance; }, try_triangle);
  }
  if (best_t < 0) return false;
  // Back to the world frame.
  best.x = o.pose * best.x;
  best.s.point = o.pose * best.s.point;
  best.s.gradient = o.pose.linear() * best.s.gradient;
  *hit = MakeHit(world_arc, id, best_t, best);
  return true;
}

bool GeometryScene::PointSetDistance(const Obstacle& o, int id, const Arc& arc,
                                     const ArcSampling& sampling, double stop, GeometryScratch* s,
                                     bool broad_phase, GeometryHit* hit) const {
  const PointSet& ps = *o.points;
  ArcEval best;
  int best_i = -1;
  auto try_point = [&](int i) {
    const ArcEval e = BallOnArc(arc, ps.point(i), ps.radius());
    if (e.s.distance < stop) {
      best = e;
      best_i = i;
      stop = e.s.distance;
    }
  };
  if (ps.size() == 0) return false;
  if (!broad_phase) {
    for (int i = 0; i < ps.size(); ++i) try_point(i);
  } else {
    const Bvh& bvh = ps.bvh();
    // The balls suffice here: a point's exact distance costs about as much as a tighter bound.
    auto bound = [&](int node) { return ArcBoxLowerBound(sampling, bvh.node(node).box); };
    VisitNearestFirst(
        bvh, s->inner, bound, [&] { return stop; }, try_point);
  }
  if (best_i < 0) return false;
  *hit = MakeHit(arc, id, best_i, best);
  return true;
}

bool GeometryScene::ArcObstacleDistance(const Arc& arc, int id, double cutoff, GeometryScratch* s,
                                        GeometryHit* hit, bool broad_phase) const {
  if (id < 0 || id >= size()) throw std::invalid_argument("no obstacle " + std::to_string(id));
  SampleArc(arc, &s->world);
  return ObstacleDistance(arc, id, cutoff + arc.radius, s, broad_phase, hit);
}

bool GeometryScene::ObstacleDistance(const Arc& arc, int id, double stop, GeometryScratch* s,
                                     bool broad_phase, GeometryHit* hit, double tolerance) const {
  const Obstacle& o = obstacles_[id];
  const ArcSampling& sampling = s->world;
  ArcEval e;
  bool found = false;
  switch (o.kind) {
    case ShapeKind::kSphere:
      e = BallOnArc(arc, o.a, o.radius);
      found = e.s.distance < stop;
      break;
    case ShapeKind::kCapsule: {
      auto dist = [&](const Vec3& x) { return PointCapsuleDistance(x, o.a, o.b, o.radius); };
      found = MinimiseOnArc(arc, sampling, o.box, dist, stop, &s->search, &e, tolerance);
      break;
    }
    case ShapeKind::kBox: {
      auto dist = [&](const Vec3& x) { return PointBoxDistance(x, o.half, o.pose, o.pose_inv); };
      found = MinimiseOnArc(arc, sampling, o.box, dist, stop, &s->search, &e, tolerance);
      break;
    }
    case ShapeKind::kMesh:
      return MeshDistance(o, id, arc, stop, s, broad_phase, tolerance, hit);
    case ShapeKind::kPointSet:
      return PointSetDistance(o, id, arc, sampling, stop, s, broad_phase, hit);
  }
  if (found) *hit = MakeHit(arc, id, -1, e);
  return found;
}

int GeometryScene::QueryArc(const Arc& arc, double cutoff, GeometryScratch* s, GeometryHit* hits,
                            int max_hits) const {
  if (dirty_) throw std::logic_error("GeometryScene: query before Commit()");
  const int root = scene_bvh_.root();
  if (root < 0 || max_hits <= 0) return 0;
  SampleArc(arc, &s->world);
  const double stop = cutoff + arc.radius;
  int count = 0;
  int top = 0;
  s->outer[top++] = {root, ArcBoxLowerBound(s->world, scene_bvh_.node(root).box)};
  while (top > 0) {
    const GeometryScratch::Entry e = s->outer[--top];
    if (e.bound >= stop) continue;
    const Bvh::Node& n = scene_bvh_.node(e.node);
    if (n.left >= 0) {
      s->outer[top++] = {n.left, ArcBoxLowerBound(s->world, scene_bvh_.node(n.left).box)};
      s->outer[top++] = {n.right, ArcBoxLowerBound(s->world, scene_bvh_.node(n.right).box)};
      continue;
    }
    for (int k = 0; k < n.count; ++k) {
      const int id = scene_ids_[scene_bvh_.item(n.first + k)];
      if (ArcBoxLowerBound(s->world, obstacles_[id].box) >= stop) continue;
      if (count < max_hits && ObstacleDistance(arc, id, stop, s, true, &hits[count])) ++count;
    }
  }
  return count;
}

bool GeometryScene::NearestObstacle(const Arc& arc, double cutoff, GeometryScratch* s,
                                    GeometryHit* hit, double tolerance) const {
  if (dirty_) throw std::logic_error("GeometryScene: query before Commit()");
  const int root = scene_bvh_.root();
  if (root < 0) return false;
  SampleArc(arc, &s->world);
  double stop = cutoff + arc.radius;
  bool found = false;
  auto bound = [&](int node) { return ArcBoxLowerBound(s->world, scene_bvh_.node(node).box); };
  auto leaf = [&](int item) {
    const int id = scene_ids_[item];
    if (ArcBoxLowerBound(s->world, obstacles_[id].box) >= stop) return;
    GeometryHit h;
    if (ObstacleDistance(arc, id, stop, s, true, &h, tolerance)) {
      *hit = h;
      found = true;
      stop = h.distance + arc.radius;
    }
  };
  VisitNearestFirst(
      scene_bvh_, s->outer, bound, [&] { return stop; }, leaf);
  return found;
}

ObstaclePlacement GeometryScene::Placement(int id) const {
  const Obstacle& o = obstacles_[id];
  ObstaclePlacement p;
  p.a = o.a;
  p.b = o.b;
  p.radius = o.radius;
  p.pose = o.pose;
  return p;
}

double GeometryScene::Displacement(int id, const ObstaclePlacement& before) const {
  const Obstacle& o = obstacles_[id];
  // Plus a rounding margin far above the transforms' own error.
  constexpr double kRounding = 1e-12;
  switch (o.kind) {
    case ShapeKind::kSphere:
      return (o.a - before.a).norm() + std::abs(o.radius - before.radius) + kRounding;
    case ShapeKind::kCapsule:  // a point of the axis moves as the ends' interpolation
      return std::max((o.a - before.a).norm(), (o.b - before.b).norm()) +
             std::abs(o.radius - before.radius) + kRounding;
    case ShapeKind::kBox:
    case ShapeKind::kMesh: {
      // x -> (pose - before.pose) x is affine, so its norm is convex: largest at a corner of
      // any convex set around the shape, here its box in its own frame.
      Aabb local;
      local.lo = -o.half;
      local.hi = o.half;
      if (o.kind == ShapeKind::kMesh) local = o.mesh->box();
      double m = 0;
      for (int k = 0; k < 8; ++k) {
        const Vec3 c(k & 1 ? local.hi.x() : local.lo.x(), k & 2 ? local.hi.y() : local.lo.y(),
                     k & 4 ? local.hi.z() : local.lo.z());
        m = std::max(m, (o.pose * c - before.pose * c).squaredNorm());
      }
      return std::sqrt(m) + kRounding;
    }
    case ShapeKind::kPointSet:
      break;
  }
  return std::numeric_limits<double>::infinity();
}

double MemoDisplacement(const ArcMemo& memo, const Arc& arc) {
  if (arc.length == 0 && memo.length == 0) {  // two balls
    return (arc.origin - memo.x[0]).norm() + std::abs(arc.radius - memo.radius) + 1e-12;
  }
  double m = 0;
  for (int k = 0; k <= kMemoSamples; ++k) {
    const double sigma = arc.length * k / kMemoSamples;
    m = std::max(m, (arc.Point(sigma) - memo.x[k]).squaredNorm());
  }
  const double h = 1.0 / kMemoSamples;
  const double curve = 0.125 * h * h * (memo.bend + arc.kappa * arc.length * arc.length);
  // Plus a rounding margin far above the samples' own error.
  return std::sqrt(m) + curve + std::abs(arc.radius - memo.radius) + 1e-12;
}

bool GeometryScene::ProvablyClear(const ArcMemo& memo, const Arc& arc, double cutoff) const {
  if (memo.generation != generation_ || dirty_) return false;
  if (!(memo.lower > cutoff)) return false;  // cheap test before the displacement
  return memo.lower - MemoDisplacement(memo, arc) >= cutoff;
}

bool GeometryScene::SurelyNear(const ArcMemo& memo, const Arc& arc, double cutoff) const {
  if (memo.generation != generation_ || dirty_ || !(memo.upper < cutoff)) return false;
  return memo.upper + MemoDisplacement(memo, arc) < cutoff;
}

void GeometryScene::Remember(const Arc& arc, double lower, double upper, ArcMemo* memo) const {
  memo->generation = generation_;
  memo->lower = lower;
  memo->upper = upper;
  memo->radius = arc.radius;
  memo->bend = arc.kappa * arc.length * arc.length;
  memo->length = arc.length;
  if (arc.length == 0) {
    for (int k = 0; k <= kMemoSamples; ++k) memo->x[k] = arc.origin;
    return;
  }
  for (int k = 0; k <= kMemoSamples; ++k) memo->x[k] = arc.Point(arc.length * k / kMemoSamples);
}

bool GeometryScene::ProbeClear(const Arc& arc, double cutoff, double margin, GeometryScratch* s,
                               ArcMemo* memo) const {
  if (ProvablyClear(*memo, arc, cutoff)) return true;
  if (SurelyNear(*memo, arc, cutoff)) return false;  // a probe could not prove it clear
  GeometryHit h;
  const double upto = cutoff + margin;
  const bool near = NearestObstacle(arc, upto, s, &h, kProbeTolerance);
  const double found = near ? h.distance : upto;
  Remember(arc, found - kProbeTolerance - kMemoSlack,
           near ? h.distance : std::numeric_limits<double>::infinity(), memo);
  return memo->lower >= cutoff;
}

int GeometryScene::QueryArcCoherent(const Arc& arc, double cutoff, double margin,
                                    GeometryScratch* s, GeometryHit* hits, int max_hits,
                                    ArcMemo* memo) const {
  if (ProbeClear(arc, cutoff, margin, s, memo)) return 0;
  const int n = QueryArc(arc, cutoff, s, hits, max_hits);
  if (n == max_hits) {
    memo->generation = 0;  // some may have been dropped: nothing known
  } else if (n == 0) {
    Remember(arc, cutoff - kMemoSlack, std::numeric_limits<double>::infinity(), memo);
  } else {
    double nearest = hits[0].distance;  // the nearest of all: the others are beyond the cutoff
    for (int h = 1; h < n; ++h) nearest = std::min(nearest, hits[h].distance);
    Remember(arc, nearest - kMemoSlack, nearest, memo);
  }
  return n;
}

int GeometryScene::QueryPoint(const Vec3& p, double radius, double cutoff, GeometryScratch* s,
                              GeometryHit* hits, int max_hits) const {
  return QueryArc(PointArc(p, radius), cutoff, s, hits, max_hits);
}

}  // namespace tendril
