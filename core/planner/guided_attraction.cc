#include "core/planner/guided_attraction.h"

#include <algorithm>

#include "core/planner/planner.h"

namespace tendril {
namespace {

// 1 up to `r`, falling linearly to 0 at 2 r.
double Fade(double d, double r) { return std::clamp(2.0 - d / r, 0.0, 1.0); }

}  // namespace

double FinalApproachWeight(const Vec3& tip, const GuideCarrot& carrot) {
  if (!carrot.at_end) return 0;
  return Fade((tip - carrot.tip).norm(), kFinalApproachRadius) *
         Fade((carrot.goal_tip - carrot.tip).norm(), kFinalApproachGoalTolerance);
}

void GuidedAttraction(const RobotModel& model, const PlannerParams& params, const VecQ& q,
                      const Vec3& tip, const GuideCarrot& carrot, const Jac3& Je, Vec3* v_att,
                      VecQ* q_att, VecQ* tmp) {
  *v_att = -params.k * (tip - carrot.tip);
  PseudoInverseApply(Je, *v_att, params, q_att);
  if (params.guide_gain <= 0 || carrot.q.size() != q.size()) return;
  // The body's pull, with the part that would move the tip removed: z - J_e^+ (J_e z); in the
  // final approach that part is kept (weight s): the goal configuration, which the guide proved
  // clear by its margin, holds the tip at the target against a repulsion that would balance
  // eq. 7's attraction short of it.
  VecQ& z = *tmp;
  z = params.guide_gain * (carrot.q - q);
  for (int i = 0; i < kBaseDof; ++i) {
    if (model.base_locked[i]) z[i] = 0;
  }
  const Vec3 Jz = Je * z;
  *q_att += z;
  const double keep = 1.0 - FinalApproachWeight(tip, carrot);
  if (keep <= 0) return;
  PseudoInverseApply(Je, Jz, params, tmp);
  *q_att -= keep * *tmp;
}

}  // namespace tendril
