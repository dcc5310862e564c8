// The interaction state machine on a scripted mouse: hover, click-select, view-plane drag with
// a drop record, axis handles, the depth modifier, nudges, and stale selections.
#include "app/gui/interaction.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/loop/run_metrics.h"
#include "core/world/scenario.h"
#include "tests/temp_dir.h"

namespace tendril::app {
namespace {

ViewProjection View() {
  ViewProjection vp;
  vp.view = LookAt(Vec3(0.0, -0.8, 0.3), Vec3(0, 0, 0.3), Vec3::UnitZ());  // looking along +y
  vp.width = 1280;
  vp.height = 800;
  vp.projection = Perspective(0.7854, 1280.0 / 800.0, 0.01, 20.0);
  return vp;
}

WorldEdit World() {
  WorldEdit w;
  w.target_now = Vec3(0.0, 0.0, 0.3);
  w.target.mode = TargetMode::kStatic;
  w.target.position = w.target_now;
  w.obstacles.push_back(WorldObstacle::Sphere(Vec3(0.1, 0.0, 0.3), 0.02));
  return w;
}

MouseInput At(const Vec2& p, bool pressed = false, bool down = false, bool released = false) {
  MouseInput in;
  in.position = p;
  in.left_pressed = pressed;
  in.left_down = down || pressed;
  in.left_released = released;
  return in;
}

TEST(InteractionTest, HoverClickDragDrop) {
  const ViewProjection vp = View();
  WorldEdit world = World();
  Interaction ix;
  bool consumed = false;
  const Vec2 o_px = *ProjectToPixel(vp, world.obstacles[0].center);
  EXPECT_FALSE(ix.Update(vp, At(o_px), &world, &consumed));
  EXPECT_EQ(ix.hover(), (PickId{PickKind::kObstacle, 0}));
  EXPECT_FALSE(consumed);

  ix.Update(vp, At(o_px, true), &world, &consumed);
  EXPECT_TRUE(consumed);
  EXPECT_TRUE(ix.dragging());
  EXPECT_EQ(ix.selected(), (PickId{PickKind::kObstacle, 0}));
  const Vec2 to = o_px + Vec2(-60, -40);
  EXPECT_TRUE(ix.Update(vp, At(to, false, true), &world, &consumed));
  ix.Update(vp, At(to, false, false, true), &world, &consumed);
  EXPECT_FALSE(ix.dragging());
  // Under the cursor, at the same depth (y) as before.
  EXPECT_NEAR((*ProjectToPixel(vp, world.obstacles[0].center) - to).norm(), 0, 1e-6);
  EXPECT_NEAR(world.obstacles[0].center.y(), 0.0, 1e-12);
  const std::vector<DropEvent> drops = ix.TakeDrops();
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].what, (PickId{PickKind::kObstacle, 0}));
  EXPECT_EQ(drops[0].drop_pixel, to);
  EXPECT_TRUE(ix.TakeDrops().empty());

  // A click on empty space clears the selection.
  ix.Update(vp, At(Vec2(20, 780), true), &world, &consumed);
  EXPECT_EQ(ix.selected().kind, PickKind::kNone);
}

TEST(InteractionTest, AxisHandleAndDepthModifier) {
  const ViewProjection vp = View();
  WorldEdit world = World();
  Interaction ix;
  ix.Select({PickKind::kTarget, 0});
  bool consumed = false;
  // Grab the z handle near its end and drag up: only z changes.
  const Vec3 c = world.target_now;
  const double len = ix.HandleLength(vp, c);
  const Vec2 handle = *ProjectToPixel(vp, c + 0.8 * len * Vec3::UnitZ());
  ix.Update(vp, At(handle), &world, &consumed);
  EXPECT_EQ(ix.hot_handle(), 2);
  ix.Update(vp, At(handle, true), &world, &consumed);
  ix.Update(vp, At(handle + Vec2(30, -50), false, true), &world, &consumed);
  ix.Update(vp, At(handle + Vec2(30, -50), false, false, true), &world, &consumed);
  EXPECT_NEAR(world.target_now.x(), c.x(), 1e-12);
  EXPECT_NEAR(world.target_now.y(), c.y(), 1e-12);
  EXPECT_GT(world.target_now.z(), c.z() + 0.01);
  EXPECT_EQ(world.target.position, world.target_now);  // static target follows

  // Shift-drag of the obstacle moves it in depth (+y, away from this camera) when moving up.
  const Vec2 o_px = *ProjectToPixel(vp, world.obstacles[0].center);
  MouseInput in = At(o_px, true);
  in.depth_modifier = true;
  ix.Update(vp, in, &world, &consumed);
  in = At(o_px + Vec2(0, -40), false, true);
  in.depth_modifier = true;
  ix.Update(vp, in, &world, &consumed);
  EXPECT_GT(world.obstacles[0].center.y(), 0.01);
  EXPECT_NEAR(world.obstacles[0].center.x(), 0.1, 1e-9);
}

