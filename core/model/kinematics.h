// Constant-curvature kinematics of the arm (docs/CONVENTIONS.md, Kinematics): tendon lengths -> arc
// parameters -> frames along the backbone -> positions and analytic Jacobians of any backbone
// point.
//
// Every quantity is computed through the bending vector u = kappa (cos phi, sin phi), so FK and
// the Jacobian are smooth and finite through the straight configuration (kappa = 0).
#pragma once

#include <array>
#include <vector>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril {

// Arc parameters of one segment.
struct SegmentShape {
  double s = 0;   // arc length [m]
  double ux = 0;  // bending vector kappa*cos(phi), in the segment base frame [1/m]
  double uy = 0;  // bending vector kappa*sin(phi) [1/m]
  double kappa() const;
  double phi() const;  // bending direction [rad]; 0 for a straight segment
};

// (kappa, phi, s) from the three tendon lengths l (docs/CONVENTIONS.md, Kinematics). Also returns,
// if asked, the derivative d(ux, uy, s)/d(l1, l2, l3) (rows ux, uy, s).
SegmentShape ShapeFromTendons(const SegmentSpec& spec, const Vec3& l, Mat3* d_shape = nullptr);
// Inverse map: the tendon lengths that produce `shape`.
Vec3 TendonsFromShape(const SegmentSpec& spec, const SegmentShape& shape);
// Tendon lengths for curvature kappa, direction phi, arc length s.
Vec3 TendonsFromArc(const SegmentSpec& spec, double kappa, double phi, double s);

// Transform of an arc of length sigma with bending vector (ux, uy): position p and rotation R of
// the arc's end in its base frame; R = Rz(phi) Ry(kappa sigma) Rz(-phi).
void ArcTransform(double ux, double uy, double sigma, Vec3* p, Mat3* R);
// Position p and unit tangent t of that arc's end in its base frame (cheaper than the rotation).
void ArcPointTangent(double ux, double uy, double sigma, Vec3* p, Vec3* t);

// Per-caller scratch: the kinematic chain of one q, shared by all points of a planning cycle.
// Filled by UpdateKinematics, read by the point queries. No heap memory.
struct KinematicsWorkspace {
  int num_segments = 0;
  std::array<SegmentShape, kMaxSegments> shape;
  // Frame k (k = 0..N): world pose of the base of segment k; frame N is the tip frame.
  std::array<Mat3, kMaxSegments + 1> frame_R;
  std::array<Vec3, kMaxSegments + 1> frame_o;
  // d(ux, uy, s)/d(l1, l2, l3) per segment.
  std::array<Mat3, kMaxSegments> d_shape;
  // Tendon column terms in world coordinates: the column of tendon j of segment i for any point
  // beyond segment i is A[i][j] + B[i][j] x (x - frame_o[i+1]).
  std::array<std::array<Vec3, 3>, kMaxSegments> A;
  std::array<std::array<Vec3, 3>, kMaxSegments> B;
  // World rotation axes of roll, pitch and yaw rates (columns of the base angular Jacobian).
  std::array<Vec3, 3> base_axes;
};

// One pass down the chain for actuator vector q (size model.dof()).
void UpdateKinematics(const RobotModel& model, const VecQ& q, KinematicsWorkspace* ws);

// World position of the backbone point at fraction xi in [0,1] of segment `segment` [m].
Vec3 PointPosition(const KinematicsWorkspace& ws, int segment, double xi);
// World pose of that point (z along the backbone tangent).
Iso3 PointFrame(const KinematicsWorkspace& ws, int segment, double xi);
// Position and positional Jacobian d x / d q (3 x dof) of that point; no allocation.
void PointJacobian(const RobotModel& model, const KinematicsWorkspace& ws, int segment, double xi,
                   Vec3* position, Jac3* jacobian);

// Backbone sampled at `per_segment` intervals per segment (per_segment*N + 1 points, base first).
void SampleBackbone(const KinematicsWorkspace& ws, int per_segment, std::vector<Vec3>* points);

// Convenience for tools and tests (allocates): tip position of q.
Vec3 TipPosition(const RobotModel& model, const VecQ& q);

// Rotation R_B = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 BaseRotation(double roll, double pitch, double yaw);

}  // namespace tendril
