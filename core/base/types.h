// Shared fixed-capacity Eigen types. Sizes depend on the robot (3N+6 actuators), but the
// capacity is fixed so that nothing in the planning loop touches the heap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tendril {

inline constexpr int kMaxSegments = 12;
inline constexpr int kBaseDof = 6;
inline constexpr int kMaxDof = 3 * kMaxSegments + kBaseDof;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Iso3 = Eigen::Isometry3d;

// Actuator vector q = [x, y, z, roll, pitch, yaw, l11, l12, l13, ..., lN3] (docs/CONVENTIONS.md,
// Kinematics).
using VecQ = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;
// Positional Jacobian d x / d q, 3 x (3N+6).
using Jac3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxDof>;

// Index of tendon j (0-based) of segment i (0-based) in q.
inline constexpr int TendonIndex(int segment, int tendon) {
  return kBaseDof + 3 * segment + tendon;
}

}  // namespace tendril
