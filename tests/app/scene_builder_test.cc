// The scene's PSPs without a planner snapshot (replays, screenshots) are the planner's own.
#include "app/scene/scene_builder.h"

#include <gtest/gtest.h>

#include "app/gui/gui_scene.h"
#include "core/model/kinematics.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"

namespace tendril::app {
namespace {

// A1's arm with an obstacle 5 mm from the surface of segment 2's middle PSP (xi 2/3).
struct ArmNearObstacle {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  std::vector<Obstacle> obstacles;
  SceneInputs in;
  ArmNearObstacle() {
    KinematicsWorkspace kin;
    UpdateKinematics(sc.robot, sc.initial_q, &kin);
    const Vec3 p = PointPosition(kin, 1, 2.0 / 3.0);
    const double r = 0.01, body = sc.robot.segments[1].body_radius;
    obstacles.push_back({p + Vec3(r + body + 0.005, 0, 0), r});
    in.obstacles.push_back(WorldObstacle::Sphere(obstacles[0].center, r));
    in.params = sc.planner;
  }
};

// The planner's diagnostics of its fixed PSPs at the arm's initial state.
PlannerOutput PlannerAt(const ArmNearObstacle& s, const PlannerParams& params) {
  PlannerWorkspace ws(s.sc.robot, 1);
  PlannerInput pin;
  pin.q = &s.sc.initial_q;
  pin.obstacles = s.obstacles.data();
  pin.num_obstacles = 1;
  PlanStep(s.sc.robot, params, pin, &ws, nullptr);
  return ws.out;
}

TEST(SceneBuilder, PspArrowsAreThePlannersInEitherDistanceMode) {
  for (DistanceFrom mode : {DistanceFrom::kBackbone, DistanceFrom::kSurface}) {
    ArmNearObstacle s;
    s.in.params.distance_from = mode;
    SceneStyle style;
    style.slice = SlicePlane::kNone;
    const render::Scene scene = BuildScene(s.sc.robot, s.sc.initial_q, s.in, style);
    const PlannerOutput out = PlannerAt(s, s.in.params);
    ASSERT_EQ(static_cast<int>(scene.psps.size()), out.num_psps);
    int arrows = 0;
    for (int a = 0; a < out.num_psps; ++a) {
      EXPECT_LT((scene.psps[a].position - out.psps[a].position).norm(), 1e-12);
      const Vec3 v = out.psps[a].v_rep;
      const Vec3 arrow = scene.psps[a].repulsion.vector;
      if (v.norm() < 1e-9) {
        EXPECT_EQ(arrow.norm(), 0.0) << "PSP " << a;
        continue;
      }
      ++arrows;
      EXPECT_GT(arrow.normalized().dot(v.normalized()), 1 - 1e-9) << "PSP " << a;
      // The arrow's length encodes the speed (SceneStyle::psp_arrow_speed).
      const double speed = v.norm();
      EXPECT_NEAR(arrow.norm(), 0.01 + 0.05 * speed / (speed + style.psp_arrow_speed), 1e-12);
    }
    EXPECT_GE(arrows, 1) << "no PSP within rho0 of the obstacle";
  }
  // The two modes differ (surface distances are smaller, so the repulsion is stronger), so the
  // comparison above tells them apart.
  ArmNearObstacle s;
  PlannerParams surface = s.in.params;
  surface.distance_from = DistanceFrom::kSurface;
  const double backbone_v = PlannerAt(s, s.in.params).psps[4].v_rep.norm();
  const double surface_v = PlannerAt(s, surface).psps[4].v_rep.norm();
  EXPECT_GT(surface_v, 1.5 * backbone_v);
}

// A mixed world drawn in the GUI: each drawn part knows its world obstacle, and the selection
// and hover colour exactly that obstacle's parts (a point set's points, a box) and no other.
TEST(SceneBuilder, GuiHighlightsTheWorldObstacleOfEveryKind) {
  Snapshot s;
  s.scenario = std::make_shared<const Scenario>(LoadScenario("a1-moving-obstacles"));
  s.q = s.scenario->initial_q;
  s.params = s.scenario->planner;
  WorldEdit world;
  WorldObstacle box;
  box.kind = ObstacleKind::kBox;
  box.center = Vec3(0.2, 0.0, 0.1);
  box.size = Vec3(0.02, 0.02, 0.02);
  WorldObstacle cloud;
  cloud.kind = ObstacleKind::kPointSet;
  cloud.radius = 0.002;
  cloud.points = std::make_shared<const std::vector<Vec3>>(
      std::vector<Vec3>{Vec3(0.1, 0, 0.2), Vec3(0.1, 0.01, 0.2), Vec3(0.1, 0.02, 0.2)});
  world.obstacles = {box, WorldObstacle::Sphere(Vec3(0.1, 0.1, 0.3), 0.01), cloud,
                     WorldObstacle::Sphere(Vec3(-0.1, 0.1, 0.3), 0.01)};
  VisToggles vis;
  Interaction ix;
  const render::Scene plain = BuildGuiScene(s, world, vis, ix);
  int parts[4] = {0, 0, 0, 0};
  for (const render::SceneObstacle& o : plain.obstacles) {
    ASSERT_GE(o.owner, 0);
    ++parts[o.owner];
  }
  for (const render::SceneMesh& m : plain.meshes) {
    if (m.owner >= 0) ++parts[m.owner];
  }
  EXPECT_EQ(parts[0], 1);  // the box
  EXPECT_EQ(parts[1], 1);
  EXPECT_EQ(parts[2], 3);  // every point
  EXPECT_EQ(parts[3], 1);
  for (int sel : {1, 2, 3, 0}) {
    ix.Select({PickKind::kObstacle, sel});
    const render::Scene lit = BuildGuiScene(s, world, vis, ix);
    ASSERT_EQ(lit.obstacles.size(), plain.obstacles.size());
    ASSERT_EQ(lit.meshes.size(), plain.meshes.size());
    for (size_t i = 0; i < lit.obstacles.size(); ++i) {
      EXPECT_EQ(lit.obstacles[i].color != plain.obstacles[i].color, lit.obstacles[i].owner == sel)
          << "selected " << sel << ", part " << i;
    }
    for (size_t i = 0; i < lit.meshes.size(); ++i) {
      EXPECT_EQ(lit.meshes[i].color != plain.meshes[i].color, lit.meshes[i].owner == sel)
          << "selected " << sel << ", mesh " << i;
    }
  }
}

}  // namespace
}  // namespace tendril::app