TEST(InteractionTest, NudgeAndStaleSelection) {
  WorldEdit world = World();
  Interaction ix;
  EXPECT_FALSE(ix.Nudge(Vec3(0.002, 0, 0), &world));  // nothing selected
  ix.Select({PickKind::kObstacle, 0});
  EXPECT_TRUE(ix.Nudge(Vec3(0.002, 0, 0), &world));
  EXPECT_NEAR(world.obstacles[0].center.x(), 0.102, 1e-12);
  world.obstacles.clear();  // deleted elsewhere
  ix.Validate(world);
  EXPECT_EQ(ix.selected().kind, PickKind::kNone);
}

// Three obstacles with the planner's ids 0, 1, 2 in a row along x.
WorldEdit Numbered() {
  WorldEdit w = World();
  w.obstacles.clear();
  for (int i = 0; i < 3; ++i) {
    WorldObstacle o = WorldObstacle::Sphere(Vec3(-0.1 + 0.1 * i, 0.0, 0.3), 0.02);
    o.id = i;
    w.obstacles.push_back(o);
  }
  return w;
}

// A click (press and release) on obstacle row i.
void Click(const ViewProjection& vp, int i, WorldEdit* world, Interaction* ix) {
  bool consumed = false;
  const Vec2 px = *ProjectToPixel(vp, world->obstacles[i].center);
  ix->Update(vp, At(px, true), world, &consumed);
  ix->Update(vp, At(px, false, false, true), world, &consumed);
}

TEST(InteractionTest, TheSelectionStaysOnItsObstacleWhenAnEarlierOneIsDeleted) {
  const ViewProjection vp = View();
  WorldEdit world = Numbered();
  Interaction ix;
  Click(vp, 2, &world, &ix);  // obstacle id 2, the third row
  ASSERT_EQ(ix.selected().id, 2);
  // Another client deletes id 0: the snapshot's world has one row fewer.
  world.obstacles.erase(world.obstacles.begin());
  ix.Validate(world);
  EXPECT_EQ(ix.selected().kind, PickKind::kObstacle);
  EXPECT_EQ(ix.selected().id, 2);
  EXPECT_EQ(ix.selected().index, 1);
  // A nudge moves that obstacle, not the one now in its old row or its old index.
  EXPECT_TRUE(ix.Nudge(Vec3(0, 0, 0.01), &world));
  EXPECT_NEAR(world.obstacles[1].center.z(), 0.31, 1e-12);
  EXPECT_NEAR(world.obstacles[0].center.z(), 0.3, 1e-12);
  // The selection deleted: nothing is selected, not the obstacle after it.
  Click(vp, 0, &world, &ix);
  ASSERT_EQ(ix.selected().id, 1);
  EXPECT_TRUE(ix.DeleteSelected(&world));
  ASSERT_EQ(world.obstacles.size(), 1u);
  EXPECT_EQ(world.obstacles[0].id, 2);
  EXPECT_EQ(ix.selected().kind, PickKind::kNone);
  EXPECT_FALSE(ix.DeleteSelected(&world));
  ix.Validate(world);
  EXPECT_EQ(ix.selected().kind, PickKind::kNone);
}

