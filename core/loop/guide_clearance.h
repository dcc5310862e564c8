// The guide's view of the world (docs/CONVENTIONS.md, Global guide): the one place where the
// live World becomes a ClearanceField: its spheres, and every other kind through a GeometryScene
// of its own (SceneClearance; exact, docs/ARCHITECTURE.md, Distances).
#pragma once

#include <memory>

#include "core/guide/clearance.h"
#include "core/model/robot_model.h"
#include "core/world/world.h"

namespace tendril {

// The obstacles of `world` as of its last Advance (allocates: outside the 1 kHz cycle). `model`
// must outlive the result. Nearest-obstacle indices are SceneClearance's (spheres first).
std::unique_ptr<ClearanceField> MakeClearanceField(const RobotModel& model, const World& world);

}  // namespace tendril
