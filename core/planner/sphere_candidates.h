// The per-segment broad phase over the sphere obstacles (docs/ARCHITECTURE.md, Distances:
// the sphere broad phase): once per cycle, the spheres that can change anything at a segment's
// fixed PSPs or closest points. Allocation-free (the workspace's SphereCandidates).
#pragma once

#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"

namespace tendril {

// Fills *c (capacity >= num_obstacles) for every segment of `kin` from each sphere's bound by
// the segment's bounding sphere. Distances are from the surface of body radius
// model.segments[s].body_radius if `surface`, else from the backbone. Near: the sphere may be
// within `reach` of a point of the segment. Far: it is not, but it may be the nearest sphere of
// a point with nothing in reach (its min_rho). Any other sphere adds no term, no count and no
// min_rho at the segment, so the loops over near and far give the all-pairs result bit for bit.
// broad_phase false: every sphere is near (the reference all-pairs loops).
void FindSphereCandidates(const RobotModel& model, const KinematicsWorkspace& kin, bool surface,
                          double reach, const Obstacle* obstacles, int num_obstacles,
                          bool broad_phase, SphereCandidates* c);

// Rounding slack of the broad phase's tests [m]: a sphere is far only if its bound clears reach
// by this much, so its rho at any point of the segment is above reach.
inline constexpr double kSphereBoundSlack = 1e-9;

}  // namespace tendril
