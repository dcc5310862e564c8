// Clearance of the arm's body: the signed smallest distance from the body surface to any
// obstacle's surface for a configuration q (docs/CONVENTIONS.md, Global guide). The guide sees
// obstacles only through this interface, so a geometry engine can back it later.
#pragma once

#include <vector>

#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"

namespace tendril {

class ClearanceField {
 public:
  virtual ~ClearanceField() = default;
  // Smallest body-surface-to-obstacle-surface distance of configuration q [m] (< 0: contact;
  // a large positive number without obstacles). *nearest (if given): that obstacle's index, or
  // -1. Must be exact (not an over-estimate): the guide's motion check relies on it. Thread-safe.
  virtual double Clearance(const VecQ& q, int* nearest = nullptr) const = 0;
  // Signed distance from the point p to the nearest obstacle's surface [m]; *nearest as above.
  virtual double PointClearance(const Vec3& p, int* nearest = nullptr) const = 0;
  virtual int num_obstacles() const = 0;
};

// No obstacle is nearer than this [m]: the clearance of an empty world.
inline constexpr double kNoObstacleClearance = 1e9;

// Today's obstacles: spheres. The body is every segment's arc swept by its body radius; the
// distance of an arc to a sphere is its closest point's (core/model/closest_point), after a
// bounding-sphere test that skips segments that cannot beat the best distance so far.
class SphereClearance : public ClearanceField {
 public:
  SphereClearance(const RobotModel& model, std::vector<Obstacle> obstacles);
  double Clearance(const VecQ& q, int* nearest = nullptr) const override;
  double PointClearance(const Vec3& p, int* nearest = nullptr) const override;
  int num_obstacles() const override { return static_cast<int>(obstacles_.size()); }
  // The same for kinematics already computed for q.
  double Clearance(const KinematicsWorkspace& kin, int* nearest = nullptr) const;

 private:
  const RobotModel& model_;
  std::vector<Obstacle> obstacles_;
};

}  // namespace tendril