TEST(InteractionTest, ANewObstacleIsSelectedByItsRowUntilThePlannerNumbersIt) {
  WorldEdit world = Numbered();
  WorldObstacle added = WorldObstacle::Sphere(Vec3(0.0, 0.1, 0.3), 0.02);  // no id yet
  world.obstacles.push_back(added);
  Interaction ix;
  ix.Select(ObstaclePick(world, 3));
  ix.Validate(world);
  EXPECT_EQ(ix.selected().id, -1);
  EXPECT_EQ(ix.selected().index, 3);
  // The planner's world: id 0 deleted meanwhile, the new one numbered 3 at the end.
  WorldEdit planner = Numbered();
  planner.obstacles.erase(planner.obstacles.begin());
  added.id = 3;
  planner.obstacles.push_back(added);
  world.obstacles = planner.obstacles;
  ix.Validate(world);
  // A new one is known by its row alone, and row 3 is gone: the selection is dropped rather
  // than moved to another obstacle.
  EXPECT_EQ(ix.selected().kind, PickKind::kNone);
  // In step (no delete between): it takes its id and keeps it from then on.
  world = Numbered();
  world.obstacles.push_back(added);
  world.obstacles.back().id = -1;
  ix.Select(ObstaclePick(world, 3));
  world.obstacles.back().id = 3;  // the snapshot that numbered it
  ix.Validate(world);
  EXPECT_EQ(ix.selected().id, 3);
  world.obstacles.erase(world.obstacles.begin());
  ix.Validate(world);
  EXPECT_EQ(ix.selected().id, 3);
  EXPECT_EQ(ix.selected().index, 2);
}

TEST(InteractionTest, DraggingALineTargetMovesItsPath) {
  WorldEdit world = World();
  world.target.mode = TargetMode::kLine;
  world.target.end = Vec3(0.05, 0, 0.3);
  Interaction::MoveTo(&world, {PickKind::kTarget, 0}, Vec3(0.0, 0.0, 0.32));
  EXPECT_NEAR((world.target.position - Vec3(0, 0, 0.32)).norm(), 0, 1e-12);
  EXPECT_NEAR((world.target.end - Vec3(0.05, 0, 0.32)).norm(), 0, 1e-12);
}

// A mixed scene by the world's obstacle index: a capsule whose frame origin is far from its
// body, a sphere, and a point set off its origin. Each is picked under the mouse and a drag
// moves it by the drag's displacement (no jump to its frame origin).
WorldEdit MixedWorld() {
  WorldEdit w = World();
  w.obstacles.clear();
  // frame origin, well off the capsule
  w.obstacles.push_back(WorldObstacle::Of(
      CapsuleShape{Vec3(0.1, 0.0, 0.2), Vec3(0.1, 0.0, 0.25), 0.01}, Vec3(-0.2, 0.0, 0.1)));
  w.obstacles.push_back(WorldObstacle::Sphere(Vec3(0.1, 0.0, 0.3), 0.015));
  PointSetShape cloud;
  cloud.radius = 0.003;
  cloud.points = std::make_shared<const std::vector<Vec3>>(
      std::vector<Vec3>{Vec3(0.15, 0.0, 0.45), Vec3(0.17, 0.0, 0.45), Vec3(0.16, 0.0, 0.47)});
  w.obstacles.push_back(WorldObstacle::Of(cloud, Vec3(0.0, 0.0, 0.0)));
  return w;
}

TEST(InteractionTest, MixedSceneHoversEachKindByWorldIndex) {
  const ViewProjection vp = View();
  WorldEdit world = MixedWorld();
  Interaction ix;
  bool consumed = false;
  for (int i = 0; i < 3; ++i) {
    const Vec3 ball = Interaction::PickBall(world.obstacles[i]).center;
    ix.Update(vp, At(*ProjectToPixel(vp, ball)), &world, &consumed);
    EXPECT_EQ(ix.hover(), (PickId{PickKind::kObstacle, i})) << "obstacle " << i;
  }
  // The capsule's frame origin is empty space.
  ix.Update(vp, At(*ProjectToPixel(vp, world.obstacles[0].center)), &world, &consumed);
  EXPECT_EQ(ix.hover().kind, PickKind::kNone);
}

