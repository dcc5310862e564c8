// Builds the renderer's Scene from the arm's state and its world: the one place that turns
// kinematics (and, once it lands, a planner snapshot) into drawable data.
#pragma once

#include <string>
#include <vector>

#include "core/kinematics.h"
#include "core/robot_model.h"
#include "render/camera.h"
#include "render/scene.h"

namespace tendril::app {

struct ObstacleInput {
  Vec3 center = Vec3::Zero();  // [m, world]
  double radius = 0.01;        // planning sphere [m]
  std::string mesh;            // optional mesh (assets/ relative or absolute), scaled to the sphere
};

// Gains of the paper's potential field (DESIGN.md 3), for PSP arrows and the field slice.
struct FieldParams {
  double k = 5.0;       // attractive gain [1/s]
  double eta = 3e-7;    // repulsive gain
  double rho0 = 0.025;  // influence distance [m]
  int psp_per_segment = 3;
};

// What a planner snapshot provides besides q.
struct SceneInputs {
  std::vector<ObstacleInput> obstacles;
  bool has_target = false;
  Vec3 target = Vec3::Zero();     // [m, world]
  std::vector<Vec3> target_path;  // past (or planned) target positions [m, world]
  FieldParams field;
};

enum class SlicePlane { kNone, kXY, kXZ, kYZ };

struct SceneStyle {
  int samples_per_segment = 24;
  bool tendons = true;
  bool psps = true;
  SlicePlane slice = SlicePlane::kXZ;  // through the target (or the tip without a target)
  double slice_half_size = 0.22;       // [m]
  int slice_resolution = 72;           // grid nodes per side
  int slice_arrows = 13;               // arrows per side
  // PSP arrows start at the body surface; length 0.01 + 0.05 |v| / (|v| + psp_arrow_speed) [m],
  // so that both faint and strong repulsion stay readable.
  double psp_arrow_speed = 0.02;  // [m/s]
  bool base_meshes = true;        // base plate and motor housing from assets/
  bool environment = false;       // the example environment mesh from assets/
};

// Potential U(x) = 0.5 k |x - x_d|^2 + sum_b 0.5 eta (1/rho - 1/rho0)^2 (rho < rho0) and the
// commanded velocity -grad U of a point at x (paper eqs. 7-8).
double FieldPotential(const SceneInputs& in, const Vec3& x);
Vec3 FieldVelocity(const SceneInputs& in, const Vec3& x, bool attractive);

render::Scene BuildScene(const RobotModel& model, const VecQ& q, const SceneInputs& in,
                         const SceneStyle& style);

// A camera that frames the arm (at its full length) and the obstacles.
render::Camera FrameCamera(const RobotModel& model, const VecQ& q, const SceneInputs& in);

}  // namespace tendril::app
