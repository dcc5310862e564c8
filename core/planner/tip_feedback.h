// The field's push on the tip as a force-like vector for a haptic master (docs/INTERFACE.md,
// Feedback): what the network interface publishes and what teleoperation renders, so that both
// feel the same obstacle the same way.
#pragma once

#include "core/base/types.h"
#include "core/planner/planner.h"
#include "core/planner/planner_params.h"

namespace tendril {

// The feedback vector, world frame, dimensionless, |f| <= 1:
//   f = v_rep(tip) / (k * rho0), scaled down to unit length when longer,
// where v_rep(tip) is the summed repulsive workspace velocity of the tip's fixed PSP (the last
// segment's at xi = 1, eq. 8) and k * rho0 the attraction's speed at one influence distance of
// tip error (eq. 7). Zero when no obstacle is within rho0 of the tip, or when `psps` holds no
// tip PSP. A master multiplies it by its own force range [N]. Allocates nothing.
Vec3 TipFeedback(const PlannerParams& params, const PspDiagnostics* psps, int count);

// The tip's fixed PSP among `psps` (the largest segment at xi = 1), or nullptr.
const PspDiagnostics* TipPsp(const PspDiagnostics* psps, int count);

}  // namespace tendril
