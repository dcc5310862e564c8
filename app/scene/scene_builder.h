// Builds the renderer's Scene from the arm's state and its world: the one place that turns
// kinematics, a Simulation or a recorded cycle into drawable data.
#pragma once

#include <string>
#include <vector>

#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"
#include "core/planner/planner_params.h"
#include "core/record/recording.h"
#include "core/world/obstacle.h"
#include "core/world/scenario.h"
#include "render/camera.h"
#include "render/scene.h"

namespace tendril::app {

// A point subjected to potential with its summed repulsive velocity, as the planner saw it.
struct PspInput {
  int segment = 0;
  Vec3 position = Vec3::Zero();  // [m, world]
  Vec3 v_rep = Vec3::Zero();     // [m/s]
};

// What a planner snapshot provides besides q.
struct SceneInputs {
  // Drawn where their `center` is (the scene's instant), meshes scaled to the sphere.
  std::vector<WorldObstacle> obstacles;
  bool has_target = false;
  Vec3 target = Vec3::Zero();     // [m, world]
  std::vector<Vec3> target_path;  // past (or planned) target positions [m, world]
  PlannerParams params;           // gains of the field slice and the PSPs
  // The planner's PSPs; when empty, PlannerPsps computes them from q, params and obstacles.
  std::vector<PspInput> psps;
  // The global guide's path in effect (docs/CONVENTIONS.md, Global guide: in the loop): its tip
  // positions, drawn as a tube, and a few of its waypoints, drawn as translucent ghost arms
  // (thin backbones). Both empty: no path.
  std::vector<Vec3> guide_tip_curve;  // world [m]
  std::vector<VecQ> guide_ghosts;     // actuator states [m, rad]
};

enum class SlicePlane { kNone, kXY, kXZ, kYZ };

struct SceneStyle {
  int samples_per_segment = 24;
  bool tendons = true;
  bool psps = true;
  SlicePlane slice = SlicePlane::kXZ;  // through the target (or the tip without a target)
  double slice_half_size = 0;          // [m]; 0: 0.45 x the arm's nominal length
  int slice_resolution = 72;           // grid nodes per side
  int slice_arrows = 11;               // arrows per side
  // PSP arrows start at the body surface; length 0.01 + 0.05 |v| / (|v| + psp_arrow_speed) [m],
  // so that both faint and strong repulsion stay readable.
  double psp_arrow_speed = 0.02;  // [m/s]
  bool base_meshes = true;        // base plate and motor housing from assets/
  bool environment = false;       // the example environment mesh from assets/
};

render::Scene BuildScene(const RobotModel& model, const VecQ& q, const SceneInputs& in,
                         const SceneStyle& style);

// Ghost arms drawn of a guide path: kGuideGhosts of its waypoints, evenly spaced after the start,
// the last its goal (core/guide/ghost_waypoints.h, as for the GUI's snapshots).
inline constexpr int kGuideGhosts = 4;
void AddGuideGhosts(const std::vector<VecQ>& waypoints, SceneInputs* in);
// The guide's path in effect at `cycle` of a recording (record type 9), as the GUI drew it then.
void AddRecordedGuide(const Recording& rec, size_t cycle, SceneInputs* in);

// The guide's path of `in` as tube paths of `scene`: the tip curve (opaque, a ball at its goal)
// and a ghost arm per guide_ghosts entry. BuildScene calls it.
void AddGuidePath(const RobotModel& model, const SceneInputs& in, int samples_per_segment,
                  render::Scene* scene);

// A camera that frames the arm (at its full length) and the obstacles.
render::Camera FrameCamera(const RobotModel& model, const VecQ& q, const SceneInputs& in);

// The planner's spheres as obstacles (with their ids) drawn with the meshes of `specs`, the
// world's sphere obstacles in the same order. A recording's obstacles: RecordedWorld.
std::vector<WorldObstacle> PlannedSpheres(const std::vector<Obstacle>& spheres,
                                          const std::vector<WorldObstacle>& specs);

// The planner's fixed PSPs at state `q` with their repulsive velocities (eq. 8), as PlanStep
// computes them: what a scene shows when no planner output comes with it (replays, screenshots).
// `obstacles`: the spheres; the other kinds of `others` (each at its own `time`) repel through
// their GeometryScene.
std::vector<PspInput> PlannerPsps(const RobotModel& model, const VecQ& q,
                                  const PlannerParams& params,
                                  const std::vector<Obstacle>& obstacles,
                                  const std::vector<WorldObstacle>& others = {});

// The planner's obstacle list (sphere proxies) of `in`.
std::vector<Obstacle> PlanningObstacles(const SceneInputs& in);

}  // namespace tendril::app

namespace tendril {
class Simulation;
}

namespace tendril::app {

// Inputs of the simulation's current state: world, planner PSPs and parameters; obstacle
// meshes come from the scenario. `target_path` is the recorded target trail.
SceneInputs InputsFromSimulation(const Simulation& sim, const std::vector<Vec3>& target_path);

}  // namespace tendril::app
