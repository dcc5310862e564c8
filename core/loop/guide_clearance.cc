#include "core/loop/guide_clearance.h"

namespace tendril {

std::unique_ptr<ClearanceField> MakeClearanceField(const RobotModel& model, const World& world) {
  return std::make_unique<SphereClearance>(model, world.spheres());
}

}  // namespace tendril