TEST(InteractionTest, DraggingACapsuleOrPointSetMovesItByTheDisplacement) {
  const ViewProjection vp = View();
  for (int i : {0, 2}) {
    WorldEdit world = MixedWorld();
    const WorldEdit before = world;
    Interaction ix;
    bool consumed = false;
    const Vec3 ball0 = Interaction::PickBall(world.obstacles[i]).center;
    const Vec2 press = *ProjectToPixel(vp, ball0);
    ix.Update(vp, At(press, true), &world, &consumed);
    ASSERT_EQ(ix.selected(), (PickId{PickKind::kObstacle, i}));
    // A press without motion moves nothing.
    ix.Update(vp, At(press, false, true), &world, &consumed);
    EXPECT_NEAR((world.obstacles[i].center - before.obstacles[i].center).norm(), 0, 1e-12);
    const Vec2 to = press + Vec2(40, 25);
    ix.Update(vp, At(to, false, true), &world, &consumed);
    ix.Update(vp, At(to, false, false, true), &world, &consumed);
    const Vec3 ball1 = Interaction::PickBall(world.obstacles[i]).center;
    // The body is under the cursor, moved rigidly by what the ball moved.
    EXPECT_NEAR((*ProjectToPixel(vp, ball1) - to).norm(), 0, 1e-6) << "obstacle " << i;
    EXPECT_NEAR(((world.obstacles[i].center - before.obstacles[i].center) - (ball1 - ball0)).norm(),
                0, 1e-12);
    EXPECT_GT((ball1 - ball0).norm(), 0.01);
    // The others stay where they were.
    for (int j = 0; j < 3; ++j) {
      if (j != i) {
        EXPECT_EQ(world.obstacles[j].center, before.obstacles[j].center);
      }
    }
  }
}

// The panel's Add: every kind is made from its form; a missing, empty or broken file says why
// (never a crash), and a size that is not positive is refused.
TEST(NewObstacleTest, EveryKindOrAClearError) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  std::string error;
  for (ObstacleKind kind : {ObstacleKind::kSphere, ObstacleKind::kCapsule, ObstacleKind::kBox}) {
    NewObstacleSpec spec;
    spec.kind = kind;
    const std::optional<WorldObstacle> o = MakeNewObstacle(spec, &error);
    ASSERT_TRUE(o) << error;
    EXPECT_EQ(o->kind(), kind);
    EXPECT_GT(o->PlanningSphere(0).radius, 0.005);
  }
  NewObstacleSpec mesh;
  mesh.kind = ObstacleKind::kMesh;
  mesh.file = "obstacle_rock.obj";  // found in assets/
  mesh.scale = 0.5;
  std::optional<WorldObstacle> rock = MakeNewObstacle(mesh, &error);
  ASSERT_TRUE(rock) << error;
  const MeshShape& rock_mesh = std::get<MeshShape>(rock->shape);
  ASSERT_TRUE(rock_mesh.triangles);
  EXPECT_GT(rock_mesh.triangles->num_triangles(), 10);
  EXPECT_EQ(rock_mesh.scale, 0.5);
  EXPECT_TRUE(std::filesystem::path(rock_mesh.file).is_absolute());

  NewObstacleSpec cloud;
  cloud.kind = ObstacleKind::kPointSet;
  cloud.file = "cloud-10k.xyz";
  const std::optional<WorldObstacle> points = MakeNewObstacle(cloud, &error);
  ASSERT_TRUE(points) << error;
  EXPECT_EQ(std::get<PointSetShape>(points->shape).points->size(), 10000u);
  EXPECT_TRUE(std::filesystem::path(std::get<PointSetShape>(points->shape).file).is_absolute());

  const std::string dir = tmp_dir.path();
  const std::string empty = dir + "/new_obstacle_empty.obj";
  std::ofstream(empty).close();
  const std::string junk = dir + "/new_obstacle_junk.xyz";
  std::ofstream(junk) << "1 2\nnot a point\n";
  struct Case {
    ObstacleKind kind;
    std::string file;
    std::string says;
  };
  for (const Case& c :
       {Case{ObstacleKind::kMesh, "", "give a mesh file"},
        Case{ObstacleKind::kMesh, "no/such/mesh.obj", "no such file"},
        Case{ObstacleKind::kMesh, empty, "new_obstacle_empty.obj:0: cannot read mesh"},
        Case{ObstacleKind::kPointSet, "no-such.xyz", "no such file"},
        Case{ObstacleKind::kPointSet, junk, "new_obstacle_junk.xyz:1: expected"}}) {
    NewObstacleSpec spec;
    spec.kind = c.kind;
    spec.file = c.file;
    error.clear();
    EXPECT_FALSE(MakeNewObstacle(spec, &error)) << c.file;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.file << ": " << error;
  }
  NewObstacleSpec flat;
  flat.kind = ObstacleKind::kBox;
  flat.size = Vec3(0.02, 0, 0.02);
  EXPECT_FALSE(MakeNewObstacle(flat, &error));
  EXPECT_NE(error.find("> 0"), std::string::npos) << error;
}

