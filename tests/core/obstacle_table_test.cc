// The obstacle table (docs/ARCHITECTURE.md, The obstacle table): stable ids through edits,
// deletes and resets, the escape following its obstacle by id, and recordings that keep every
// kind as the planner saw it (record type 11) so that replay, the figures and `--verify` see the
// world of each cycle.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "core/loop/simulation.h"
#include "core/planner/local_minimum.h"
#include "core/record/figures.h"
#include "core/record/recorded_world.h"
#include "core/record/recording.h"
#include "core/record/replay_verify.h"
#include "core/world/world.h"

namespace tendril {
namespace {

// A folder of this test only (mkdtemp under the test's temporary directory).
std::string UniqueDir() {
  std::string pattern = ::testing::TempDir() + "/obstacle-table-XXXXXX";
  const char* dir = mkdtemp(pattern.data());
  EXPECT_NE(dir, nullptr);
  return dir ? dir : ::testing::TempDir();
}

constexpr const char* kTetra =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// A sphere, a box that moves into the arm and a mesh beside it, around the paper robot.
Scenario ThreeKinds(const std::string& dir) {
  std::ofstream(dir + "/tetra.obj") << kTetra;
  const std::string text =
      "name: kinds\nrobot: paper-sim\nsim: {dt: 0.001, duration: 1.0}\n"
      "target: {at_tip: true}\nobstacles:\n"
      "  - {center: [0.06, 0.0, 0.25], radius: 0.01}\n"
      "  - {box: {size: [0.02, 0.03, 0.04]}, pose: [0.07, 0.03, 0.2, 0, 0.4, 0.2], velocity: "
      "[-0.02, 0, 0]}\n"
      "  - {mesh: tetra.obj, scale: 0.03, pose: [-0.06, 0.02, 0.25, 0.3, 0, 0]}\n";
  return LoadScenarioFromYaml(text, dir + "/kinds.yaml");
}

std::vector<int> Ids(const World& w) {
  std::vector<int> ids;
  for (const WorldObstacle& o : w.obstacles()) ids.push_back(o.id);
  return ids;
}

TEST(ObstacleTable, IdsAreStableThroughEditsDeletesAndResets) {
  const std::string dir = UniqueDir();
  const Scenario sc = ThreeKinds(dir);
  World w(sc);
  EXPECT_EQ(Ids(w), (std::vector<int>{0, 1, 2}));
  w.Remove(0);  // the sphere: the others keep theirs
  EXPECT_EQ(Ids(w), (std::vector<int>{1, 2}));
  EXPECT_EQ(w.IndexOf(2), 1);
  EXPECT_EQ(w.IndexOf(0), -1);
  // A new obstacle gets an id never given before, even one freed by a delete.
  EXPECT_EQ(w.obstacles()[w.Add(WorldObstacle::Sphere(Vec3(0, 0, 0.3), 0.01))].id, 3);
  WorldObstacle copied = w.obstacles()[0];  // an id already taken: a new one
  EXPECT_EQ(w.obstacles()[w.Add(copied)].id, 4);
  // A replaced geometry keeps its id and place, and the scene follows it.
  w.Replace(0, WorldObstacle::Sphere(Vec3(0, 0, 0.1), 0.02));
  EXPECT_EQ(Ids(w), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(w.obstacles()[0].kind(), ObstacleKind::kSphere);
  w.Advance(0);
  EXPECT_EQ(w.spheres().size(), 2u);
  EXPECT_EQ(w.spheres()[0].id, 1);
  EXPECT_EQ(w.spheres()[1].id, 3);
  EXPECT_EQ(w.scene()->size(), 2);  // the mesh and the copied mesh
  // A reset (a world built from the scenario again) gives the scenario's obstacles the same ids.
  EXPECT_EQ(Ids(World(sc)), (std::vector<int>{0, 1, 2}));
  // Saved and restored, the world keeps them.
  EXPECT_EQ(Ids(World(w.ToScenario(sc, 0.5))), (std::vector<int>{1, 2, 3, 4}));
}

// This cycle's planner input with `n` spheres.
PlannerInput Spheres(const Obstacle* obstacles, int n) {
  PlannerInput in;
  in.obstacles = obstacles;
  in.num_obstacles = n;
  return in;
}

TEST(ObstacleTable, TheEscapeFollowsItsObstacleByIdWhenAnEarlierOneIsDeleted) {
  PlannerMemory m;
  m.escape_obstacle = 1;
  m.escape_id = 7;
  const Obstacle before[] = {{Vec3(0, 0, 0), 0.01, 3}, {Vec3(1, 0, 0), 0.01, 7}};
  FindEscapeObstacle(Spheres(before, 2), &m);
  EXPECT_EQ(m.escape_obstacle, 1);
  const Obstacle after[] = {{Vec3(1, 0, 0), 0.01, 7}};  // obstacle 3 deleted
  FindEscapeObstacle(Spheres(after, 1), &m);
  EXPECT_EQ(m.escape_obstacle, 0);
  const Obstacle gone[] = {{Vec3(0, 0, 0), 0.01, 3}};  // its own deleted: the escape ends
  FindEscapeObstacle(Spheres(gone, 1), &m);
  EXPECT_EQ(m.escape_obstacle, 1);  // past the obstacles, which UpdateEscape ends
}

TEST(ObstacleTable, TheEscapeFollowsASceneObstacleByIdWhenAnEarlierOneIsDeleted) {
  GeometryScene scene;
  scene.AddBox(Vec3(0.01, 0.01, 0.01), Iso3::Identity());
  scene.AddCapsule(Vec3(1, 0, 0), Vec3(1, 0, 0.1), 0.01);
  scene.Commit();
  PlannerMemory m;
  m.escape_obstacle = 1;
  m.escape_id = 7;
  m.escape_in_scene = true;
  PlannerInput in;
  in.scene = &scene;
  const int before[] = {3, 7};
  in.scene_ids = before;
  FindEscapeObstacle(in, &m);
  EXPECT_EQ(m.escape_obstacle, 1);
  // A sphere with the scene index as its own index does not capture it.
  const Obstacle sphere[] = {{Vec3(0, 0, 0), 0.01, 9}, {Vec3(1, 0, 0), 0.01, 10}};
  in.obstacles = sphere;
  in.num_obstacles = 2;
  const int after[] = {8, 7};  // 3 deleted, 8 added before 7
  in.scene_ids = after;
  FindEscapeObstacle(in, &m);
  EXPECT_EQ(m.escape_obstacle, 1);
  const int moved[] = {7, 8};
  in.scene_ids = moved;
  FindEscapeObstacle(in, &m);
  EXPECT_EQ(m.escape_obstacle, 0);
  const int gone[] = {8, 3};
  in.scene_ids = gone;
  FindEscapeObstacle(in, &m);
  EXPECT_EQ(m.escape_obstacle, 2);  // past the scene's obstacles, which UpdateEscape ends
}

// Starts `sim` and records `cycles` cycles of it to `path`: before(c) edits its world before
// cycle c, after() looks at it after each.
template <class Before, class After>
void RecordCycles(Simulation* sim, const std::string& path, int cycles, Before before,
                  After after) {
  ASSERT_TRUE(sim->Start(nullptr));
  RecordingWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, *sim, &error)) << error;
  for (int c = 0; c < cycles; ++c) {
    before(c);
    sim->Step();
    writer.WriteCycle(*sim);
    after();
  }
  writer.Close();
}

// Where each obstacle of the world was as the planner saw it in one cycle, by id.
struct Seen {
  ObstacleKind kind;
  Vec3 center, rpy;
  std::string shape;  // Describe(): every number of its shape, its file and triangle count
};
std::map<int, Seen> SeenBy(const Simulation& sim) {
  std::map<int, Seen> out;
  const World& w = sim.world();
  size_t sphere = 0;
  for (const WorldObstacle& o : w.obstacles()) {
    const Vec3 c =
        o.kind() == ObstacleKind::kSphere ? w.spheres()[sphere++].center : o.At(w.time());
    out[o.id] = {o.kind(), c, o.rpy, o.Describe()};
  }
  return out;
}

TEST(ObstacleTable, ARecordingKeepsEveryKindAsThePlannerSawItAndVerifiesToTheBit) {
  const std::string dir = UniqueDir();
  const Scenario sc = ThreeKinds(dir);
  Simulation sim(sc);
  const std::string path = dir + "/kinds.trec";
  std::vector<std::map<int, Seen>> seen;
  int active = 0;
  auto edit = [&sim](int c) {
    World& w = sim.world();
    if (c == 200) {  // the operator picks up the mesh and drags it
      w.SetDragged(w.IndexOf(2), true, sim.time());
    }
    if (c >= 200 && c < 400)
      w.Move(w.IndexOf(2), Vec3(-0.06 + 1e-4 * (c - 200), 0.02, 0.25), sim.time());
    if (c == 400) w.SetDragged(w.IndexOf(2), false, sim.time());
    if (c == 500) w.Remove(w.IndexOf(0));  // the sphere is deleted: ids 1 and 2 stay
    if (c == 600) w.SetVelocity(w.IndexOf(1), Vec3(0, 0, 0), sim.time());  // the box stops
  };
  RecordCycles(&sim, path, 900, edit, [&]() {
    seen.push_back(SeenBy(sim));
    active += sim.planner_output().active_repulsions > 0;
  });
  ASSERT_GT(active, 100);  // the box and the mesh repel the arm: verify has work to do

  const Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.cycles.size(), 900u);
  ASSERT_FALSE(rec.tables.empty());
  RecordedWorld recorded;
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    const std::vector<WorldObstacle> got = recorded.At(rec, i, sc);
    ASSERT_EQ(got.size(), seen[i].size()) << "cycle " << i;
    for (const WorldObstacle& o : got) {
      ASSERT_EQ(seen[i].count(o.id), 1u) << "cycle " << i << " id " << o.id;
      const Seen& s = seen[i].at(o.id);
      EXPECT_EQ(o.kind(), s.kind);
      ASSERT_EQ(o.center, s.center) << "cycle " << i << " id " << o.id;
      EXPECT_EQ(o.rpy, s.rpy);
      EXPECT_EQ(o.Describe(), s.shape);
      if (const auto* mesh = std::get_if<MeshShape>(&o.shape)) {
        EXPECT_TRUE(mesh->triangles);
      }
    }
  }
  EXPECT_TRUE(recorded.warning().empty()) << recorded.warning();

  // The planner re-run on the recorded scene (the dragged mesh, the deleted sphere, the box
  // that stopped) gives what it gave.
  const VerifyResult r = VerifyRecording(rec, {LoadRecordedScenario(rec.scenarios[0])});
  EXPECT_EQ(r.cycles, 900);
  EXPECT_EQ(r.mismatches, 0) << "first at cycle " << r.first_mismatch << ": " << r.first_detail;
  // Without its tables (the scenario's world instead, as before them) it does not reproduce.
  Recording without = rec;
  without.tables.clear();
  EXPECT_GT(VerifyRecording(without, {LoadRecordedScenario(rec.scenarios[0])}).mismatches, 0);

  // The distances figure has every obstacle under its id (as the GUI numbers it: id + 1).
  const PlotSpec fig = MakeFigure(rec, sc.robot, Figure::kDistances);
  std::vector<std::string> labels;
  for (const PlotSeries& s : fig.series) labels.push_back(s.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"obstacle 1 to body", "obstacle 1 to target",
                                              "obstacle 2 to body", "obstacle 2 to target",
                                              "obstacle 3 to body", "obstacle 3 to target"}));
  std::filesystem::remove_all(dir);
}

