// The global guide in the loop (docs/CONVENTIONS.md, Global guide: in the loop): PlanStep with
// `guide: none` unchanged, the planner keys, a trap the reactive planner does not solve and the
// guided one does, a replan after an obstacle is moved onto the path, a no-path state and
// determinism of a headless run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "core/base/config_error.h"
#include "core/guide/reach_task.h"
#include "core/loop/guide_clearance.h"
#include "core/loop/reach_run.h"
#include "core/loop/simulation.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

TEST(GuideLoop, GuideNoneIgnoresTheCarrot) {
  Scenario sc = LoadScenario("wholebody-demo");
  sc.planner.guide = GuideMode::kNone;
  PlannerWorkspace a(sc.robot, 4), b(sc.robot, 4);
  const Obstacle ob{Vec3(0.03, 0.01, 0.3), 0.01};
  PlannerInput in;
  in.q = &sc.initial_q;
  in.tip_measured = TipPosition(sc.robot, sc.initial_q);
  in.target = in.tip_measured + Vec3(0.05, 0, 0);
  in.obstacles = &ob;
  in.num_obstacles = 1;
  PlanStep(sc.robot, sc.planner, in, &a);
  GuideCarrot carrot;
  carrot.tip = in.tip_measured + Vec3(0, 0.05, 0);
  carrot.q = sc.initial_q;
  in.guide = &carrot;
  PlanStep(sc.robot, sc.planner, in, &b);
  EXPECT_EQ(std::memcmp(a.out.qdot.data(), b.out.qdot.data(), sizeof(double) * a.out.qdot.size()),
            0);
  PlannerParams guided = sc.planner;
  guided.guide = GuideMode::kGlobal;
  PlanStep(sc.robot, guided, in, &b);
  // The tip is pulled toward the carrot (+y), not the target (+x).
  EXPECT_GT(b.out.v_att.y(), 0.1);
  EXPECT_NEAR(b.out.v_att.x(), 0, 1e-12);
}

// The final approach (docs/CONVENTIONS.md, Global guide: in the planner): at the path's end, near
// the target, the body's pull toward the goal configuration keeps the part that moves the tip;
// elsewhere, and when the path's goal is no longer at the target, it stays in the null space.
TEST(GuideLoop, FinalApproachPullsTheBodyInFullOnlyNearAGoalAtTheTarget) {
  const Scenario sc = LoadScenario("wholebody-demo");
  const RobotModel& model = sc.robot;
  const VecQ& q = sc.initial_q;
  KinematicsWorkspace kin;
  UpdateKinematics(model, q, &kin);
  Jac3 Je;
  Vec3 tip;
  PointJacobian(model, kin, model.num_segments() - 1, 1.0, &tip, &Je);
  for (int i = 0; i < kBaseDof; ++i) {
    if (model.base_locked[i]) Je.col(i).setZero();
  }
  GuideCarrot carrot;
  carrot.q = q;
  carrot.q[TendonIndex(0, 0)] += 0.002;  // a goal configuration a little away
  carrot.tip = tip + Vec3(0.002, 0, 0);  // the target
  carrot.goal_tip = carrot.tip;
  Vec3 v_att;
  VecQ q_att(model.dof()), tmp(model.dof());
  auto tip_motion = [&] {  // of the attraction, less eq. 7's own part
    GuidedAttraction(model, sc.planner, q, tip, carrot, Je, &v_att, &q_att, &tmp);
    return (Je * q_att - v_att).norm();
  };
  const double body_pull_at_tip = (Je * (sc.planner.guide_gain * (carrot.q - q))).norm();
  ASSERT_GT(body_pull_at_tip, 1e-3);
  carrot.at_end = false;  // following: the body's pull does not move the tip
  EXPECT_LT(tip_motion(), 1e-2 * body_pull_at_tip);
  carrot.at_end = true;  // the final approach: it does, in full
  EXPECT_DOUBLE_EQ(FinalApproachWeight(tip, carrot), 1.0);
  EXPECT_GT(tip_motion(), 0.9 * body_pull_at_tip);
  carrot.goal_tip = carrot.tip + Vec3(0, 0.005, 0);  // the target moved since the plan
  EXPECT_EQ(FinalApproachWeight(tip, carrot), 0.0);
  EXPECT_LT(tip_motion(), 1e-2 * body_pull_at_tip);
  carrot.goal_tip = carrot.tip;
  carrot.tip = tip + Vec3(0.03, 0, 0);  // still 3 cm to go
  carrot.goal_tip = carrot.tip;
  EXPECT_EQ(FinalApproachWeight(tip, carrot), 0.0);
  carrot.tip = tip + Vec3(0.015, 0, 0);  // halfway into the fade
  carrot.goal_tip = carrot.tip;
  EXPECT_NEAR(FinalApproachWeight(tip, carrot), 0.5, 1e-9);
}

