// Homing from the tracker (docs/USER_GUIDE.md, Homing and the backbone observer): the tendon
// lengths whose constant-curvature tip matches a tracked tip pose (position and the coil's axis,
// the backbone tangent at the tip; docs/CONVENTIONS.md, Kinematics).
//
// One segment: the axis fixes the bending angle theta and direction phi, the position then fixes
// the arc length in closed form; a few Gauss-Newton steps on the weighted residual refine it.
// N segments: a damped Gauss-Newton (Levenberg-Marquardt) fit of all 3N tendon lengths with the
// encoders' belief (the last home plus the encoder increments) as a Gaussian prior, started from
// the prior and from the straight arm. The result is refused, with the reason, when the fitted
// tip is further than `estimation.homing_tolerance` from the tracked tip, the axes differ by more
// than `homing_axis_tolerance`, or a fitted tendon lies outside (1 +- zeta) L.
//
// Not for the 1 kHz loop: it allocates its message.
#pragma once

#include <string>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril {

// A tracked tip pose in the world frame.
struct TipPose {
  Vec3 position = Vec3::Zero();  // [m]
  Vec3 axis = Vec3::UnitZ();     // unit tangent of the backbone at the tip
};

struct HomingResult {
  bool ok = false;
  std::string reason;            // why homing was refused (empty when ok)
  VecQ q;                        // fitted actuator vector (base pose from the prior)
  double position_residual = 0;  // |fitted model tip - tracked tip| [m]
  double axis_residual = 0;      // angle between fitted model axis and tracked axis [rad]
  double prior_tip_error = 0;    // |tip of the prior - tracked tip| [m]
  double max_tendon_change = 0;  // largest |fitted - prior| tendon length [m]
  int iterations = 0;            // Gauss-Newton iterations of the chosen fit
};

// Closed form for a one-segment arm (no refinement, no refusal): kappa, phi and s from the pose in
// the base frame of `base_q`, returned as tendon lengths of q (base entries from base_q).
// *position_residual gets |p - p_model(theta, phi, s)| [m].
VecQ SingleSegmentFromPose(const RobotModel& model, const VecQ& base_q, const TipPose& tracked,
                           double* position_residual = nullptr);

// Homes any arm: `prior_q` is the encoders' belief (base pose and tendon lengths).
HomingResult HomeFromTracker(const RobotModel& model, const VecQ& prior_q, const TipPose& tracked);

}  // namespace tendril
