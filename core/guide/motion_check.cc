#include "core/guide/motion_check.h"

#include <cmath>

namespace tendril {
namespace {

struct Piece {
  double t0, c0, t1, c1;
};
// Halving stops at `resolution`; 64 levels cover any motion bound down to 2^-64 of it.
constexpr int kMaxDepth = 64;

}  // namespace

MotionCheckResult CheckMotion(const PlanningSpace& space, const ClearanceField& field,
                              const VecQ& qa, const VecQ& qb, double margin, double resolution,
                              double clearance_a) {
  MotionCheckResult r;
  const double total = space.MotionBound(qa, qb);
  double ca = clearance_a;
  if (ca < -1e8) {
    ca = field.Clearance(qa);
    ++r.evaluations;
  }
  if (!(ca >= margin)) return r;
  const double cb = field.Clearance(qb);
  ++r.evaluations;

  // Depth-first, left piece first, so that last_valid is the end of the certified prefix.
  Piece stack[kMaxDepth + 1];
  int top = 0;
  stack[top++] = {0.0, ca, 1.0, cb};
  VecQ q = qa;
  while (top > 0) {
    const Piece p = stack[--top];
    const double length = (p.t1 - p.t0) * total;
    if (0.5 * (p.c0 + p.c1 - length) >= margin) {
      r.last_valid = p.t1;
      continue;
    }
    if (length <= resolution || top + 2 > kMaxDepth) return r;
    const double tm = 0.5 * (p.t0 + p.t1);
    q = qa + tm * (qb - qa);
    const double cm = field.Clearance(q);
    ++r.evaluations;
    if (!(cm >= margin)) return r;
    stack[top++] = {tm, cm, p.t1, p.c1};
    stack[top++] = {p.t0, p.c0, tm, cm};
  }
  r.valid = true;
  r.last_valid = 1.0;
  return r;
}

}  // namespace tendril
