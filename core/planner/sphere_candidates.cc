#include "core/planner/sphere_candidates.h"

#include <algorithm>
#include <limits>

#include "core/model/closest_point.h"

namespace tendril {

void FindSphereCandidates(const RobotModel& model, const KinematicsWorkspace& kin, bool surface,
                          double reach, const Obstacle* obstacles, int num_obstacles,
                          bool broad_phase, SphereCandidates* c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  c->broad_phase = broad_phase;
  for (int s = 0; s < kin.num_segments; ++s) {
    const size_t row = static_cast<size_t>(s) * c->capacity;
    int* near = c->near.data() + row;
    double* bound = c->near_bound.data() + row;
    int* far = c->far.data() + row;
    double* point_distance = c->near_point_distance.data() + row;
    // bound[b] <= |p - centre| - radius <= bound[b] + arc length for every point p of the arc
    // (each is within half the arc length of the bounding sphere's centre), so every point has
    // a sphere at most `nearest` + arc length away (less its radius).
    double nearest = kInf;
    for (int b = 0; b < num_obstacles; ++b) {
      bound[b] = SegmentDistanceBound(kin, s, obstacles[b].center) - obstacles[b].radius;
      nearest = std::min(nearest, bound[b]);
    }
    // The bounds, the PSP positions and the closest points are each within about 1e-15 m of
    // exact (an arm within kilometres of the origin): far by more than the slack is far.
    const double body = surface ? model.segments[s].body_radius : 0.0;
    const double near_below = broad_phase ? reach + body + kSphereBoundSlack : kInf;
    const double far_below = nearest + kin.shape[s].s + kSphereBoundSlack;
    // Compacted in place (n <= b). A NaN bound is near, as the all-pairs loop would see it.
    int n = 0, f = 0;
    for (int b = 0; b < num_obstacles; ++b) {
      const double lb = bound[b];
      if (!(lb > near_below)) {
        near[n] = b;
        bound[n] = lb;
        point_distance[n] = (kin.frame_o[s] - obstacles[b].center).norm();
        ++n;
      } else if (lb <= far_below) {
        far[f++] = b;
      }
    }
    c->near_count[s] = n;
    c->far_count[s] = f;
    c->psps_measured[s] = 0;
  }
}

}  // namespace tendril
