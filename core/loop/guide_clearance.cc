#include "core/loop/guide_clearance.h"

#include "core/guide/scene_clearance.h"

namespace tendril {

std::unique_ptr<ClearanceField> MakeClearanceField(const RobotModel& model, const World& world) {
  if (!world.scene()) return std::make_unique<SphereClearance>(model, world.spheres());
  return std::make_unique<SceneClearance>(model, world.spheres(),
                                          SceneOfObstacles(world.obstacles(), world.time()));
}

}  // namespace tendril
