// Axis-aligned bounding boxes and the bounds the broad phases prune with
// (docs/ARCHITECTURE.md, Distances).
#pragma once

#include <algorithm>
#include <limits>

#include "core/base/types.h"

namespace tendril {

struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  void Extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool Empty() const { return !(lo.x() <= hi.x()); }
  Vec3 Centre() const { return 0.5 * (lo + hi); }
};

inline Aabb PointBox(const Vec3& p, double r) {
  Aabb b;
  b.lo = p.array() - r;
  b.hi = p.array() + r;
  return b;
}

// Distance from point p to the box (0 inside) [m].
inline double DistanceToAabb(const Aabb& b, const Vec3& p) {
  const Vec3 d = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(Vec3::Zero());
  return d.norm();
}

// The box of `local` (in its own frame) after the transform T: a box around the result.
inline Aabb TransformAabb(const Iso3& T, const Aabb& local) {
  const Vec3 c = T * local.Centre();
  const Vec3 h = T.linear().cwiseAbs() * (0.5 * (local.hi - local.lo));
  Aabb b;
  b.lo = c - h;
  b.hi = c + h;
  return b;
}

}  // namespace tendril
