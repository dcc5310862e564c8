// Following a guide path from the real-time planner (docs/CONVENTIONS.md, Global guide:
// follower): where on the path the arm is, and a carrot some way ahead of it, as an actuator
// configuration and its tip. A pure function of the path and the state; allocation-free, so it
// can run in the 1 kHz cycle.
#pragma once

#include <vector>

#include "core/base/types.h"

namespace tendril {

struct FollowerOptions {
  double lookahead = 0.02;  // carrot this far ahead along the path, in the path's metric [m]
  // Only waypoint pieces from `progress` to progress + window are searched for the closest
  // point, so that a path that passes near itself is not short-cut [pieces].
  int window = 50;
};

struct Carrot {
  int piece = 0;         // the arm's closest path piece (waypoint piece -> piece + 1)
  double fraction = 0;   // where on that piece, in [0, 1]
  double off_path = 0;   // metric distance from the arm to that closest point [m]
  int carrot_piece = 0;  // the carrot's piece and fraction
  double carrot_fraction = 0;
  VecQ q;                   // the carrot configuration
  Vec3 tip = Vec3::Zero();  // its tip, interpolated along the path's tip curve [m]
  bool at_end = false;      // the carrot is the path's last waypoint
};

// `waypoints` and `tip_curve` as in GuidePath (same size, >= 1), `metric` its weights (the
// distance is sqrt(sum (w_i dq_i)^2)), `progress` the piece of the previous call (0 at first):
// the closest point is never searched before it.
Carrot FollowPath(const std::vector<VecQ>& waypoints, const std::vector<Vec3>& tip_curve,
                  const VecQ& metric, const VecQ& q, int progress,
                  const FollowerOptions& options = {});

// An actuator-space pull toward the carrot: gain * (carrot.q - q) [1/s * q units].
VecQ CarrotAttraction(const Carrot& carrot, const VecQ& q, double gain);

}  // namespace tendril
