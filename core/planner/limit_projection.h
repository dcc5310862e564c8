// The equilibrium of eq. 15 (docs/CONVENTIONS.md, Planner: limit field in the null space): with
// `limit_nullspace_below` f > 0, the mechanical-limit field is projected into the null space of
// the tip task, (I - J_e^+ J_e) qdot_lim, while every tendon's strain |l - L| / (zeta L) is below
// f, so that it no longer holds the tip off the target; at or beyond f it acts whole, as in the
// paper. Allocation-free.
#pragma once

#include "core/base/types.h"
#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril {

// Projects *qdot_limit in place when the option is on and q is inside the fraction; returns
// whether it did. `Je` has its locked columns zeroed; *tmp is scratch. `guided`: a cycle that
// follows the global guide's carrot, whose path keeps every tendon within 0.95 f of its limit
// and whose body pull holds the tendons to it: below f the field is left out (its null-space
// part would pull the body off the path, a free base most), at or beyond f it acts whole
// (docs/CONVENTIONS.md, Planner: limit field in the null space).
bool ProjectLimitField(const RobotModel& model, const PlannerParams& params, const VecQ& q,
                       const Jac3& Je, VecQ* qdot_limit, VecQ* tmp, bool guided = false);

}  // namespace tendril
