// The guide's motion check (docs/CONVENTIONS.md, Global guide: motion check): a straight line in
// q is accepted only if every configuration on it, not just the ones evaluated, is at least
// `margin` from every obstacle. Clearance changes no faster than the body moves, and the body
// moves no farther than PlanningSpace::MotionBound, so between two evaluated configurations a
// and b (clearances c_a, c_b, motion bound D of the piece) the clearance stays above
// (c_a + c_b - D) / 2. Pieces for which that is below the margin are halved until it is not,
// or until a piece's D is below `resolution` (then the motion is refused: too close to tell).
#pragma once

#include "core/base/types.h"
#include "core/guide/clearance.h"
#include "core/guide/planning_space.h"

namespace tendril {

struct MotionCheckResult {
  bool valid = false;
  double last_valid = 0;  // the line is certified clear on [0, last_valid] (fraction of qa->qb)
  int evaluations = 0;    // clearance evaluations spent
};

// Checks the straight line qa -> qb. `clearance_a` (optional, < -1e8 = unknown) is qa's
// clearance if the caller has it. `resolution` is the smallest piece's motion bound [m].
MotionCheckResult CheckMotion(const PlanningSpace& space, const ClearanceField& field,
                              const VecQ& qa, const VecQ& qb, double margin, double resolution,
                              double clearance_a = -1e9);

}  // namespace tendril
