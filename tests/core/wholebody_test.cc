// Whole-body safety: surface distances, closest-point PSPs, slowdown and the
// local-minimum escape, against the paper's mode on the paper-sim arm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/alloc/alloc_counter.h"
#include "core/loop/simulation.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"
#include "tests/core/scenario_outcome.h"

namespace tendril {
namespace {

// The whole-body mode of wholebody-demo.yaml, optionally with another escape.
void WholeBodyMode(PlannerParams* p, EscapeMode escape = EscapeMode::kCirculate) {
  SetWholeBodyMode(p);
  p->escape = escape;
}

// A1's arm and initial state with the obstacles and target replaced.
Scenario BaseScenario(double duration) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.obstacles.clear();
  sc.sim.duration = duration;
  return sc;
}

Vec3 InitialTip(const Scenario& sc) { return TipPosition(sc.robot, sc.initial_q); }

// `sc` run in the paper's mode and in the whole-body mode, with the clearances printed.
std::pair<Outcome, Outcome> BothModes(Scenario* sc, const char* what) {
  SetPaperMode(&sc->planner);
  const Outcome paper = RunScenario(*sc);
  WholeBodyMode(&sc->planner);
  const Outcome whole = RunScenario(*sc);
  std::printf("%s: min clearance paper %.4f m, whole-body %.4f m\n", what, paper.min_clearance,
              whole.min_clearance);
  return {paper, whole};
}

// An obstacle moving along +y across the middle segment at xi = 0.5, between the fixed PSPs
// at xi = 1/3 and 2/3, its centre passing `offset` from the backbone.
Scenario CrossingMiddleSegment(double offset) {
  Scenario sc = BaseScenario(12.0);
  KinematicsWorkspace kin;
  UpdateKinematics(sc.robot, sc.initial_q, &kin);
  const Vec3 mid = PointPosition(kin, 1, 0.5);
  WorldObstacle ob;
  ob.shape = SphereShape{0.01, ""};
  ob.center = mid + Vec3(offset, -0.06, 0);
  ob.velocity = Vec3(0, 0.01, 0);
  sc.obstacles.push_back(ob);
  sc.target.position = InitialTip(sc);
  return sc;
}

TEST(WholeBody, ObstacleBetweenFixedPspsReachesTheSurfaceInPaperMode) {
  Scenario sc = CrossingMiddleSegment(0.016);
  const auto [paper, whole] = BothModes(&sc, "crossing middle segment");
  EXPECT_LT(paper.min_clearance, 0);  // the documented limitation of fixed backbone PSPs
  EXPECT_GT(whole.min_clearance, 0);
  EXPECT_EQ(whole.allocations, 0);
}

TEST(WholeBody, HeadOnApproachToTheTipMakesNoContact) {
  Scenario sc = BaseScenario(15.0);
  const Vec3 tip = InitialTip(sc);
  sc.target.position = tip;
  WorldObstacle ob;
  ob.shape = SphereShape{0.01, ""};
  ob.center = tip + Vec3(0.08, 0, 0);
  ob.velocity = Vec3(-0.01, 0, 0);  // straight at the tip
  sc.obstacles.push_back(ob);
  const auto [paper, whole] = BothModes(&sc, "head-on to the tip");
  EXPECT_GT(whole.min_clearance, 0);
  EXPECT_EQ(whole.allocations, 0);
}

TEST(WholeBody, ObstacleSweepingTheBaseSegmentMakesNoContact) {
  Scenario sc = BaseScenario(16.0);
  sc.target.position = InitialTip(sc);
  KinematicsWorkspace kin;
  UpdateKinematics(sc.robot, sc.initial_q, &kin);
  WorldObstacle ob;
  ob.shape = SphereShape{0.01, ""};
  ob.center = PointPosition(kin, 0, 0.45) + Vec3(0.016, -0.08, 0);
  ob.velocity = Vec3(0, 0.01, 0);
  sc.obstacles.push_back(ob);
  const auto [paper, whole] = BothModes(&sc, "sweeping the base segment");
  EXPECT_GT(whole.min_clearance, 0);
  EXPECT_EQ(whole.allocations, 0);
}

// One planning cycle with an obstacle on the +x side of the tip at surface clearance `gap`
// and the target `dir` * 5 cm from the tip; returns the commanded tip velocity.
Vec3 CommandedTipVelocity(const Scenario& sc, double gap, const Vec3& dir, double* scale) {
  const Vec3 tip = InitialTip(sc);
  const double body = sc.robot.segments.back().body_radius;
  Obstacle ob;
  ob.radius = 0.01;
  ob.center = tip + Vec3(gap + body + ob.radius, 0, 0);
  PlannerWorkspace ws(sc.robot, 4);
  PlannerInput in;
  in.q = &sc.initial_q;
  in.tip_measured = tip;
  in.target = tip + 0.05 * dir;
  in.obstacles = &ob;
  in.num_obstacles = 1;
  PlanStep(sc.robot, sc.planner, in, &ws);
  *scale = ws.out.slowdown_scale;
  Jac3 Je;
  PointJacobian(sc.robot, ws.kin, sc.robot.num_segments() - 1, 1.0, nullptr, &Je);
  return Je * (ws.out.qdot - ws.out.qdot_limit);
}

TEST(WholeBody, SlowdownScalesTheApproachWithClearanceAndNeverTheRetreat) {
  Scenario sc = BaseScenario(1.0);
  WholeBodyMode(&sc.planner);
  sc.planner.eta = 0;  // the attractive term alone
  sc.planner.slowdown_clearance = 0.02;
  sc.planner.slowdown_min_scale = 0.1;
  double prev_speed = 1e9, scale = 0;
  for (double gap : {0.03, 0.02, 0.015, 0.01, 0.005, 0.001}) {
    const double toward = CommandedTipVelocity(sc, gap, Vec3::UnitX(), &scale).x();
    EXPECT_GT(toward, 0);
    EXPECT_LE(toward, prev_speed * (1 + 1e-9)) << "gap " << gap;
    if (gap >= 0.02) {
      EXPECT_DOUBLE_EQ(scale, 1.0);
    } else {
      EXPECT_LT(toward, prev_speed) << "gap " << gap;
    }
    prev_speed = toward;
  }
  EXPECT_NEAR(scale, 0.1 + 0.9 * 0.001 / 0.02, 1e-3);
  // Moving away (and sideways) is not slowed at any clearance.
  sc.planner.slowdown_clearance = 0;
  const Vec3 free_away = CommandedTipVelocity(sc, 0.002, -Vec3::UnitX(), &scale);
  const Vec3 free_side = CommandedTipVelocity(sc, 0.002, Vec3::UnitY(), &scale);
  sc.planner.slowdown_clearance = 0.02;
  const Vec3 away = CommandedTipVelocity(sc, 0.002, -Vec3::UnitX(), &scale);
  EXPECT_DOUBLE_EQ(scale, 1.0);
  EXPECT_NEAR((away - free_away).norm(), 0, 1e-12);
  // Sideways the tip itself does not approach; only body points' small approach components
  // may slow it a little.
  const Vec3 side = CommandedTipVelocity(sc, 0.002, Vec3::UnitY(), &scale);
  std::printf("slowdown sideways at 2 mm: scale %.3f, speed %.4f of %.4f m/s\n", scale, side.norm(),
              free_side.norm());
  EXPECT_GT(scale, 0.8);
}

// The target straight behind an obstacle on the tip's line of approach: the arm straight up,
// the tip moving sideways at its own height, the obstacle between (a saddle of the field:
// attraction and the tip's repulsion are collinear and every point is in one plane).
Scenario Trap(EscapeMode escape) {
  Scenario sc = BaseScenario(20.0);
  sc.initial_q = sc.robot.NeutralQ();
  const Vec3 tip = InitialTip(sc);
  sc.target.position = tip + Vec3(0.09, 0, 0);
  WorldObstacle ob;
  ob.shape = SphereShape{0.01, ""};
  ob.center = tip + Vec3(0.045, 0, 0);
  sc.obstacles.push_back(ob);
  WholeBodyMode(&sc.planner, escape);
  // B's limit-field weight for this arm (see b-moving-target.yaml): with A1's mu = 2.5 the
  // limit field alone holds the tip centimetres short of a target this far away.
  sc.planner.mu = 0.25;
  return sc;
}

TEST(WholeBody, TrapIsReportedAsALocalMinimumWithoutEscape) {
  const Outcome o = RunScenario(Trap(EscapeMode::kNone));
  std::printf("trap, escape none: events %lld, final error %.4f m, min clearance %.4f m\n",
              o.local_minimum_events, o.final_error, o.min_clearance);
  EXPECT_GE(o.local_minimum_events, 1);
  EXPECT_GT(o.final_error, 0.03);  // stuck in front of the obstacle
  EXPECT_FALSE(o.escaped);
  EXPECT_EQ(o.allocations, 0);
}

TEST(WholeBody, CirculationEscapesTheTrapWithoutContact) {
  const Outcome o = RunScenario(Trap(EscapeMode::kCirculate));
  std::printf("trap, circulate: events %lld, final error %.4f m, min clearance %.4f m\n",
              o.local_minimum_events, o.final_error, o.min_clearance);
  EXPECT_GE(o.local_minimum_events, 1);
  EXPECT_TRUE(o.escaped);
  EXPECT_LT(o.final_error, 0.003);
  EXPECT_GT(o.min_clearance, 0);
  EXPECT_EQ(o.allocations, 0);
}

TEST(WholeBody, ShippedScenariosStateTheirMode) {
  const Scenario demo = LoadScenario("wholebody-demo");
  EXPECT_EQ(demo.planner.distance_from, DistanceFrom::kSurface);
  EXPECT_EQ(demo.planner.psp_mode, PspMode::kClosest);
  EXPECT_GT(demo.planner.slowdown_clearance, 0);
  // The GUI's default scenario follows the global guide as the reach benchmark's guided mode.
  EXPECT_EQ(demo.planner.escape, EscapeMode::kNone);
  EXPECT_EQ(demo.planner.guide, GuideMode::kGlobal);
  EXPECT_EQ(demo.planner.limit_nullspace_below, 0.8);
  for (const char* name :
       {"a1-moving-obstacles", "a2-base-obstacle", "b-moving-target", "e-prototype-line"}) {
    const Scenario sc = LoadScenario(name);
    EXPECT_EQ(sc.planner.guide, GuideMode::kNone) << name;
    EXPECT_EQ(sc.planner.distance_from, DistanceFrom::kBackbone) << name;
    EXPECT_EQ(sc.planner.psp_mode, PspMode::kFixed) << name;
    EXPECT_EQ(sc.planner.slowdown_clearance, 0) << name;
    EXPECT_EQ(sc.planner.escape, EscapeMode::kNone) << name;
  }
}

}  // namespace
}  // namespace tendril