TEST(ObstacleTable, AWorldOfSpheresInOrderWritesNoTable) {
  const std::string dir = UniqueDir();
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.sim.duration = 0.2;
  Simulation sim(sc);
  ASSERT_TRUE(sim.Start(nullptr));
  RecordingWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(dir + "/a1.trec", sim, &error)) << error;
  for (long long c = 0; c < sim.TotalCycles(); ++c) {
    sim.Step();
    writer.WriteCycle(sim);
  }
  writer.Close();
  const Recording rec = LoadRecording(dir + "/a1.trec");
  EXPECT_TRUE(rec.tables.empty());
  const std::vector<WorldObstacle> obs = rec.ObstaclesAt(10);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs[1].id, 1);
  EXPECT_EQ(obs[1].center, rec.cycles[10].obstacles[1].center);
  std::filesystem::remove_all(dir);
}

// Every kind's shape goes through the obstacle table's row and back (record::RowOf and
// record::ObstacleOfRow): its numbers exactly, its file, and its triangles or points from the
// part's scenario; a sphere's drawing mesh too.
TEST(ObstacleTable, ARecordingKeepsEveryShapeOfEveryKind) {
  const std::string dir = UniqueDir();
  std::ofstream(dir + "/tetra.obj") << kTetra;
  std::ofstream(dir + "/cloud.xyz") << "0.1 0.2 0.25\n0.11 0.2 0.25\n";
  const std::string text =
      "name: every-kind\nrobot: paper-sim\nsim: {dt: 0.001, duration: 1.0}\n"
      "target: {at_tip: true}\nobstacles:\n"
      "  - {center: [0.06, 0.0, 0.25], radius: 0.012, mesh: obstacle_rock.obj}\n"
      "  - {capsule: {a: [0, 0, 0], b: [0, 0.01, 0.05], radius: 0.007}, pose: [0.1, 0.1, 0.2, "
      "0.1, 0, 0]}\n"
      "  - {box: {size: [0.02, 0.03, 0.04]}, pose: [0.07, 0.03, 0.2, 0, 0.4, 0.2]}\n"
      "  - {mesh: tetra.obj, scale: 0.03, pose: [-0.06, 0.02, 0.25, 0.3, 0, 0]}\n"
      "  - {points: cloud.xyz, radius: 0.002, pose: [0, 0, 0.01, 0, 0, 0]}\n"
      "  - {points: [[0.2, 0.2, 0.2]], radius: 0.003, name: inline_cloud}\n";
  const Scenario sc = LoadScenarioFromYaml(text, dir + "/kinds.yaml");
  Simulation sim(sc);
  const std::string path = dir + "/kinds.trec";
  RecordCycles(
      &sim, path, 20, [](int) {}, []() {});
  const std::vector<WorldObstacle> live = sim.world().obstacles();

  const Recording rec = LoadRecording(path);
  ASSERT_FALSE(rec.tables.empty());
  // The table alone: each shape's numbers and file, without triangles or points.
  const std::vector<WorldObstacle>& table = rec.tables.back().obstacles;
  ASSERT_EQ(table.size(), live.size());
  EXPECT_EQ(std::get<SphereShape>(table[0].shape).radius, 0.012);
  EXPECT_EQ(std::get<SphereShape>(table[0].shape).draw_mesh, "obstacle_rock.obj");
  EXPECT_EQ(std::get<CapsuleShape>(table[1].shape).b, Vec3(0, 0.01, 0.05));
  EXPECT_EQ(std::get<CapsuleShape>(table[1].shape).radius, 0.007);
  EXPECT_EQ(std::get<BoxShape>(table[2].shape).size, Vec3(0.02, 0.03, 0.04));
  EXPECT_EQ(std::get<MeshShape>(table[3].shape).scale, 0.03);
  auto in_dir = [&dir](const char* name) {
    return (std::filesystem::path(dir) / name).lexically_normal().string();
  };
  EXPECT_EQ(std::get<MeshShape>(table[3].shape).file, in_dir("tetra.obj"));
  EXPECT_FALSE(std::get<MeshShape>(table[3].shape).triangles);
  EXPECT_EQ(std::get<PointSetShape>(table[4].shape).file, in_dir("cloud.xyz"));
  EXPECT_EQ(std::get<PointSetShape>(table[5].shape).radius, 0.003);
  EXPECT_EQ(table[5].name, "inline_cloud");
  // With the part's scenario: the same obstacles as the live world's, shape for shape.
  RecordedWorld recorded;
  const std::vector<WorldObstacle> got = recorded.At(rec, rec.cycles.size() - 1, sc);
  ASSERT_EQ(got.size(), live.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, live[i].id) << i;
    EXPECT_EQ(got[i].kind(), live[i].kind()) << i;
    EXPECT_EQ(got[i].Describe(), live[i].Describe()) << i;
    EXPECT_EQ(got[i].rpy, live[i].rpy) << i;
    EXPECT_EQ(got[i].PlanningSphere(0).radius, live[i].PlanningSphere(0).radius) << i;
  }
  EXPECT_EQ(*std::get<PointSetShape>(got[5].shape).points,
            *std::get<PointSetShape>(live[5].shape).points);
  EXPECT_TRUE(recorded.warning().empty()) << recorded.warning();
  std::filesystem::remove_all(dir);
}

TEST(ObstacleTable, EventsDescribeEachKindBySize) {
  const WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.04, 0.02, 0.01)});
  EXPECT_EQ(box.Describe(), "box 0.0400 x 0.0200 x 0.0100");
  EXPECT_EQ(WorldObstacle::Sphere(Vec3::Zero(), 0.01).Describe(), "sphere r 0.0100");
}

}  // namespace
}  // namespace tendril
