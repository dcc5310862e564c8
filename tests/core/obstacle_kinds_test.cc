// Obstacles of every kind (docs/ARCHITECTURE.md, Where to add things: an obstacle kind): the
// scenario keys read what they say and write back what they read, bad files are refused with
// file:line, the planner treats a kind through the scene exactly as it treats spheres, and a
// scene of meshes and clouds runs, reaches and replays.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <variant>

#include "core/alloc/alloc_counter.h"
#include "core/base/config_error.h"
#include "core/geometry/arc.h"
#include "core/guide/scene_clearance.h"
#include "core/loop/simulation.h"
#include "core/record/recording.h"
#include "core/record/replay_verify.h"
#include "core/world/scenario.h"
#include "core/world/world.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

// A folder of this process's own (tests/temp_dir.h), removed when the tests end.
std::string Dir() {
  static const testing_support::TempDir dir("obstacle-kinds");
  return dir.path();
}

void WriteFile(const std::string& name, const std::string& text) {
  std::ofstream(Dir() + "/" + name) << text;
}

// A scenario text around `obstacles` (the lines of its obstacle list), as a file in Dir().
std::string ScenarioText(const std::string& obstacles, const std::string& planner = "") {
  return "name: kinds\nrobot: paper-sim\n" + planner +
         "sim: {dt: 0.001, duration: 1.0}\ntarget: {at_tip: true}\nobstacles:\n" + obstacles;
}

Scenario Load(const std::string& obstacles) {
  return LoadScenarioFromYaml(ScenarioText(obstacles), Dir() + "/kinds.yaml");
}

