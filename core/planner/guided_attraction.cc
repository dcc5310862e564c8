#include "core/planner/guided_attraction.h"

#include "core/planner/planner.h"

namespace tendril {

void GuidedAttraction(const RobotModel& model, const PlannerParams& params, const VecQ& q,
                      const Vec3& tip, const GuideCarrot& carrot, const Jac3& Je, Vec3* v_att,
                      VecQ* q_att, VecQ* tmp) {
  *v_att = -params.k * (tip - carrot.tip);
  PseudoInverseApply(Je, *v_att, params, q_att);
  if (params.guide_gain <= 0 || carrot.q.size() != q.size()) return;
  // The body's pull, with the part that would move the tip removed: z - J_e^+ (J_e z).
  VecQ& z = *tmp;
  z = params.guide_gain * (carrot.q - q);
  for (int i = 0; i < kBaseDof; ++i) {
    if (model.base_locked[i]) z[i] = 0;
  }
  const Vec3 Jz = Je * z;
  *q_att += z;
  PseudoInverseApply(Je, Jz, params, tmp);
  *q_att -= *tmp;
}

}  // namespace tendril
