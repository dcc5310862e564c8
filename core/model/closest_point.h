// The point of a segment's constant-curvature arc closest to a point in space
// (psp_mode: closest): bracketing on a few samples, then a safeguarded Newton iteration on the
// derivative of the squared distance. Allocation-free; exact for straight segments too.
#pragma once

#include "core/model/kinematics.h"

namespace tendril {

struct ArcClosestPoint {
  double xi = 0;                 // fraction along the segment, in [0, 1]
  double distance = 0;           // backbone point to the query point [m]
  Vec3 position = Vec3::Zero();  // world frame [m]
};

// Closest point of segment `segment` (as in `ws`) to `point` (world frame).
ArcClosestPoint ClosestPointOnSegment(const KinematicsWorkspace& ws, int segment,
                                      const Vec3& point);

// A lower bound of the distance from `point` to segment `segment`'s arc, from the segment's
// bounding sphere (centre: chord midpoint, radius: half the arc length). No trigonometry [m].
inline double SegmentDistanceBound(const KinematicsWorkspace& ws, int segment, const Vec3& point) {
  const Vec3 mid = 0.5 * (ws.frame_o[segment] + ws.frame_o[segment + 1]);
  return (point - mid).norm() - 0.5 * ws.shape[segment].s;
}

}  // namespace tendril