// The Controls panel's scale of a selected mesh: the file loaded again at the new scale (every
// vertex scaled about the mesh's origin); a scale that is not a number, not positive, not finite
// or over kMaxMeshScale, or a file that no longer loads, says why and changes nothing.
TEST(MeshScaleEdit, LoadsTheFileAgainAtTheScaleOrSaysWhy) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  NewObstacleSpec spec;
  spec.kind = ObstacleKind::kMesh;
  spec.file = "obstacle_rock.obj";
  std::string error;
  std::optional<WorldObstacle> rock = MakeNewObstacle(spec, &error);
  ASSERT_TRUE(rock) << error;
  const std::shared_ptr<const TriangleMesh> before = std::get<MeshShape>(rock->shape).triangles;
  WorldObstacle edited = *rock;
  ASSERT_TRUE(SetMeshScaleFromText(" 2.5 ", &edited, &error)) << error;
  const MeshShape& scaled = std::get<MeshShape>(edited.shape);
  EXPECT_EQ(scaled.scale, 2.5);
  ASSERT_TRUE(scaled.triangles);
  ASSERT_NE(scaled.triangles, before);
  ASSERT_EQ(scaled.triangles->num_triangles(), before->num_triangles());
  for (int t = 0; t < before->num_triangles(); t += 7) {
    EXPECT_LT((scaled.triangles->vertex(t, 1) - 2.5 * before->vertex(t, 1)).norm(), 1e-12) << t;
  }
  // The planner's proxy (and picking) grows with it.
  EXPECT_NEAR(edited.PlanningSphere(0).radius, 2.5 * rock->PlanningSphere(0).radius, 1e-9);

  struct Case {
    std::string text;
    std::string says;
  };
  for (const Case& c : {Case{"0", "scale must be > 0"}, Case{"-1", "scale must be > 0"},
                        Case{"nan", "scale must be > 0"}, Case{"inf", "scale must be > 0"},
                        Case{"5000", "at most 1000"}, Case{"abc", "\"abc\" is not a number"},
                        Case{"2x", "\"2x\" is not a number"}, Case{"", "is not a number"}}) {
    WorldObstacle o = edited;
    error.clear();
    EXPECT_FALSE(SetMeshScaleFromText(c.text, &o, &error)) << c.text;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.text << ": " << error;
    EXPECT_EQ(std::get<MeshShape>(o.shape).scale, 2.5) << c.text;
    EXPECT_EQ(std::get<MeshShape>(o.shape).triangles, scaled.triangles) << c.text;
  }
  WorldObstacle gone = edited;
  std::get<MeshShape>(gone.shape).file = tmp_dir.File("no_such_mesh.obj");
  EXPECT_FALSE(SetMeshScale(1.0, &gone, &error));
  EXPECT_NE(error.find("no_such_mesh.obj"), std::string::npos) << error;
  EXPECT_EQ(std::get<MeshShape>(gone.shape).triangles, scaled.triangles);
  EXPECT_EQ(std::get<MeshShape>(gone.shape).scale, 2.5);
  WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3::Constant(0.02)});
  EXPECT_FALSE(SetMeshScale(1.0, &box, &error));
  EXPECT_NE(error.find("only a mesh"), std::string::npos) << error;
}

