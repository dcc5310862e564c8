// The attraction of the global guide (docs/CONVENTIONS.md, Global guide: in the planner): with
// `guide: global` and a carrot from the guide's path, PlanStep's attractive term of eq. 7 pulls
// the tip toward the carrot's tip instead of the target, and the body toward the carrot's
// configuration in the null space of that tip task; in the final approach (the carrot at the
// path's end, the tip near the target, the path's goal still at the target) the body's pull is
// no longer confined to that null space. Repulsion, slowdown and the limit field are applied to
// it as to eq. 7's. Allocation-free.
#pragma once

#include "core/base/types.h"
#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril {

// What the planner follows this cycle: a point on the guide's path some way ahead of the arm.
struct GuideCarrot {
  Vec3 tip = Vec3::Zero();       // the tip the attraction pulls toward, world frame [m]
  VecQ q;                        // the configuration the body is pulled toward (size model.dof())
  bool at_end = false;           // the carrot is the path's end: the tip goes to the target itself
  Vec3 goal_tip = Vec3::Zero();  // the tip of the path's last configuration (its goal) [m]
};

// The final approach: within kFinalApproachRadius of the target the body's pull toward the goal
// configuration acts in full, fading out linearly up to twice that distance; only while the
// path's goal tip is within kFinalApproachGoalTolerance of the target (the guide's IK tolerance),
// fading out up to twice that (a target moved since the plan is approached as before).
inline constexpr double kFinalApproachRadius = 0.01;          // [m]
inline constexpr double kFinalApproachGoalTolerance = 0.001;  // [m]
// The weight in [0, 1] of the pull's tip component: 0 unless carrot.at_end.
double FinalApproachWeight(const Vec3& tip, const GuideCarrot& carrot);

// Replaces *v_att and *q_att (eq. 7's tip velocity and J_e^+ v_att) by the guide's:
// v_att = -k (x_e - carrot.tip), z = guide_gain (carrot.q - q) (the locked base entries zero),
// q_att = J_e^+ v_att + z - (1 - s) J_e^+ J_e z with s = FinalApproachWeight.
// `Je` has its locked columns zeroed; *tmp is scratch.
void GuidedAttraction(const RobotModel& model, const PlannerParams& params, const VecQ& q,
                      const Vec3& tip, const GuideCarrot& carrot, const Jac3& Je, Vec3* v_att,
                      VecQ* q_att, VecQ* tmp);

}  // namespace tendril