TEST(GuideLoop, GuideKeysRoundTripAndOldFilesStayTheSame) {
  PlannerParams p;
  EXPECT_EQ(PlannerParamsToYaml(p).find("guide"), std::string::npos);
  p.guide = GuideMode::kGlobal;
  p.guide_lookahead = 0.03;
  p.guide_iterations = 1234;
  const std::string yaml = PlannerParamsToYaml(p);
  EXPECT_NE(yaml.find("guide: global"), std::string::npos) << yaml;
  const PlannerParams back = PlannerParamsFromYaml(yaml, "test");
  EXPECT_EQ(back.guide, GuideMode::kGlobal);
  EXPECT_EQ(back.guide_lookahead, 0.03);
  EXPECT_EQ(back.guide_iterations, 1234);
  EXPECT_EQ(DescribeParamChanges(PlannerParams(), p),
            "guide none -> global, guide_lookahead 0.02 -> 0.03, guide_iterations 4000 -> 1234");
  EXPECT_THROW(PlannerParamsFromYaml("{guide: globl}", "test"), ConfigError);
}

// Reach-benchmark tasks (seed 1 of `tendril bench --reach`: 1000000 + k) with known outcomes:
// whole-body mode alone stalls on kTrapTask; kReplanTask has a long path.
constexpr std::uint64_t kTrapTask = 1000003;
constexpr std::uint64_t kReplanTask = 1000002;

// Task `seed` of the reach benchmark in mode `m`, `duration` s.
Scenario Task(std::uint64_t seed, ReachMode m, double duration = 20.0) {
  const Scenario base = ReachBaseScenario();
  Scenario sc =
      ReachTaskScenario(base, GenerateReachTask(base.robot, base.planner, base.initial_q, seed));
  SetReachMode(m, &sc.planner);
  sc.sim.duration = duration;
  return sc;
}

// Steps `sim` until `done` or the end; false at the end.
template <typename F>
bool StepUntil(Simulation* sim, F done) {
  for (long long c = sim->cycle(); c < sim->TotalCycles(); ++c) {
    sim->Step();
    if (done()) return true;
  }
  return false;
}

TEST(GuideLoop, TrapTheReactivePlannerDoesNotSolveTheGuidedOneDoes) {
  const ReachOutcome reactive = RunReach(Task(kTrapTask, ReachMode::kWholeBody));
  const ReachOutcome guided = RunReach(Task(kTrapTask, ReachMode::kGuided));
  std::printf(
      "trap: reactive final error %.1f mm (contact %d), guided %.1f mm in %.1f s (%d plans)\n",
      reactive.final_error * 1e3, reactive.contact, guided.final_error * 1e3, guided.time_to_reach,
      guided.plans);
  EXPECT_FALSE(reactive.reached);
  EXPECT_TRUE(guided.reached);
  EXPECT_FALSE(guided.contact);
  EXPECT_GT(guided.min_clearance, 0.0);
}

