#include "core/planner/limit_projection.h"

#include <cmath>

#include "core/planner/planner.h"

namespace tendril {

bool ProjectLimitField(const RobotModel& model, const PlannerParams& params, const VecQ& q,
                       const Jac3& Je, VecQ* qdot_limit, VecQ* tmp, bool guided) {
  const double f = params.limit_nullspace_below;
  if (!(f > 0)) return false;
  for (int s = 0; s < model.num_segments(); ++s) {
    const double L = model.segments[s].normal_length;
    const double zeta = StrainLimit(model, params, s);
    for (int j = 0; j < 3; ++j) {
      if (std::abs(q[TendonIndex(s, j)] - L) >= f * zeta * L) return false;
    }
  }
  if (guided) {
    qdot_limit->setZero();
    return true;
  }
  const Vec3 Jl = Je * *qdot_limit;
  PseudoInverseApply(Je, Jl, params, tmp);
  *qdot_limit -= *tmp;
  return true;
}

}  // namespace tendril
