// The guide's view of the world (docs/CONVENTIONS.md, Global guide): the one place where the
// live World becomes a ClearanceField. Today every obstacle is its planning sphere
// (SphereClearance); a geometry engine can back it here later.
#pragma once

#include <memory>

#include "core/guide/clearance.h"
#include "core/model/robot_model.h"
#include "core/world/world.h"

namespace tendril {

// The obstacles of `world` as of its last Advance. `model` must outlive the result.
std::unique_ptr<ClearanceField> MakeClearanceField(const RobotModel& model, const World& world);

}  // namespace tendril
