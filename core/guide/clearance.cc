#include "core/guide/clearance.h"

#include <utility>

#include "core/model/closest_point.h"

namespace tendril {

SphereClearance::SphereClearance(const RobotModel& model, std::vector<Obstacle> obstacles)
    : model_(model), obstacles_(std::move(obstacles)) {}

double SphereClearance::Clearance(const VecQ& q, int* nearest) const {
  KinematicsWorkspace kin;
  UpdateKinematics(model_, q, &kin);
  return Clearance(kin, nearest);
}

double SphereClearance::Clearance(const KinematicsWorkspace& kin, int* nearest) const {
  double best = kNoObstacleClearance;
  int best_index = -1;
  for (int s = 0; s < model_.num_segments(); ++s) {
    const double body = model_.segments[s].body_radius;
    for (int b = 0; b < num_obstacles(); ++b) {
      const Obstacle& ob = obstacles_[b];
      const double offset = ob.radius + body;
      if (SegmentDistanceBound(kin, s, ob.center) - offset >= best) continue;
      const double d = ClosestPointOnSegment(kin, s, ob.center).distance - offset;
      if (d < best) {
        best = d;
        best_index = b;
      }
    }
  }
  if (nearest) *nearest = best_index;
  return best;
}

double SphereClearance::PointClearance(const Vec3& p, int* nearest) const {
  double best = kNoObstacleClearance;
  int best_index = -1;
  for (int b = 0; b < num_obstacles(); ++b) {
    const double d = (p - obstacles_[b].center).norm() - obstacles_[b].radius;
    if (d < best) {
      best = d;
      best_index = b;
    }
  }
  if (nearest) *nearest = best_index;
  return best;
}

}  // namespace tendril
