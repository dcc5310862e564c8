#include "core/planner/tip_feedback.h"

#include <cmath>

namespace tendril {

const PspDiagnostics* TipPsp(const PspDiagnostics* psps, int count) {
  const PspDiagnostics* tip = nullptr;
  for (int i = 0; i < count; ++i) {
    const PspDiagnostics& d = psps[i];
    if (d.xi != 1.0) continue;
    if (tip == nullptr || d.segment > tip->segment) tip = &d;
  }
  return tip;
}

Vec3 TipFeedback(const PlannerParams& params, const PspDiagnostics* psps, int count) {
  const PspDiagnostics* tip = TipPsp(psps, count);
  const double scale = params.k * params.rho0;
  if (tip == nullptr || !(scale > 0) || !tip->v_rep.allFinite()) return Vec3::Zero();
  Vec3 f = tip->v_rep / scale;
  const double n = f.norm();
  if (n > 1) f /= n;
  return f;
}

}  // namespace tendril
