// Tendon routing (docs/CALIBRATION.md, The model): what a motor moves is a tendon's whole length
// change from the base to its anchor, which runs through every proximal segment; the planner's
// q holds per-segment lengths of ideal tendons (docs/CONVENTIONS.md, Kinematics). These maps go
// between the two. A `routes` argument that is empty means the default routing. No allocation,
// except DefaultRouting.
#pragma once

#include <vector>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril {

// Tendon j of segment i at its own-segment angle 2 pi j / 3 + tendon_offset_i in every segment it
// passes, at that segment's tendon_radius; no zero offset, no slack.
TendonRoute DefaultRoute(const RobotModel& model, int tendon);
std::vector<TendonRoute> DefaultRouting(const RobotModel& model);
// The model's routing, or the default when the file gives none.
std::vector<TendonRoute> RoutingOrDefault(const RobotModel& model);

// Symmetric dead band: 0 within +-half_width, else e moved toward 0 by half_width.
double DeadBand(double e, double half_width);

// Actuator pulls [m] (3N entries, tendon order; positive shortens the tendon) that give the
// per-segment lengths of `q` through tight tendons routed by `routes` (zero offsets included).
// Base entries of q are ignored.
void PullsFromLengths(const RobotModel& model, const std::vector<TendonRoute>& routes,
                      const VecQ& q, VecQ* pulls);
// Inverse: the planner's q (base entries from `base_q`) for actuator pulls `pulls`; each pull
// passes through its tendon's slack dead band first when `with_slack`. Returns false (and leaves
// q unchanged) when a segment's three tendons do not span its shape (degenerate angles).
bool LengthsFromPulls(const RobotModel& model, const std::vector<TendonRoute>& routes,
                      const VecQ& pulls, bool with_slack, const VecQ& base_q, VecQ* q);

}  // namespace tendril
