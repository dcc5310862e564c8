// Exact signed distance from a point to each convex primitive, with its closest surface point and
// a (sub)gradient of the signed distance (docs/ARCHITECTURE.md, Distances). Negative inside for
// solids (sphere, capsule, box); a triangle has no inside (its distance is >= 0).
#pragma once

#include "core/base/types.h"

namespace tendril {

struct SurfacePoint {
  double distance = 0;           // signed: negative inside the solid [m]
  Vec3 point = Vec3::Zero();     // closest point of the surface [m]
  Vec3 gradient = Vec3::Zero();  // d distance / d query point; unit, or zero where the query
                                 // point is the distance's minimum (a centre, an axis point)
};

// Sphere of centre c and radius r >= 0.
SurfacePoint PointSphereDistance(const Vec3& p, const Vec3& c, double r);
// Capsule: points within r of the segment [a, b] (a == b: a sphere).
SurfacePoint PointCapsuleDistance(const Vec3& p, const Vec3& a, const Vec3& b, double r);
// Box with half extents `half` (any may be 0: a flat box) centred at `pose` (world <- box).
// `pose_inv` is pose.inverse(), passed so that repeated queries need no inversion.
SurfacePoint PointBoxDistance(const Vec3& p, const Vec3& half, const Iso3& pose,
                              const Iso3& pose_inv);
// Triangle (a, b, c), degenerate (collinear or coincident corners) included.
SurfacePoint PointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Closest point of the segment [a, b] to p as its parameter t in [0, 1].
double SegmentParameter(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace tendril
