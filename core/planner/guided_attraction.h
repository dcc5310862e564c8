// The attraction of the global guide (docs/CONVENTIONS.md, Global guide: follower): with
// `guide: global` and a carrot from the guide's path, PlanStep's attractive term of eq. 7 pulls
// the tip toward the carrot's tip instead of the target, and the body toward the carrot's
// configuration in the null space of that tip task. Repulsion, slowdown and the limit field are
// applied to it as to eq. 7's. Allocation-free.
#pragma once

#include "core/base/types.h"
#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril {

// What the planner follows this cycle: a point on the guide's path some way ahead of the arm.
struct GuideCarrot {
  Vec3 tip = Vec3::Zero();  // the tip the attraction pulls toward, world frame [m]
  VecQ q;                   // the configuration the body is pulled toward (size model.dof())
  bool at_end = false;      // the carrot is the path's end: the tip goes to the target itself
};

// Replaces *v_att and *q_att (eq. 7's tip velocity and J_e^+ v_att) by the guide's:
// v_att = -k (x_e - carrot.tip), q_att = J_e^+ v_att + (I - J_e^+ J_e) guide_gain (carrot.q - q),
// the locked base entries zero. `Je` has its locked columns zeroed; *tmp is scratch.
void GuidedAttraction(const RobotModel& model, const PlannerParams& params, const VecQ& q,
                      const Vec3& tip, const GuideCarrot& carrot, const Jac3& Je, Vec3* v_att,
                      VecQ* q_att, VecQ* tmp);

}  // namespace tendril