// The no-path message names the obstacle by the world's order (as the GUI and the scenario file
// list them), also when a box comes before the sphere that holds the target: SceneClearance
// counts the spheres first, and its index is mapped back.
TEST(GuideLoop, NoPathNamesTheObstacleInTheWorldsOrder) {
  Scenario sc = ReachBaseScenario();
  SetReachMode(ReachMode::kGuided, &sc.planner);
  const Vec3 target = sc.target.position + Vec3(0.04, 0.0, -0.01);
  sc.target.position = target;
  const WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3::Constant(0.02)}, Vec3(0.1, 0.1, 0.1));
  sc.obstacles = {box, WorldObstacle::Sphere(Vec3(-0.1, 0.1, 0.1), 0.01), box,
                  WorldObstacle::Sphere(target, 0.01)};
  sc.obstacles[2].center = Vec3(0.1, -0.1, 0.1);
  World world(sc);
  world.Advance(0);
  ASSERT_NE(world.scene(), nullptr);
  const std::unique_ptr<ClearanceField> field = MakeClearanceField(sc.robot, world);
  int nearest = -1;
  EXPECT_LT(field->PointClearance(target, &nearest), 0.0);
  EXPECT_EQ(nearest, 3);
  EXPECT_LT(field->PointClearance(Vec3(0.1, -0.1, 0.1), &nearest), 0.0);
  EXPECT_EQ(nearest, 2);  // the second box
  const GuidePath p =
      PlanGuidePath(sc.robot, sc.planner, GuideParams(), sc.initial_q, target, *field);
  EXPECT_EQ(p.status, GuideStatus::kTargetInObstacle);
  EXPECT_EQ(p.obstacle, 3);
  EXPECT_EQ(p.message, "no path: target inside obstacle 4");
}

// Task 63 of seed 1 (1000063), one of the reach benchmark's five near misses before the final
// approach: an obstacle within rho0 of the body at the goal balanced eq. 7's attraction 6.6 mm
// short of the target. The goal configuration's full pull holds the tip at the target.
TEST(GuideLoop, FinalApproachReachesATargetWithAnObstacleNearTheGoal) {
  const ReachOutcome guided = RunReach(Task(1000063, ReachMode::kGuided));
  std::printf("near miss 63: guided %.2f mm, clearance %.1f mm, %d plans\n",
              guided.final_error * 1e3, guided.min_clearance * 1e3, guided.plans);
  EXPECT_TRUE(guided.reached);
  EXPECT_LT(guided.final_error, 0.003);
  EXPECT_FALSE(guided.contact);
}

// A task's obstacles as boxes around their spheres (cubes whose inscribed sphere is
// the sphere).
void MakeBoxes(Scenario* sc) {
  for (WorldObstacle& o : sc->obstacles) {
    o.shape = BoxShape{Vec3::Constant(2 * std::get<SphereShape>(o.shape).radius)};
  }
}

// The guide sees every obstacle kind: the trap's spheres as boxes around them (cubes whose
// inscribed sphere is the sphere: larger, with corners) are planned around, without contact.
TEST(GuideLoop, TheGuidePlansAroundBoxesAsAroundSpheres) {
  Scenario sc = Task(kTrapTask, ReachMode::kGuided);
  ASSERT_FALSE(sc.obstacles.empty());
  MakeBoxes(&sc);
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  ASSERT_NE(sim.world().scene(), nullptr);
  const std::unique_ptr<ClearanceField> field = MakeClearanceField(sc.robot, sim.world());
  EXPECT_EQ(field->num_obstacles(), static_cast<int>(sc.obstacles.size()));
  const ReachOutcome guided = RunReach(sc);
  std::printf("trap with boxes: guided %.1f mm, clearance %.1f mm, %d plans\n",
              guided.final_error * 1e3, guided.min_clearance * 1e3, guided.plans);
  EXPECT_TRUE(guided.reached);
  EXPECT_FALSE(guided.contact);
  EXPECT_GT(guided.min_clearance, 0.0);
}