// The message of loading `obstacles` ("" if it loads).
std::string LoadError(const std::string& obstacles) {
  try {
    Load(obstacles);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kTetra =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(ObstacleKinds, ScenarioKeysReadEveryKindAndWriteItBack) {
  WriteFile("tetra.obj", kTetra);
  WriteFile("cloud.xyz", "# a comment\n0.1 0.2 0.3\n0.4 0.5 0.6 255 0 0\n");
  WriteFile("cloud.ply",
            "ply\nformat ascii 1.0\nelement vertex 2\nproperty float z\nproperty float x\n"
            "property float y\nend_header\n3 1 2\n6 4 5\n");
  const Scenario sc = Load(
      "  - {center: [0.1, 0, 0.2], radius: 0.01}\n"
      "  - {mesh: tetra.obj, scale: 0.1, pose: [0.1, 0.2, 0.3, 0, 0, 1.5]}\n"
      "  - {box: {size: [0.1, 0.2, 0.3]}, pose: [0, 0, 0.5, 0.1, 0.2, 0.3], velocity: [0.01, 0, "
      "0]}\n"
      "  - {capsule: {a: [0, 0, 0], b: [0, 0, 0.1], radius: 0.02}}\n"
      "  - {points: cloud.xyz, radius: 0.003}\n"
      "  - {points: cloud.ply, radius: 0.001}\n"
      "  - {points: [[1, 2, 3], [4, 5, 6]], radius: 0.002}\n");
  ASSERT_EQ(sc.obstacles.size(), 7u);
  const auto& o = sc.obstacles;
  EXPECT_EQ(o[0].kind(), ObstacleKind::kSphere);
  ASSERT_EQ(o[1].kind(), ObstacleKind::kMesh);
  const MeshShape& mesh = std::get<MeshShape>(o[1].shape);
  ASSERT_TRUE(mesh.triangles);
  EXPECT_EQ(mesh.triangles->num_triangles(), 4);
  EXPECT_NEAR(mesh.triangles->box().hi.x(), 0.1, 1e-12);  // scaled
  EXPECT_EQ(mesh.scale, 0.1);
  EXPECT_EQ(mesh.file, Dir() + "/tetra.obj");  // resolved next to the scenario
  EXPECT_EQ(o[1].center, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(o[1].rpy, Vec3(0, 0, 1.5));
  ASSERT_EQ(o[2].kind(), ObstacleKind::kBox);
  EXPECT_EQ(std::get<BoxShape>(o[2].shape).size, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(o[2].velocity, Vec3(0.01, 0, 0));
  ASSERT_EQ(o[3].kind(), ObstacleKind::kCapsule);
  EXPECT_EQ(std::get<CapsuleShape>(o[3].shape).b, Vec3(0, 0, 0.1));
  EXPECT_EQ(std::get<CapsuleShape>(o[3].shape).radius, 0.02);
  ASSERT_EQ(o[4].kind(), ObstacleKind::kPointSet);
  const PointSetShape& xyz = std::get<PointSetShape>(o[4].shape);
  ASSERT_EQ(xyz.points->size(), 2u);
  EXPECT_EQ((*xyz.points)[1], Vec3(0.4, 0.5, 0.6));
  EXPECT_EQ(xyz.radius, 0.003);
  EXPECT_EQ(xyz.file, Dir() + "/cloud.xyz");
  const PointSetShape& ply = std::get<PointSetShape>(o[5].shape);
  ASSERT_EQ(ply.points->size(), 2u);
  EXPECT_EQ((*ply.points)[0], Vec3(1, 2, 3));  // x y z by the header's property order
  const PointSetShape& inline_set = std::get<PointSetShape>(o[6].shape);
  EXPECT_EQ((*inline_set.points)[1], Vec3(4, 5, 6));
  EXPECT_EQ(inline_set.file, "");

  // Written and read back: the same obstacles.
  const Scenario back = LoadScenarioFromYaml(ScenarioToYaml(sc), "written");
  ASSERT_EQ(back.obstacles.size(), o.size());
  for (size_t i = 0; i < o.size(); ++i) {
    const WorldObstacle& a = o[i];
    const WorldObstacle& b = back.obstacles[i];
    ASSERT_EQ(a.kind(), b.kind()) << i;
    EXPECT_EQ(a.center, b.center) << i;
    EXPECT_EQ(a.rpy, b.rpy) << i;
    EXPECT_EQ(a.velocity, b.velocity) << i;
    EXPECT_EQ(a.Describe(), b.Describe()) << i;  // every shape number, in words
    if (const auto* set = std::get_if<PointSetShape>(&a.shape)) {
      EXPECT_EQ(*set->points, *std::get<PointSetShape>(b.shape).points) << i;
      EXPECT_EQ(set->file, std::get<PointSetShape>(b.shape).file) << i;
    }
    if (const auto* mesh = std::get_if<MeshShape>(&a.shape)) {
      const MeshShape& back_mesh = std::get<MeshShape>(b.shape);
      EXPECT_EQ(mesh->triangles->num_triangles(), back_mesh.triangles->num_triangles()) << i;
      EXPECT_EQ(mesh->file, back_mesh.file) << i;
    }
  }
}

// Each shape is its kind (the variant's alternative i is ObstacleKind i), with its name, and
// only the kinds with a radius have one.
TEST(ObstacleKinds, EveryShapeIsItsKind) {
  struct Case {
    ObstacleShape shape;
    ObstacleKind kind;
    const char* name;
    bool has_radius;
  };
  const Case cases[] = {{SphereShape{0.02, ""}, ObstacleKind::kSphere, "sphere", true},
                        {CapsuleShape{}, ObstacleKind::kCapsule, "capsule", true},
                        {BoxShape{}, ObstacleKind::kBox, "box", false},
                        {MeshShape{}, ObstacleKind::kMesh, "mesh", false},
                        {PointSetShape{}, ObstacleKind::kPointSet, "points", true}};
  ASSERT_EQ(std::size(cases), std::variant_size_v<ObstacleShape>);
  for (const Case& c : cases) {
    WorldObstacle o = WorldObstacle::Of(c.shape, Vec3(0.1, 0, 0));
    EXPECT_EQ(o.kind(), c.kind) << c.name;
    EXPECT_STREQ(ObstacleKindName(o.kind()), c.name);
    EXPECT_EQ(RadiusOf(o.shape) != nullptr, c.has_radius) << c.name;
    if (double* r = RadiusOf(&o.shape)) {
      *r = 0.004;
      EXPECT_EQ(*RadiusOf(o.shape), 0.004) << c.name;
    }
    EXPECT_EQ(MeshScaleOf(o), 1) << c.name;  // a default mesh too
  }
  EXPECT_EQ(WorldObstacle().kind(), ObstacleKind::kSphere);  // a default obstacle: a 1 cm ball
  EXPECT_EQ(std::get<SphereShape>(WorldObstacle().shape).radius, 0.01);
}

TEST(ObstacleKinds, BadObstacleFilesAreRefusedWithFileAndLine) {
  const std::string at = Dir() + "/kinds.yaml:6:";  // the obstacle's line
  WriteFile("empty.obj", "v 0 0 0\nv 1 0 0\n");
  WriteFile("nan.xyz", "0 0 0\n1 1 1\nnan 0 0\n");
  WriteFile("four.xyz", "0 0 0\n1 1 1\n2 2 2\n3 3 3\n");
  WriteFile("bad.ply", "ply\nformat binary_little_endian 1.0\nend_header\n");
  struct Case {
    std::string obstacle, expect;
  } cases[] = {
      {"{mesh: missing.obj}", "no such mesh file"},
      {"{mesh: empty.obj}", "empty.obj"},
      {"{points: missing.xyz, radius: 0.01}", "no such point file"},
      {"{points: nan.xyz, radius: 0.01}", "nan.xyz:3: point is not finite"},
      {"{points: four.xyz, radius: 0.01, capacity: 3}", "four.xyz:4: more than the point capacity"},
      {"{points: bad.ply, radius: 0.01}", "bad.ply:2: only ASCII"},
      {"{points: [[0, 0, 0], [1, 2]], radius: 0.01}", "'point' must have 3"},
      {"{points: [[0, 0, 0], [1, 2, 3]], radius: 0.01, capacity: 1}", "point capacity of 1"},
      {"{box: {size: [0.1, -0.1, 0.1]}}", "'size' must be >= 0"},
      {"{capsule: {a: [0, 0, 0], b: [0, 0, .nan], radius: 0.01}}", "'b' must be finite"},
      {"{mesh: empty.obj, pose: [0, 0, 0]}", "pose"},
      {"{radius: 0.01}", "an obstacle needs"},
  };
  for (const Case& c : cases) {
    const std::string e = LoadError("  - " + c.obstacle + "\n");
    EXPECT_EQ(e.rfind(at, 0), 0u) << c.obstacle << " -> " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.obstacle << " -> " << e;
  }
}

// A world of n balls as scene obstacles (capsules of zero length, or point sets of one point),
// and the same balls as spheres: the scene's broad phases against the planner's loop over
// every sphere.
struct TwinWorlds {
  Scenario with_spheres, with_scene;
};
TwinWorlds Twins(const std::string& planner, int n, bool as_points) {
  TwinWorlds w;
  std::string spheres, capsules;
  for (int i = 0; i < n; ++i) {
    // A ring of balls around the arm at z from 0.05 to 0.35, some within rho0, some far.
    const double a = 2.399963 * i, z = 0.05 + 0.3 * i / n, r = 0.02 + 0.1 * ((i * 7) % 10) / 10;
    char c[64];
    std::snprintf(c, sizeof c, "[%.6f, %.6f, %.6f]", r * std::cos(a), r * std::sin(a), z);
    spheres += std::string("  - {center: ") + c + ", radius: 0.004}\n";
    capsules += as_points
                    ? std::string("  - {points: [") + c + "], radius: 0.004}\n"
                    : std::string("  - {capsule: {a: ") + c + ", b: " + c + ", radius: 0.004}}\n";
  }
  w.with_spheres = LoadScenarioFromYaml(ScenarioText(spheres, planner), Dir() + "/s.yaml");
  w.with_scene = LoadScenarioFromYaml(ScenarioText(capsules, planner), Dir() + "/c.yaml");
  return w;
}

// `tolerance`: the closest points of the planner's spheres (closest_point.h) are found to 1e-8
// m, the scene's balls in closed form. (A capsule's closest backbone point comes from the branch
// and bound: its distance is exact to 1e-7 m, its arc length less so, and a closest point that
// lands on a fixed PSP's xi is left to that PSP; so the whole-body twin uses point sets.)
void ExpectSamePlans(const std::string& planner, double tolerance, bool as_points) {
  const TwinWorlds w = Twins(planner, 60, as_points);
  Simulation a(w.with_spheres), b(w.with_scene);
  ASSERT_TRUE(a.Start(nullptr));
  ASSERT_TRUE(b.Start(nullptr));
  ASSERT_EQ(b.world().spheres().size(), 0u);
  ASSERT_NE(b.world().scene(), nullptr);
  int active = 0;
  for (int c = 0; c < 400; ++c) {
    a.Step();
    b.Step();
    const PlannerOutput& pa = a.planner_output();
    const PlannerOutput& pb = b.planner_output();
    ASSERT_EQ(pa.active_repulsions, pb.active_repulsions) << c;
    ASSERT_EQ(pa.num_closest_psps, pb.num_closest_psps) << c;
    // The scene reports what is within reach; the spheres' loop every distance.
    const double reach = std::max(a.params().rho0, a.params().slowdown_clearance);
    ASSERT_NEAR(std::min(pa.min_rho, reach), std::min(pb.min_rho, reach), tolerance) << c;
    ASSERT_LT((pa.qdot - pb.qdot).norm(), tolerance * 1e3 * (1 + pa.qdot.norm())) << c;
    active += pa.active_repulsions;
  }
  EXPECT_GT(active, 0);  // the balls did repel
  EXPECT_NEAR(a.metrics().min_clearance, b.metrics().min_clearance, 1e-3);
}

TEST(ObstacleKinds, TheSceneRepelsLikeTheSpheresInPaperMode) {
  ExpectSamePlans("planner: {distance_from: backbone, psp_mode: fixed, escape: none}\n", 1e-12,
                  false);
}

TEST(ObstacleKinds, TheSceneRepelsLikeTheSpheresInWholeBodyMode) {
  ExpectSamePlans(
      "planner: {distance_from: surface, psp_mode: closest, slowdown: {clearance: 0.02}, "
      "escape: none}\n",
      1e-7, true);
}

TEST(ObstacleKinds, MovingObstaclesMoveInTheSceneWithoutAllocating) {
  const Scenario sc = Load(
      "  - {box: {size: [0.02, 0.02, 0.02]}, pose: [0.1, 0, 0.2, 0, 0, 0], velocity: [-0.01, 0, "
      "0]}\n"
      "  - {points: [[0.3, 0, 0], [0.3, 0.01, 0]], radius: 0.001, velocity: [0, 0, 0.01]}\n");
  World world(sc);
  world.Advance(0);
  GeometryScratch scratch;
  GeometryHit hit;
  const long long before = ThreadAllocationCount();
  for (int k = 1; k <= 1000; ++k) world.Advance(k * 0.001);
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
  // After 1 s the box's near face is at x = 0.1 - 0.01 - 0.01 = 0.08; the cloud 1 cm higher.
  ASSERT_EQ(world.scene()->QueryPoint(Vec3(0, 0, 0.2), 0, 1.0, &scratch, &hit, 1), 1);
  EXPECT_NEAR(hit.distance, 0.08, 1e-12);
  world.Advance(1.0);
  ASSERT_EQ(world.scene()->QueryPoint(Vec3(0.3, 0, 0), 0, 0.05, &scratch, &hit, 1), 1);
  EXPECT_NEAR(hit.distance, 0.01 - 0.001, 1e-12);
  // Dragged: held where it is put.
  world.SetDragged(0, true, 1.0);
  world.Move(0, Vec3(0.2, 0, 0.2), 1.0);
  world.Advance(2.0);
  ASSERT_EQ(world.scene()->QueryPoint(Vec3(0, 0, 0.2), 0, 1.0, &scratch, &hit, 1), 1);
  EXPECT_NEAR(hit.distance, 0.19, 1e-12);
  // Saved at t = 2 and loaded again: the box is where it was.
  const Scenario saved = LoadScenarioFromYaml(ScenarioToYaml(world.ToScenario(sc, 2.0)), "saved");
  EXPECT_EQ(saved.obstacles[0].center, Vec3(0.2, 0, 0.2));
  EXPECT_EQ(saved.obstacles[1].center, Vec3(0, 0, 0.02));
}

TEST(ObstacleKinds, TheTubeIsReachedWithoutContact) {
  Simulation sim(LoadScenario("tube-reach"));
  ASSERT_TRUE(sim.Start(nullptr));
  // The target stops at 8.1 s; by 9 s the tip has settled on it.
  for (int c = 0; c < 9000; ++c) sim.Step();
  const RunMetrics& m = sim.metrics();
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.min_clearance, 0.0);
  EXPECT_LT(m.min_clearance, 0.04);  // the tube was close: it is around the arm
  EXPECT_LT(m.final_tip_error, 0.002);
  EXPECT_GT(sim.world().target().z(), 0.42);  // the target is deep in the tube
}

// The run metrics skip most of their mesh searches (docs/ARCHITECTURE.md, Distances: coherence);
// their clearance must still be the exact minimum over every cycle's body.
TEST(ObstacleKinds, TheTubesClearanceIsTheExactMinimumOverTheCycles) {
  Simulation sim(LoadScenario("tube-reach"));
  ASSERT_TRUE(sim.Start(nullptr));
  const RobotModel& robot = sim.scenario().robot;
  auto scratch = std::make_unique<GeometryScratch>();
  KinematicsWorkspace kin;
  double expect = 1e9;
  for (int c = 0; c < 2500; ++c) {
    sim.Step();
    UpdateKinematics(robot, sim.reading().q, &kin);
    for (int s = 0; s < robot.num_segments(); ++s) {
      GeometryHit h;
      const Arc arc = SegmentArc(kin, s, robot.segments[s].body_radius);
      if (sim.world().scene()->NearestObstacle(arc, 1e9, scratch.get(), &h)) {
        expect = std::min(expect, h.distance);
      }
    }
  }
  EXPECT_LT(expect, 0.04);
  EXPECT_NEAR(sim.metrics().min_clearance, expect, 2 * kArcTolerance);
}

TEST(ObstacleKinds, APointCloudRunReplaysToTheBit) {
  const std::string path = Dir() + "/cloud.trec";
  Simulation sim(LoadScenario("cloud-10k"));
  ASSERT_TRUE(sim.Start(nullptr));
  RecordingWriter w;
  std::string error;
  ASSERT_TRUE(w.Open(path, sim, &error)) << error;
  for (int c = 0; c < 1500; ++c) {
    sim.Step();
    w.WriteCycle(sim);
  }
  w.Close();
  EXPECT_GT(sim.planner_output().active_repulsions, 0);  // the near points act
  const Recording rec = LoadRecording(path);
  std::vector<Scenario> parts;
  for (const RecordedScenario& s : rec.scenarios) parts.push_back(LoadRecordedScenario(s));
  const VerifyResult r = VerifyRecording(rec, parts);
  EXPECT_EQ(r.cycles, 1500);
  EXPECT_EQ(r.mismatches, 0) << "first at cycle " << r.first_mismatch << ": " << r.first_detail;
}

TEST(ObstacleKinds, TheGuidesClearanceOfEveryKindIsTheExactMinimum) {
  WriteFile("tetra.obj", kTetra);
  const Scenario sc = Load(
      "  - {center: [0.08, 0, 0.2], radius: 0.01}\n"
      "  - {mesh: tetra.obj, scale: 0.05, pose: [-0.06, 0.02, 0.25, 0.3, 0, 0]}\n"
      "  - {box: {size: [0.02, 0.03, 0.04]}, pose: [0.0, -0.07, 0.15, 0, 0.4, 0]}\n"
      "  - {points: [[0.05, 0.05, 0.33], [0.06, 0.05, 0.3]], radius: 0.002}\n");
  std::unique_ptr<GeometryScene> scene = SceneOfObstacles(sc.obstacles, 0);
  ASSERT_TRUE(scene);
  ASSERT_EQ(scene->size(), 3);
  const GeometryScene& ref = *scene;
  SceneClearance field(sc.robot, {sc.obstacles[0].PlanningSphere(0)}, std::move(scene));
  EXPECT_EQ(field.num_obstacles(), 4);
  SphereClearance sphere_only(sc.robot, {sc.obstacles[0].PlanningSphere(0)});
  GeometryScratch scratch;
  for (int k = 0; k < 20; ++k) {
    // Bends of every segment in turn, toward every side.
    VecQ q = sc.initial_q;
    const int s = k % 3;
    q[TendonIndex(s, k % 3)] -= 0.002 * (1 + k % 7);
    KinematicsWorkspace kin;
    UpdateKinematics(sc.robot, q, &kin);
    int expect_index = -1;
    double expect = sphere_only.Clearance(kin, &expect_index);
    for (int seg = 0; seg < sc.robot.num_segments(); ++seg) {
      const Arc arc = SegmentArc(kin, seg, sc.robot.segments[seg].body_radius);
      for (int id = 0; id < ref.size(); ++id) {
        GeometryHit hit;
        if (ref.ArcObstacleDistance(arc, id, 1e9, &scratch, &hit, false) && hit.distance < expect) {
          expect = hit.distance;
          expect_index = 1 + id;
        }
      }
    }
    int index = -2;
    EXPECT_NEAR(field.Clearance(q, &index), expect, 1e-9) << k;
    EXPECT_EQ(index, expect_index) << k;
  }
  // A point: the nearest of the box's faces.
  int index = -2;
  EXPECT_NEAR(field.PointClearance(Vec3(0, -0.07, 0.25), &index), 0.25 - 0.15 - 0.02 * 1.0, 0.01);
  EXPECT_EQ(index, 2);
}

}  // namespace
}  // namespace tendril
