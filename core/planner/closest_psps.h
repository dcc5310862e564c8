// The closest-point PSPs (psp_mode: closest; docs/CONVENTIONS.md, Planner): for every segment,
// its closest backbone point to each obstacle within reach repels from the obstacle and feeds
// the slowdown. One search over the obstacle table's two planning forms: the spheres near the
// segment (the broad phase, then the closed-form closest point) and then every other kind
// through the GeometryScene; one skip rule (points that coincide with a fixed PSP) and one
// action for both. Called from PlanStep; allocation-free.
#pragma once

#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"

namespace tendril {

// What the closest-point PSPs accumulate into (PlanStep's per-cycle sums).
struct ClosestSums {
  const VecQ* q_att = nullptr;  // J_e^+ v_att
  VecQ* q_rep = nullptr;        // sum_a J_a^+ v_a
  VecQ* tmp = nullptr;
  Jac3* J = nullptr;
  double* slowdown = nullptr;  // smallest slowdown factor
};

// Where the PSPs look: `per_segment` fixed PSPs per segment (points coinciding with them are
// skipped); `surface`: distances from the body's surface, else from the backbone; obstacles
// within `reach` act.
struct ClosestReach {
  int per_segment = 1;
  bool surface = true;
  double reach = 0;
};

// The closest-point PSPs of every segment: the spheres of `spheres` (this cycle's broad phase
// over in.obstacles) for all segments, then the scene's obstacles (in.scene, if any) for all
// segments, in that order (so the sums are those of the paper's sphere loop, bit for bit).
void AddClosestPsps(const RobotModel& model, const PlannerParams& params, const PlannerInput& in,
                    const KinematicsWorkspace& kin, const SphereCandidates& spheres,
                    const ClosestReach& where, const ClosestSums& sums, PlannerOutput* out);

}  // namespace tendril
