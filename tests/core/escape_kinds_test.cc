// The local-minimum escape (escape: circulate) around every obstacle kind, not the spheres
// only (docs/CONVENTIONS.md, Planner: Local minimum): the saddle of wholebody_test's trap with
// a box, a capsule, a mesh and a point set in the sphere's place. Without the escape the arm stays
// in front of the obstacle; with it the tip reaches the target without contact. The escape follows
// its obstacle by stable id through the deletion of another and ends with its own.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <vector>

#include "core/alloc/alloc_counter.h"
#include "core/loop/simulation.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"
#include "tests/core/scenario_outcome.h"

namespace tendril {
namespace {

// A closed cube mesh of edge `edge` [m] centred on its frame's origin.
std::shared_ptr<const TriangleMesh> CubeMesh(double edge) {
  std::vector<Vec3> v;
  for (int k = 0; k < 8; ++k) {
    v.emplace_back(k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 4 ? 0.5 : -0.5);
    v.back() *= edge;
  }
  // Two triangles per face, by the corner bits (x = 1, y = 2, z = 4).
  const std::vector<std::array<int, 3>> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                             {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                             {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return std::make_shared<const TriangleMesh>(v, t);
}

enum class Kind { kBox, kCapsule, kMesh, kPointSet };
const char* KindName(Kind k) {
  switch (k) {
    case Kind::kBox:
      return "box";
    case Kind::kCapsule:
      return "capsule";
    case Kind::kMesh:
      return "mesh";
    case Kind::kPointSet:
      return "points";
  }
  return "?";
}

// An obstacle of kind `k` 20 mm across, its frame's origin at `at`.
WorldObstacle Blocker(Kind k, const Vec3& at) {
  WorldObstacle o;
  o.center = at;
  switch (k) {
    case Kind::kBox:
      o.shape = BoxShape{Vec3(0.02, 0.02, 0.02)};
      break;
    case Kind::kCapsule:  // upright, its axis across the tip's height
      o.shape = CapsuleShape{Vec3(0, 0, -0.01), Vec3(0, 0, 0.01), 0.01};
      break;
    case Kind::kMesh:
      o.shape = MeshShape{"", 1, CubeMesh(0.02)};
      break;
    case Kind::kPointSet: {  // a 5 x 5 x 5 grid of 3 mm balls filling a 20 mm cube
      auto points = std::make_shared<std::vector<Vec3>>();
      for (int i = 0; i < 125; ++i) {
        points->emplace_back(Vec3(i % 5, (i / 5) % 5, i / 25) * 0.0035 - Vec3::Constant(0.007));
      }
      o.shape = PointSetShape{0.003, points, ""};
      break;
    }
  }
  return o;
}

// wholebody_test's trap: A1's arm straight up, the target 90 mm sideways at the tip's height
// and the obstacle halfway, so that attraction and the tip's repulsion are collinear.
Scenario Trap(Kind k, EscapeMode escape) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.obstacles.clear();
  sc.sim.duration = 20.0;
  sc.initial_q = sc.robot.NeutralQ();
  const Vec3 tip = TipPosition(sc.robot, sc.initial_q);
  sc.target.position = tip + Vec3(0.09, 0, 0);
  sc.obstacles.push_back(Blocker(k, tip + Vec3(0.045, 0, 0)));
  SetWholeBodyMode(&sc.planner);
  sc.planner.escape = escape;
  sc.planner.mu = 0.25;  // as in wholebody_test's trap
  return sc;
}

class EscapeKinds : public ::testing::TestWithParam<Kind> {};

TEST_P(EscapeKinds, WithoutEscapeTheArmStaysInFrontOfIt) {
  const Outcome o = RunScenario(Trap(GetParam(), EscapeMode::kNone));
  std::printf("%s trap, escape none: events %lld, final error %.4f m, min clearance %.4f m\n",
              KindName(GetParam()), o.local_minimum_events, o.final_error, o.min_clearance);
  EXPECT_GE(o.local_minimum_events, 1);
  EXPECT_GT(o.final_error, 0.03);
  EXPECT_FALSE(o.escaped);
  EXPECT_EQ(o.allocations, 0);
}

TEST_P(EscapeKinds, CirculationReachesTheTargetWithoutContact) {
  const Outcome o = RunScenario(Trap(GetParam(), EscapeMode::kCirculate));
  std::printf("%s trap, circulate: events %lld, final error %.4f m, min clearance %.4f m\n",
              KindName(GetParam()), o.local_minimum_events, o.final_error, o.min_clearance);
  EXPECT_GE(o.local_minimum_events, 1);
  EXPECT_TRUE(o.escaped);
  EXPECT_LT(o.final_error, 0.003);
  EXPECT_GT(o.min_clearance, 0);
  EXPECT_EQ(o.allocations, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryKind, EscapeKinds,
                         ::testing::Values(Kind::kBox, Kind::kCapsule, Kind::kMesh,
                                           Kind::kPointSet),
                         [](const ::testing::TestParamInfo<Kind>& i) {
                           return std::string(KindName(i.param));
                         });

// The box trap with another box far off before the blocking one (scene index 0): the escape
// goes on when that one is deleted (its obstacle moves to index 0) and ends when its own is.
TEST(EscapeKinds, TheEscapeFollowsItsBoxByIdAndEndsWhenItIsDeleted) {
  Scenario sc = Trap(Kind::kBox, EscapeMode::kCirculate);
  sc.obstacles.insert(sc.obstacles.begin(), Blocker(Kind::kBox, Vec3(0.5, 0.5, 0.1)));
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  const int far_id = sim.world().obstacles()[0].id;
  const int box_id = sim.world().obstacles()[1].id;
  long long c = 0;
  for (; c < sim.TotalCycles() && !sim.planner_output().escaping; ++c) sim.Step();
  ASSERT_TRUE(sim.planner_output().escaping) << "no escape started";
  EXPECT_TRUE(sim.planner_memory().escape_in_scene);
  EXPECT_EQ(sim.planner_memory().escape_id, box_id);
  EXPECT_EQ(sim.planner_memory().escape_obstacle, 1);

  sim.world().Remove(sim.world().IndexOf(far_id));
  for (int k = 0; k < 50; ++k) sim.Step();
  EXPECT_TRUE(sim.planner_output().escaping) << "the escape lost its box with the other one";
  EXPECT_EQ(sim.planner_memory().escape_obstacle, 0);
  EXPECT_EQ(sim.planner_memory().escape_id, box_id);

  sim.world().Remove(sim.world().IndexOf(box_id));
  sim.Step();
  EXPECT_FALSE(sim.planner_output().escaping);
  EXPECT_EQ(sim.planner_memory().escape_obstacle, -1);
  for (int k = 0; k < 100; ++k) {
    sim.Step();
    EXPECT_FALSE(sim.planner_output().escaping);  // nothing left to circulate
  }
}

}  // namespace
}  // namespace tendril
