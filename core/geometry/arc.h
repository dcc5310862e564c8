// One segment's backbone as a circular arc in world coordinates, its samples and piece bounds for
// the broad phase, and the exact closest point of the arc to a point (docs/ARCHITECTURE.md,
// Distances). The body is the tube of radius `radius` around the arc.
#pragma once

#include "core/geometry/aabb.h"
#include "core/model/kinematics.h"

namespace tendril {

struct Arc {
  Vec3 origin = Vec3::Zero();  // backbone point at sigma = 0 [m]
  Vec3 axis = Vec3::UnitZ();   // unit tangent at sigma = 0
  Vec3 bend = Vec3::UnitX();   // unit, normal to axis: the direction the arc curves toward
  double kappa = 0;            // curvature >= 0 [1/m]
  double length = 0;           // arc length s >= 0 (0: a single point) [m]
  double radius = 0;           // body radius around the backbone [m]

  // Backbone point at arc length sigma in [0, length] (stable as kappa -> 0).
  Vec3 Point(double sigma) const;
};

// Segment `segment` of `ws` with body radius `radius`.
Arc SegmentArc(const KinematicsWorkspace& ws, int segment, double radius);
// A ball of radius `radius` at p, as a zero-length arc.
Arc PointArc(const Vec3& p, double radius);
// The arc seen from another frame: T maps the arc's frame into the new one.
Arc TransformArc(const Iso3& T, const Arc& arc);
// Largest distance of an arc piece of length h from its chord [m].
double ArcSagitta(double kappa, double h);

// The arc cut into equal pieces (each at most 0.25 rad and 1 cm, at most kMaxArcPieces), with
// their end points and the balls around them (chord midpoint, half the chord: an arc piece under
// half a turn lies inside). Small balls make the broad phases tight near the body.
inline constexpr int kMaxArcPieces = 32;
struct ArcSampling {
  int pieces = 0;  // 0 for a zero-length arc: one sample
  double piece_length = 0;
  double sigma[kMaxArcPieces + 1] = {};
  Vec3 x[kMaxArcPieces + 1];
  Vec3 centre[kMaxArcPieces];
  double ball_radius[kMaxArcPieces] = {};
  Vec3 chord_unit[kMaxArcPieces];  // from x[k] to x[k + 1]
  double chord_length[kMaxArcPieces] = {};
  double sagitta_bound = 0;  // kappa h^2 / 8 >= every piece's sagitta [m]
  Aabb box;                  // around all the balls (or the single sample)
};
void SampleArc(const Arc& arc, ArcSampling* out);

// A lower bound of the distance from the backbone to anything inside `box` [m]: the box to the
// sampling's box first, which settles far boxes without looking at the pieces.
double ArcBoxLowerBound(const ArcSampling& sampling, const Aabb& box);
// Distance between two boxes (0 if they overlap) [m].
inline double AabbDistance(const Aabb& a, const Aabb& b) {
  return (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec3::Zero()).norm();
}

struct ArcPointResult {
  double sigma = 0;       // arc length of the closest backbone point [m]
  double distance = 0;    // backbone point to q [m]
  Vec3 x = Vec3::Zero();  // the closest backbone point [m]
};
// Exact closest backbone point to q: the circle's closest angle in closed form, clamped to the
// arc's range (the distance grows monotonically away from it up to half a turn).
ArcPointResult ClosestArcPoint(const Arc& arc, const Vec3& q);

}  // namespace tendril
