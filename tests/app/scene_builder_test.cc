// The scene's PSPs without a planner snapshot (replays, screenshots) are the planner's own.
#include "app/scene/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>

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
  const WorldObstacle box =
      WorldObstacle::Of(BoxShape{Vec3(0.02, 0.02, 0.02)}, Vec3(0.2, 0.0, 0.1));
  const WorldObstacle cloud = WorldObstacle::Of(
      PointSetShape{0.002,
                    std::make_shared<const std::vector<Vec3>>(std::vector<Vec3>{
                        Vec3(0.1, 0, 0.2), Vec3(0.1, 0.01, 0.2), Vec3(0.1, 0.02, 0.2)}),
                    ""});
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

// Every kind is drawn with its rho0 band (docs/ARCHITECTURE.md, Distances: rho0 from the
// surface), a mesh at its scenario's scale; only a mesh around the arm is drawn cut away.
TEST(SceneBuilder, EveryKindHasItsRho0BandAndAMeshItsScale) {
  Scenario sc = LoadScenario("tube-reach");
  ASSERT_EQ(sc.obstacles.size(), 1u);
  SceneInputs in;
  in.params = sc.planner;
  in.obstacles = sc.obstacles;
  in.obstacles[0].center.z() -= 0.03;  // the tube lowered over the arm's tip
  const WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.02, 0.03, 0.04)}, Vec3(0.2, 0, 0.1));
  const CapsuleShape capsule{Vec3::Zero(), Vec3(0, 0, 0.05), 0.01};
  WorldObstacle rock = sc.obstacles[0];  // the tube again, half size, far from the arm
  rock.center = Vec3(0.3, 0.3, 0);
  std::get<MeshShape>(rock.shape).scale = 0.5;
  const WorldObstacle cloud =
      WorldObstacle::Of(PointSetShape{0.002,
                                      std::make_shared<const std::vector<Vec3>>(std::vector<Vec3>{
                                          Vec3(0.1, 0.2, 0.2), Vec3(0.1, 0.21, 0.2)}),
                                      ""});
  in.obstacles.insert(in.obstacles.end(),
                      {box, WorldObstacle::Of(capsule, Vec3(-0.2, 0, 0.1)), rock, cloud});
  SceneStyle style;
  style.slice = SlicePlane::kNone;
  const render::Scene scene = BuildScene(sc.robot, sc.initial_q, in, style);
  const double rho0 = sc.planner.rho0;
  int meshes = 0;
  for (const render::SceneMesh& m : scene.meshes) {
    if (m.owner < 0) continue;  // the base
    ++meshes;
    EXPECT_EQ(m.influence_radius, rho0) << m.owner;
    EXPECT_EQ(m.cut_away, m.owner == 0) << m.owner;  // the tube at the tip, not the far one
    EXPECT_EQ(m.scale, Vec3::Constant(m.owner == 3 ? 0.5 : 1.0)) << m.owner;
  }
  EXPECT_EQ(meshes, 3);
  ASSERT_EQ(scene.capsules.size(), 1u);
  EXPECT_EQ(scene.capsules[0].influence_radius, rho0);
  EXPECT_LT((scene.capsules[0].b - scene.capsules[0].a - capsule.b).norm(), 1e-12);
  int shells = 0;
  for (const render::SceneObstacle& o : scene.obstacles) {
    if (o.owner == 4) shells += o.shell_union && o.influence_radius == rho0;
  }
  EXPECT_GE(shells, 1);
}

// The field slice has every kind's field: a box's potential at each node is eq. 8's of the
// node's exact distance to the box (closed form), beside the attraction.
TEST(SceneBuilder, TheFieldSliceHasTheFieldOfABox) {
  const Scenario sc = LoadScenario("a1-moving-obstacles");
  SceneInputs in;
  in.params = sc.planner;
  in.has_target = true;
  in.target = Vec3(0, 0, 0.3);
  const WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.02, 0.02, 0.02)}, Vec3(0.03, 0, 0.3));
  in.obstacles.push_back(box);
  SceneStyle style;
  style.psps = false;
  style.slice = SlicePlane::kXZ;  // through the target, and so through the box
  style.slice_half_size = 0.06;
  style.slice_resolution = 25;
  const render::Scene scene = BuildScene(sc.robot, sc.initial_q, in, style);
  const render::FieldSlice& fs = scene.slice;
  ASSERT_EQ(fs.value.size(), 25u * 25u);
  const PlannerParams& p = in.params;
  int near = 0;
  for (int iv = 0; iv < fs.nv; ++iv) {
    for (int iu = 0; iu < fs.nu; ++iu) {
      const Vec3 local(fs.half_u * (2.0 * iu / (fs.nu - 1) - 1),
                       fs.half_v * (2.0 * iv / (fs.nv - 1) - 1), 0);
      const Vec3 x = fs.pose * local;
      const Vec3 out =
          ((x - box.center).cwiseAbs() - 0.5 * std::get<BoxShape>(box.shape).size).cwiseMax(0.0);
      const double d = out.norm();
      if (d < 1e-3) continue;  // inside or on the surface
      double u = 0.5 * p.k * (x - in.target).squaredNorm();
      if (d < p.rho0) {
        u += 0.5 * p.eta * std::pow(1 / std::max(d, p.rho_floor) - 1 / p.rho0, 2);
        ++near;
      }
      EXPECT_NEAR(fs.value[iv * fs.nu + iu], std::log10(u + 1e-6), 1e-5)
          << "node " << iu << ", " << iv;
    }
  }
  EXPECT_GT(near, 20);  // the rho0 band has nodes
  // The arrows beside the box point away from it (the attraction is weak there).
  int away = 0, beside = 0;
  for (const render::SceneArrow& a : fs.arrows) {
    const Vec3 rel = a.origin - box.center;
    if (std::abs(rel.z()) > 0.005 || rel.x() < 0.012 || rel.x() > 0.02) continue;
    ++beside;
    away += a.vector.x() > 0;
  }
  EXPECT_GT(beside, 0);
  EXPECT_EQ(away, beside);
}

// The home view frames every obstacle whole: tube-reach's tube, standing over the tip, to its top.
TEST(SceneBuilder, FrameCameraShowsTheWholeTube) {
  const Scenario sc = LoadScenario("tube-reach");
  SceneInputs in;
  in.params = sc.planner;
  in.obstacles = sc.obstacles;
  const render::Camera cam = FrameCamera(sc.robot, sc.initial_q, in);
  const WorldObstacle& tube = sc.obstacles[0];
  const Aabb& box = std::get<MeshShape>(tube.shape).triangles->box();
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner =
        tube.PoseAt(0) * Vec3(k & 1 ? box.hi.x() : box.lo.x(), k & 2 ? box.hi.y() : box.lo.y(),
                              k & 4 ? box.hi.z() : box.lo.z());
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.Project(corner, 1280, 720, &px)) << k;
    EXPECT_GT(px.y(), 0) << k;
    EXPECT_LT(px.y(), 720) << k;
    EXPECT_GT(px.x(), 0) << k;
    EXPECT_LT(px.x(), 1280) << k;
  }
}

}  // namespace
}  // namespace tendril::app
