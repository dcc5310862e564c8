// The clearance of the arm's body against obstacles of every kind (docs/CONVENTIONS.md, Global
// guide: clearance): the spheres as SphereClearance does, every other kind through a
// GeometryScene of its own (exact distances, docs/ARCHITECTURE.md, Distances). Nearest
// obstacle indices: the spheres first (0..S-1), then S + the scene's id, or with `names` the
// entry of that position (the world's index of each, so that a message names the obstacle as
// the GUI and the scenario file do).
#pragma once

#include <memory>
#include <vector>

#include "core/geometry/geometry_scene.h"
#include "core/guide/clearance.h"

namespace tendril {

class SceneClearance : public ClearanceField {
 public:
  // `scene` committed and not changed afterwards (may be null: spheres only). `names`: empty,
  // or one index per obstacle in the order above (throws std::invalid_argument otherwise).
  SceneClearance(const RobotModel& model, std::vector<Obstacle> spheres,
                 std::unique_ptr<const GeometryScene> scene, std::vector<int> names = {});
  double Clearance(const VecQ& q, int* nearest = nullptr) const override;
  double PointClearance(const Vec3& p, int* nearest = nullptr) const override;
  int num_obstacles() const override;

 private:
  const RobotModel& model_;
  SphereClearance spheres_;
  std::unique_ptr<const GeometryScene> scene_;
  std::vector<int> names_;
  int Name(int index) const;
};

}  // namespace tendril
