// The body's exact clearance to one scene obstacle, plain and coherent (docs/ARCHITECTURE.md,
// Distances: coherence), and the bound on an obstacle's motion that the coherent search uses.
#include "core/geometry/body_clearance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/alloc/alloc_counter.h"
#include "tests/core/tube_mesh.h"

namespace tendril {
namespace {

Vec3 Random(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  return spread * Vec3(u(rng), u(rng), u(rng));
}

Iso3 Turned(const Iso3& pose, std::mt19937& rng, double step) {
  const Vec3 w = Random(rng, 10 * step);  // [rad]
  Iso3 p = pose;
  p.linear() = (Eigen::AngleAxisd(w.norm(), w.normalized()) * pose.linear()).eval();
  p.translation() += Random(rng, step);
  return p;
}

// A tube of radius 5 cm around the z axis from z = -0.05 to 0.25 m, 60 around x 15 along.
std::shared_ptr<TriangleMesh> Tube() {
  return testing_meshes::CylinderTube(0.05, -0.05, 0.3, 60, 15);
}

// Every point of a moved obstacle lies within Displacement of where it was: the mesh's
// vertices, the box's corners (where the bound is reached), the capsule's surface points.
TEST(ObstacleDisplacement, BoundsEveryPointOfTheObstacle) {
  std::mt19937 rng(31);
  const std::shared_ptr<TriangleMesh> tube = Tube();
  GeometryScene scene;
  const Vec3 half(0.01, 0.02, 0.005);
  EXPECT_EQ(scene.layout(), 0u);
  const int mesh = scene.AddMesh(tube, Iso3::Identity());
  const std::uint64_t after_mesh = scene.layout();
  const int box = scene.AddBox(2 * half, Iso3::Identity());
  const int capsule = scene.AddCapsule(Vec3(0, 0, 0), Vec3(0, 0, 0.05), 0.01);
  const int points = scene.AddPointSet(4, 0.001);
  EXPECT_NE(scene.layout(), after_mesh);  // an Add changes it
  const std::uint64_t layout = scene.layout();
  scene.Commit();
  for (int i = 0; i < 200; ++i) {
    const double step = i % 4 == 0 ? 0.05 : 1e-3;
    const ObstaclePlacement m0 = scene.Placement(mesh), b0 = scene.Placement(box);
    const ObstaclePlacement c0 = scene.Placement(capsule);
    scene.SetPose(mesh, Turned(m0.pose, rng, step));
    scene.SetPose(box, Turned(b0.pose, rng, step));
    const double r = 0.01 + 0.005 * std::abs(Random(rng, 1).x());
    scene.SetCapsule(capsule, c0.a + Random(rng, step), c0.b + Random(rng, step), r);
    scene.Commit();
    const ObstaclePlacement m1 = scene.Placement(mesh), b1 = scene.Placement(box);
    const ObstaclePlacement c1 = scene.Placement(capsule);

    double moved = 0;
    for (int t = 0; t < tube->num_triangles(); ++t) {
      const Vec3& v = tube->vertex(t, 0);
      moved = std::max(moved, (m1.pose * v - m0.pose * v).norm());
    }
    EXPECT_GE(scene.Displacement(mesh, m0), moved) << i;
    double corner = 0;
    for (int k = 0; k < 8; ++k) {
      const Vec3 c((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(),
                   (k & 4 ? 1 : -1) * half.z());
      corner = std::max(corner, (b1.pose * c - b0.pose * c).norm());
      const Vec3 inside = c.cwiseProduct(Vec3(0.3, -0.7, 0.9));
      EXPECT_LE((b1.pose * inside - b0.pose * inside).norm(), scene.Displacement(box, b0)) << i;
    }
    EXPECT_NEAR(scene.Displacement(box, b0), corner, 1e-9) << i;  // exact at a corner
    for (double x : {0.0, 0.4, 1.0}) {
      const Vec3 n = Random(rng, 1).normalized();
      const Vec3 p0 = c0.a + x * (c0.b - c0.a) + c0.radius * n;
      const Vec3 p1 = c1.a + x * (c1.b - c1.a) + c1.radius * n;
      EXPECT_LE((p1 - p0).norm(), scene.Displacement(capsule, c0)) << i;
    }
    EXPECT_EQ(scene.Displacement(mesh, m1), scene.Displacement(box, b1));  // unmoved: rounding
    EXPECT_LT(scene.Displacement(mesh, m1), 1e-11);
  }
  EXPECT_TRUE(std::isinf(scene.Displacement(points, scene.Placement(points))));
  EXPECT_EQ(scene.layout(), layout);  // setters and commits keep it
}

RobotModel Arm() {
  RobotModel m;
  m.name = "test";
  m.segments.resize(3);
  return m;
}

// The arm standing in the tube (nearly on its axis, where many triangles are about equally
// near), a box and a capsule beside it and a point set, the arm wandering and the obstacles
// dragged now and then: the coherent clearance is the plain search's (both within
// kArcTolerance of the minimum), found by the bounded search whenever something moved (never
// the 1 m fallback but for the point set), and reused when nothing did.
TEST(BodyClearance, CoherentEqualsThePlainSearchAlongAWanderingArm) {
  std::mt19937 rng(32);
  const RobotModel robot = Arm();
  GeometryScene scene;
  scene.AddMesh(Tube(), Iso3::Identity());
  Iso3 box_pose = Iso3::Identity();
  box_pose.translation() = Vec3(0.0, 0.15, 0.25);
  scene.AddBox(Vec3(0.03, 0.03, 0.03), box_pose);
  scene.AddCapsule(Vec3(-0.12, 0, 0.1), Vec3(-0.12, 0, 0.3), 0.01);
  const int points = scene.AddPointSet(20, 0.002);
  std::vector<Vec3> pts;
  for (int k = 0; k < 20; ++k) pts.push_back(Vec3(0.1, -0.1, 0.3) + Random(rng, 0.01));
  scene.SetPoints(points, pts.data(), 20);
  scene.Commit();

  VecQ q = robot.NeutralQ();
  KinematicsWorkspace kin;
  auto scratch = std::make_unique<GeometryScratch>();
  std::vector<BodyClearanceMemo> memo(scene.size());
  int bounded = 0, reused = 0;
  long long allocations = 0;
  for (int c = 0; c < 120; ++c) {
    const bool still = c % 10 == 9;  // a snapshot while paused: nothing moved
    if (!still) {
      for (int j = 0; j < 9; ++j) q[kBaseDof + j] += 2e-4 * Random(rng, 1).x();
      q.head<2>() += Random(rng, 2e-4).head<2>();
      if (c % 7 == 3) {  // the operator drags the tube and the box a little
        scene.SetPose(0, Turned(scene.Placement(0).pose, rng, 5e-4));
        scene.SetPose(1, Turned(scene.Placement(1).pose, rng, 2e-3));
        scene.Commit();
      }
    }
    UpdateKinematics(robot, q, &kin);
    for (int id = 0; id < scene.size(); ++id) {
      GeometryHit plain_pair, pair;
      const double plain = ExactBodyClearance(robot, kin, scene, id, scratch.get(), &plain_pair);
      ClearanceSearch how = ClearanceSearch::kFull;
      const long long before = ThreadAllocationCount();
      const double coherent =
          ExactBodyClearanceCoherent(robot, kin, scene, id, scratch.get(), &memo[id], &how, &pair);
      allocations += ThreadAllocationCount() - before;
      ASSERT_TRUE(std::isfinite(plain)) << id;
      EXPECT_NEAR(coherent, plain, 2 * kArcTolerance) << "cycle " << c << " obstacle " << id;
      // The closest pair comes with the value: its points are that far apart, along its normal.
      EXPECT_EQ(pair.distance, coherent);
      EXPECT_EQ(plain_pair.distance, plain);
      EXPECT_NEAR((pair.obstacle_point - pair.body_point).norm(), std::abs(coherent), 1e-9);
      EXPECT_NEAR(pair.normal.norm(), 1.0, 1e-9);
      EXPECT_NEAR((pair.body_point - pair.obstacle_point).dot(pair.normal), coherent, 1e-9);
      if (c == 0 || id == points) {
        EXPECT_EQ(how, ClearanceSearch::kFull) << c << " " << id;
      } else if (still) {
        EXPECT_EQ(how, ClearanceSearch::kReused) << c << " " << id;
        EXPECT_EQ(coherent, memo[id].value);
        reused += how == ClearanceSearch::kReused;
      } else {
        EXPECT_EQ(how, ClearanceSearch::kBounded) << c << " " << id;
        bounded += how == ClearanceSearch::kBounded;
      }
    }
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(bounded, 250);
  EXPECT_GT(reused, 30);
  // The arm stayed inside the tube, clear of its wall.
  EXPECT_GT(memo[0].value, 0.0);
  EXPECT_LT(memo[0].value, 0.05);
}

// A memo of another scene (or of one rebuilt with other obstacles) is not used.
TEST(BodyClearance, AMemoOfAnotherSceneIsNotUsed) {
  const RobotModel robot = Arm();
  KinematicsWorkspace kin;
  UpdateKinematics(robot, robot.NeutralQ(), &kin);
  auto scratch = std::make_unique<GeometryScratch>();
  GeometryScene near, far;
  Iso3 pose = Iso3::Identity();
  pose.translation() = Vec3(0.05, 0, 0.1);
  near.AddBox(Vec3(0.02, 0.02, 0.02), pose);
  pose.translation() = Vec3(0.25, 0, 0.1);
  far.AddBox(Vec3(0.02, 0.02, 0.02), pose);
  near.Commit();
  far.Commit();
  BodyClearanceMemo memo;
  const double a = ExactBodyClearanceCoherent(robot, kin, near, 0, scratch.get(), &memo);
  ClearanceSearch how = ClearanceSearch::kReused;
  GeometryHit pair;
  const double b =
      ExactBodyClearanceCoherent(robot, kin, far, 0, scratch.get(), &memo, &how, &pair);
  EXPECT_EQ(how, ClearanceSearch::kFull);
  EXPECT_NEAR(a, 0.05 - 0.01 - 0.0134, 1e-9);
  EXPECT_NEAR(b, 0.25 - 0.01 - 0.0134, 1e-9);
  // The pair is the new box's: its face toward the straight arm, the normal back along -x.
  EXPECT_NEAR(pair.obstacle_point.x(), 0.24, 1e-9);
  EXPECT_NEAR(pair.body_point.x(), 0.0134, 1e-9);
  EXPECT_NEAR(pair.normal.x(), -1.0, 1e-9);
}

}  // namespace
}  // namespace tendril