// A new obstacle of any kind lands on the camera's side of the arm, clear of its body.
TEST(NewObstacleTest, PlacedInFrontOfTheArmNotOnIt) {
  Snapshot s;
  s.scenario = std::make_shared<const Scenario>(LoadScenario("a1-moving-obstacles"));
  s.q = s.scenario->initial_q;
  s.samples_per_segment = 12;
  const RobotModel& robot = s.scenario->robot;
  KinematicsWorkspace kin;
  UpdateKinematics(robot, s.q, &kin);
  SampleBackbone(kin, s.samples_per_segment, &s.backbone);
  s.tip = s.backbone.back();
  const Vec3 eye = s.tip + Vec3(0.3, -0.5, 0.2);
  std::string error;
  NewObstacleSpec big;
  big.kind = ObstacleKind::kBox;
  big.size = Vec3(0.08, 0.05, 0.12);
  NewObstacleSpec capsule;
  capsule.kind = ObstacleKind::kCapsule;
  for (const NewObstacleSpec& spec : {NewObstacleSpec(), capsule, big}) {
    std::optional<WorldObstacle> o = MakeNewObstacle(spec, &error);
    ASSERT_TRUE(o) << error;
    PlaceInFrontOfArm(s, eye, 0.03, &*o);
    const Obstacle ball = o->PlanningSphere(o->time);
    EXPECT_GT(BodyObstacleDistance(robot, kin, ball).surface, 0.03 - 1e-3);
    EXPECT_LT(BodyObstacleDistance(robot, kin, ball).surface, 0.05);  // near it, not far off
    EXPECT_GT((ball.center - s.tip).dot(eye - s.tip), 0);             // on the camera's side
  }
}

}  // namespace
}  // namespace tendril::app

namespace tendril::app {
namespace {

// "Save scenario" writes what is on screen: loaded again, its world starts (t = 0) where the
// screen shows the target and obstacles, and moves on as they would have.
TEST(ScenarioOnScreen, LoadsBackToTheWorldOnScreen) {
  Snapshot s;
  s.scenario = std::make_shared<const Scenario>(LoadScenario("a1-moving-obstacles"));
  s.time_s = 4.25;
  s.q = s.scenario->initial_q;
  WorldEdit edit = World();
  edit.obstacles[0].velocity = Vec3(0.0, 0.003, 0.0);
  edit.obstacles[0].time = 1.0;  // as of an older snapshot: the screen's centre counts
  edit.obstacles.push_back(WorldObstacle::Sphere(Vec3(-0.05, 0.02, 0.25), 0.011));
  edit.target.mode = TargetMode::kLine;
  edit.target.end = edit.target_now + Vec3(0.02, 0, 0);
  edit.target.speed = 0.004;

  const Scenario saved = ScenarioOnScreen(s, edit);
  const tendril::World back(LoadScenarioFromYaml(ScenarioToYaml(saved), s.scenario->file));
  ASSERT_EQ(back.num_obstacles(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT((back.ObstacleAt(i, 0).center - edit.obstacles[i].center).norm(), 1e-9) << i;
    EXPECT_LT(
        (back.ObstacleAt(i, 2).center - (edit.obstacles[i].center + 2 * edit.obstacles[i].velocity))
            .norm(),
        1e-9)
        << i;
  }
  EXPECT_LT((back.TargetAt(0) - edit.target_now).norm(), 1e-9);
  EXPECT_LT((back.TargetAt(2) - (edit.target_now + Vec3(0.008, 0, 0))).norm(), 1e-9);
  EXPECT_LT((back.TargetAt(100) - edit.target.end).norm(), 1e-9);  // the line ends there
}

}  // namespace
}  // namespace tendril::app