// An obstacle (a sphere, or a box) moved onto the path makes the guide replan around it.
void ReplansWhenMovedOntoThePath(bool boxes) {
  Scenario sc = Task(kReplanTask, ReachMode::kGuided, 10.0);
  if (boxes) MakeBoxes(&sc);
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  ASSERT_TRUE(StepUntil(&sim, [&] { return sim.guide_path() != nullptr; }));
  const std::shared_ptr<const GuidePath> first = sim.guide_path();
  EXPECT_EQ(sim.guide_replan_reason(), GuideReplanReason::kNone);
  // An obstacle onto the tip's way, halfway along the path, away from the arm and the target.
  const Vec3 tip = sim.reading().tip;
  int k = static_cast<int>(first->tip_curve.size()) / 2;
  for (; k < static_cast<int>(first->tip_curve.size()); ++k) {
    const Vec3& p = first->tip_curve[k];
    if ((p - tip).norm() > 0.03 && (p - sim.target()).norm() > 0.03) break;
  }
  ASSERT_LT(k, static_cast<int>(first->tip_curve.size()));
  sim.world().Move(0, first->tip_curve[k], sim.time());
  bool saw_reason = false;
  ASSERT_TRUE(StepUntil(&sim, [&] {
    saw_reason |= sim.guide_replan_reason() == GuideReplanReason::kObstacleOnPath;
    return sim.guide_path() != first;
  }));
  EXPECT_TRUE(saw_reason);
  EXPECT_GE(sim.guide_stats().replans, 1);
  const std::vector<GuideEvent>& ev = sim.guide_events();
  EXPECT_TRUE(std::any_of(ev.begin(), ev.end(), [](const GuideEvent& e) {
    return e.kind == EventKind::kGuidePlan && e.detail.rfind("obstacle-on-path", 0) == 0;
  }));
  // The new path is clear of the moved obstacle.
  const std::unique_ptr<ClearanceField> field = MakeClearanceField(sc.robot, sim.world());
  for (const VecQ& q : sim.guide_path()->waypoints)
    EXPECT_GE(field->Clearance(q), 0.5 * sc.planner.guide_margin);
  StepUntil(&sim, [] { return false; });
  EXPECT_EQ(sim.metrics().collision_cycles, 0);
}

TEST(GuideLoop, ReplansWhenAnObstacleIsMovedOntoThePath) { ReplansWhenMovedOntoThePath(false); }

TEST(GuideLoop, ReplansWhenABoxIsMovedOntoThePath) { ReplansWhenMovedOntoThePath(true); }

TEST(GuideLoop, TargetInsideAnObstacleIsANoPathEventAndTheArmStaysClear) {
  Scenario sc = ReachBaseScenario();
  SetReachMode(ReachMode::kGuided, &sc.planner);
  sc.sim.duration = 3.0;
  const Vec3 target = sc.target.position + Vec3(0.04, 0.0, -0.01);
  sc.target.position = target;
  sc.obstacles.push_back(WorldObstacle::Sphere(Vec3(0.1, 0.1, 0.1), 0.01));
  sc.obstacles.push_back(WorldObstacle::Sphere(target, 0.01));
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  StepUntil(&sim, [] { return false; });
  ASSERT_FALSE(sim.guide_events().empty());
  EXPECT_EQ(sim.guide_events().front().kind, EventKind::kGuideNoPath);
  EXPECT_EQ(sim.guide_events().front().detail, "no path: target inside obstacle 2");
  EXPECT_EQ(sim.guide_path(), nullptr);
  EXPECT_GE(sim.guide_stats().failures, 1);
  EXPECT_EQ(sim.guide_replan_reason(), GuideReplanReason::kNoPath);
  EXPECT_EQ(sim.metrics().collision_cycles, 0);
}

TEST(GuideLoop, SameSeedSameFinalStateBitForBit) {
  const Scenario sc = Task(kReplanTask, ReachMode::kGuided, 3.0);
  VecQ q[2];
  int plans[2] = {0, 0};
  for (int run = 0; run < 2; ++run) {
    Simulation sim(sc);
    std::string error;
    ASSERT_TRUE(sim.Start(&error)) << error;
    StepUntil(&sim, [] { return false; });
    q[run] = sim.reading().q;
    plans[run] = sim.guide_stats().plans;
  }
  EXPECT_GE(plans[0], 1);
  EXPECT_EQ(plans[0], plans[1]);
  EXPECT_EQ(std::memcmp(q[0].data(), q[1].data(), sizeof(double) * q[0].size()), 0);
}

}  // namespace
}  // namespace tendril
