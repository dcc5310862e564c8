// The global guide (docs/CONVENTIONS.md, Global guide) on the paper-sim arm: the motion bound
// and the clearance it relies on, the certified motion check, goal configurations, planned
// paths checked by brute force, the reasons for no path, determinism, the path follower and
// the reach-task generator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/guide/clearance.h"
#include "core/guide/global_guide.h"
#include "core/guide/motion_check.h"
#include "core/guide/path_follower.h"
#include "core/guide/planning_space.h"
#include "core/guide/reach_task.h"
#include "core/loop/run_metrics.h"
#include "core/model/kinematics.h"

namespace tendril {
namespace {

class GuideTest : public ::testing::Test {
 protected:
  GuideTest() : model_(LoadRobotModel("paper-sim")), start_(model_.NeutralQ()) {}

  // A configuration drawn uniformly from the planning box of `space`.
  VecQ RandomQ(const PlanningSpace& space, std::uint64_t* rng) const {
    VecQ q = space.reference();
    for (int k = 0; k < space.num_free(); ++k)
      q[space.free_index(k)] =
          space.lower(k) + UniformUnit(rng) * (space.upper(k) - space.lower(k));
    return q;
  }

  // Smallest surface clearance by run_metrics' dense sampling (40 points per segment), which
  // never under-estimates the exact one.
  double DenseClearance(const VecQ& q, const std::vector<Obstacle>& obstacles) const {
    KinematicsWorkspace kin;
    UpdateKinematics(model_, q, &kin);
    double c = kNoObstacleClearance;
    for (const Obstacle& ob : obstacles)
      c = std::min(c, BodyObstacleDistance(model_, kin, ob).surface);
    return c;
  }

  // The smallest dense clearance over every waypoint and every motion between them, sampled so
  // that no body point moves more than 0.2 mm between samples.
  double PathClearance(const PlanningSpace& space, const std::vector<VecQ>& wp,
                       const std::vector<Obstacle>& obstacles) const {
    double c = DenseClearance(wp.front(), obstacles);
    for (size_t i = 0; i + 1 < wp.size(); ++i) {
      const int n =
          std::max(1, static_cast<int>(std::ceil(space.MotionBound(wp[i], wp[i + 1]) / 2e-4)));
      for (int k = 1; k <= n; ++k)
        c = std::min(c, DenseClearance(wp[i] + (double(k) / n) * (wp[i + 1] - wp[i]), obstacles));
    }
    return c;
  }

  double MaxPointDistance(const VecQ& a, const VecQ& b) const {
    KinematicsWorkspace ka, kb;
    UpdateKinematics(model_, a, &ka);
    UpdateKinematics(model_, b, &kb);
    double m = 0;
    for (int s = 0; s < model_.num_segments(); ++s)
      for (int k = 0; k <= 40; ++k)
        m = std::max(m, (PointPosition(ka, s, k / 40.0) - PointPosition(kb, s, k / 40.0)).norm());
    return m;
  }

  RobotModel model_;
  PlannerParams planner_;
  VecQ start_;
};

TEST_F(GuideTest, MotionBoundHoldsForEveryBodyPoint) {
  const PlanningSpace space(model_, planner_, start_);
  std::uint64_t rng = 7;
  double tightest = 0;  // largest actual / bound seen
  for (int trial = 0; trial < 400; ++trial) {
    const VecQ a = RandomQ(space, &rng);
    VecQ b = RandomQ(space, &rng);
    if (trial % 2) b = a + 1e-3 * (b - a);  // small moves, where the Jacobian's norm matters
    const double bound = space.MotionBound(a, b);
    const double actual = MaxPointDistance(a, b);
    ASSERT_LE(actual, bound * (1 + 1e-9)) << "trial " << trial;
    tightest = std::max(tightest, actual / bound);
  }
  // A bound that is not absurdly loose: within a factor of 20 of what the arm can do.
  EXPECT_GT(tightest, 0.05);
  std::printf(
      "motion bound: tightest actual/bound %.3f; bounds base %.2f, %.2f m/rad, tendons "
      "%.1f %.1f %.1f m/m\n",
      tightest, space.group_bound(0), space.group_bound(1), space.group_bound(2),
      space.group_bound(3), space.group_bound(4));
}

TEST_F(GuideTest, LockedBaseIsNotPlanned) {
  RobotModel locked = model_;
  locked.base_locked = {true, true, true, true, true, true};
  const PlanningSpace space(locked, planner_, start_);
  EXPECT_EQ(space.num_free(), 9);
  for (int i = 0; i < kBaseDof; ++i) EXPECT_EQ(space.weights()[i], 0.0);
  // Tendon bounds are the strain limits (1 +- zeta) L.
  EXPECT_DOUBLE_EQ(space.lower(0), 0.12 * 0.7);
  EXPECT_DOUBLE_EQ(space.upper(0), 0.12 * 1.3);
}

TEST_F(GuideTest, SphereClearanceIsExactBodyDistance) {
  const PlanningSpace space(model_, planner_, start_);
  std::uint64_t rng = 11;
  for (int trial = 0; trial < 300; ++trial) {
    const VecQ q = RandomQ(space, &rng);
    std::vector<Obstacle> obs(3);
    for (Obstacle& ob : obs) {
      ob.center = Vec3(UniformUnit(&rng) - 0.5, UniformUnit(&rng) - 0.5, UniformUnit(&rng)) * 0.4;
      ob.radius = 0.005 + 0.02 * UniformUnit(&rng);
    }
    const SphereClearance field(model_, obs);
    const double exact = field.Clearance(q);
    const double dense = DenseClearance(q, obs);
    ASSERT_LE(exact, dense + 1e-12) << trial;  // never over-estimates
    ASSERT_GT(exact, dense - 1e-4) << trial;   // and is the dense one refined
  }
}

TEST_F(GuideTest, MotionCheckAcceptsOnlyClearMotions) {
  const PlanningSpace space(model_, planner_, start_);
  std::uint64_t rng = 3;
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const VecQ a = RandomQ(space, &rng);
    const VecQ b = a + 0.2 * (RandomQ(space, &rng) - a);
    // An obstacle near the body halfway.
    KinematicsWorkspace kin;
    UpdateKinematics(model_, 0.5 * (a + b), &kin);
    Obstacle ob;
    ob.center =
        PointPosition(kin, trial % 3, 0.5) + Vec3(0.02, 0.02, 0) * (0.5 + UniformUnit(&rng));
    const SphereClearance field(model_, {ob});
    const MotionCheckResult r = CheckMotion(space, field, a, b, 0.005, 0.0005);
    const int n = static_cast<int>(std::ceil(space.MotionBound(a, b) / 2e-4));
    double c = 1e9;
    for (int k = 0; k <= n; ++k) {
      const double t = double(k) / n;
      if (t > r.last_valid) break;
      c = std::min(c, DenseClearance(a + t * (b - a), {ob}));
    }
    if (r.last_valid > 0) {
      EXPECT_GE(c, 0.005) << trial;  // the certified prefix is clear
    }
    r.valid ? ++accepted : ++refused;
  }
  EXPECT_GT(accepted, 5);
  EXPECT_GT(refused, 5);
}

TEST_F(GuideTest, GoalConfigurationsPutTheTipOnTheTarget) {
  const PlanningSpace space(model_, planner_, start_);
  const ReachTask task = GenerateReachTask(model_, planner_, start_, 5);
  const SphereClearance field(model_, task.obstacles);
  GoalSamplingOptions opt;
  const GoalSamplingResult goals =
      SampleGoalConfigurations(model_, space, field, task.target, start_, opt);
  ASSERT_GE(goals.goals.size(), 2u);
  for (const VecQ& g : goals.goals) {
    EXPECT_LE((TipPosition(model_, g) - task.target).norm(), opt.ik.tolerance);
    EXPECT_GE(DenseClearance(g, task.obstacles), opt.margin);
    EXPECT_TRUE(space.Contains(g));
  }
}

// Every path of a few generated tasks, checked by brute force.
TEST_F(GuideTest, PlannedPathsAreClearByTheMarginEverywhere) {
  GuideParams params;
  params.time_budget = 5;  // not a timing test: give the search all it needs
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const ReachTask task = GenerateReachTask(model_, planner_, start_, seed);
    const SphereClearance field(model_, task.obstacles);
    const GuidePath path = PlanGuidePath(model_, planner_, params, start_, task.target, field);
    if (!path.found()) {
      std::printf("task %llu: %s\n", static_cast<unsigned long long>(seed), path.message.c_str());
      continue;
    }
    ++found;
    const PlanningSpace space(model_, planner_, start_);
    ASSERT_EQ(path.waypoints.size(), path.tip_curve.size());
    EXPECT_EQ(path.waypoints.front(), start_);
    EXPECT_LE((TipPosition(model_, path.waypoints.back()) - task.target).norm(), 1e-3 + 1e-9);
    for (const VecQ& q : path.waypoints) EXPECT_TRUE(space.Contains(q));
    EXPECT_GE(PathClearance(space, path.waypoints, task.obstacles), params.margin - 1e-12)
        << "task " << seed;
  }
  EXPECT_GE(found, 5);
}

// The straight line in q from the start to any goal configuration runs through the obstacle;
// the guide goes round it.
TEST_F(GuideTest, SolvesATrapThatNoStraightLineSolves) {
  // Goal: segment 1 bent to +x, the others straight; the obstacle sits where the body passes
  // when the arm sweeps straight there, 12+ mm clear of start and goal.
  VecQ goal = start_;
  goal.segment(TendonIndex(0, 0), 3) = TendonsFromArc(model_.segments[0], 6.0, 0.0, 0.12);
  goal.segment(TendonIndex(1, 0), 3) = TendonsFromArc(model_.segments[1], 4.0, 0.0, 0.12);
  const Vec3 target = TipPosition(model_, goal);
  const VecQ mid = 0.5 * (start_ + goal);
  Obstacle ob;
  ob.radius = 0.015;
  ob.center = TipPosition(model_, mid) + Vec3(0.0, 0.0, 0.01);
  const SphereClearance field(model_, {ob});
  ASSERT_GE(field.Clearance(start_), 0.012);
  ASSERT_GE(field.Clearance(goal), 0.012);

  GuideParams params;
  params.time_budget = 5;
  const PlanningSpace space(model_, planner_, start_);
  GoalSamplingOptions gopt = params.goals;
  gopt.seed = params.seed;
  const GoalSamplingResult goals =
      SampleGoalConfigurations(model_, space, field, target, start_, gopt);
  ASSERT_FALSE(goals.goals.empty());
  for (const VecQ& g : goals.goals)
    EXPECT_FALSE(CheckMotion(space, field, start_, g, params.margin, 0.1 * params.margin).valid);

  const GuidePath path = PlanGuidePath(model_, planner_, params, start_, target, field);
  ASSERT_TRUE(path.found()) << path.message;
  EXPECT_GE(PathClearance(space, path.waypoints, {ob}), params.margin - 1e-12);
  EXPECT_GT(path.waypoints.size(), 2u);
}

TEST_F(GuideTest, NoPathReasons) {
  GuideParams params;
  params.time_budget = 5;
  const Vec3 tip = TipPosition(model_, start_);
  Obstacle far;
  far.center = Vec3(0.3, 0.3, 0.1);
  {  // beyond reach
    const SphereClearance field(model_, {far});
    const GuidePath p = PlanGuidePath(model_, planner_, params, start_, Vec3(0, 0, 0.8), field);
    EXPECT_EQ(p.status, GuideStatus::kOutsideWorkspace) << p.message;
    EXPECT_NE(p.message.find("target outside the workspace"), std::string::npos) << p.message;
  }
  const Vec3 target = tip + Vec3(0.08, 0.02, -0.05);
  {  // inside the second obstacle: index 1, named as the GUI numbers it (from 1)
    Obstacle on;
    on.center = target + Vec3(0.005, 0, 0);
    const SphereClearance field(model_, {far, on});
    const GuidePath p = PlanGuidePath(model_, planner_, params, start_, target, field);
    EXPECT_EQ(p.status, GuideStatus::kTargetInObstacle);
    EXPECT_EQ(p.obstacle, 1);
    EXPECT_EQ(p.message, "no path: target inside obstacle 2");
  }
  {  // the start touches obstacle 0
    Obstacle touching;
    touching.center = tip + Vec3(0.02, 0, -0.03);
    const SphereClearance field(model_, {touching});
    ASSERT_LT(field.Clearance(start_), 0.0);
    const GuidePath p = PlanGuidePath(model_, planner_, params, start_, target, field);
    EXPECT_EQ(p.status, GuideStatus::kStartInCollision) << p.message;
    EXPECT_EQ(p.obstacle, 0);
  }
  {  // a shell of spheres around the target: the tip fits, the body cannot get in
    std::vector<Obstacle> shell;
    const double phi = (1 + std::sqrt(5.0)) / 2;
    for (int a = 0; a < 3; ++a)
      for (int s1 = -1; s1 <= 1; s1 += 2)
        for (int s2 = -1; s2 <= 1; s2 += 2) {
          Vec3 v;
          v[a] = 0;
          v[(a + 1) % 3] = s1;
          v[(a + 2) % 3] = s2 * phi;
          Obstacle ob;
          ob.radius = 0.012;
          ob.center = target + 0.031 * v.normalized();
          shell.push_back(ob);
        }
    const SphereClearance field(model_, shell);
    const GuidePath p = PlanGuidePath(model_, planner_, params, start_, target, field);
    EXPECT_EQ(p.status, GuideStatus::kNoClearGoal) << p.message;
  }
  {  // a search cut short: no path within the budget (on the first task that a straight
     // motion to a goal does not solve)
    GuideParams cut = params;
    cut.max_iterations = 1;
    GuidePath p;
    for (std::uint64_t seed = 2; seed < 40; ++seed) {
      const ReachTask task = GenerateReachTask(model_, planner_, start_, seed);
      const SphereClearance field(model_, task.obstacles);
      p = PlanGuidePath(model_, planner_, cut, start_, task.target, field);
      if (!p.found()) break;
    }
    EXPECT_EQ(p.status, GuideStatus::kNoPathInTime) << p.message;
    EXPECT_NE(p.message.find("no path found within"), std::string::npos) << p.message;
    EXPECT_TRUE(p.waypoints.empty());
  }
}

// An obstacle 2 mm from the body (inside the margin): the path first backs away, never closer
// than the start's clearance minus the slack, then keeps the margin.
TEST_F(GuideTest, StartNearerThanTheMarginBacksAwayFirst) {
  const Vec3 tip = TipPosition(model_, start_);
  Obstacle near;
  near.center = tip + Vec3(0.0134 + 0.01 + 0.002, 0, -0.03);
  const SphereClearance field(model_, {near});
  const double c0 = field.Clearance(start_);
  ASSERT_GT(c0, 0.001);
  ASSERT_LT(c0, 0.005);
  GuideParams params;
  params.time_budget = 5;
  const Vec3 target = tip + Vec3(0.08, 0.02, -0.05);
  const GuidePath p = PlanGuidePath(model_, planner_, params, start_, target, field);
  ASSERT_TRUE(p.found()) << p.message;
  EXPECT_TRUE(p.escaped);
  EXPECT_EQ(p.waypoints.front(), start_);
  const PlanningSpace space(model_, planner_, start_);
  // Up to the end of the backing away (clear by 1.05 margins), the slack; then the margin.
  size_t first_clear = 0;
  while (first_clear < p.waypoints.size() &&
         DenseClearance(p.waypoints[first_clear], {near}) < 1.05 * params.margin)
    ++first_clear;
  ASSERT_LT(first_clear, p.waypoints.size());
  const std::vector<VecQ> escape(p.waypoints.begin(), p.waypoints.begin() + first_clear + 1);
  const std::vector<VecQ> rest(p.waypoints.begin() + first_clear, p.waypoints.end());
  EXPECT_GE(PathClearance(space, escape, {near}), c0 - params.escape_slack);
  EXPECT_GE(PathClearance(space, rest, {near}), params.margin - 1e-12);
  params.escape_start = false;
  EXPECT_EQ(PlanGuidePath(model_, planner_, params, start_, target, field).status,
            GuideStatus::kStartInCollision);
}

TEST_F(GuideTest, BadInputsAreRefusedWithTheirName) {
  const SphereClearance field(model_, {});
  const Vec3 target = TipPosition(model_, start_);
  GuideParams params;
  VecQ short_q = start_.head(9);
  EXPECT_THROW(PlanGuidePath(model_, planner_, params, short_q, target, field),
               std::invalid_argument);
  EXPECT_THROW(PlanGuidePath(model_, planner_, params, start_, Vec3(NAN, 0, 0), field),
               std::invalid_argument);
  params.margin = 0;
  try {
    PlanGuidePath(model_, planner_, params, start_, target, field);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "global guide: margin must be > 0");
  }
}

TEST_F(GuideTest, SameSeedSamePath) {
  const ReachTask task = GenerateReachTask(model_, planner_, start_, 4);
  const SphereClearance field(model_, task.obstacles);
  GuideParams params;
  params.time_budget = 5;
  params.seed = 42;
  const GuidePath a = PlanGuidePath(model_, planner_, params, start_, task.target, field);
  const GuidePath b = PlanGuidePath(model_, planner_, params, start_, task.target, field);
  ASSERT_TRUE(a.found()) << a.message;
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) ASSERT_EQ(a.waypoints[i], b.waypoints[i]) << i;
  EXPECT_EQ(a.evaluations, b.evaluations);
  params.seed = 43;
  const GuidePath c = PlanGuidePath(model_, planner_, params, start_, task.target, field);
  ASSERT_TRUE(c.found());
  bool differs = c.waypoints.size() != a.waypoints.size();  // another seed, other samples
  for (size_t i = 0; !differs && i < a.waypoints.size(); ++i)
    differs = a.waypoints[i] != c.waypoints[i];
  EXPECT_TRUE(differs);
}

// A straight path along tendon l11 (metric 1), three pieces of 0.01 each.
struct LinePath {
  std::vector<VecQ> wp;
  std::vector<Vec3> tips;
  VecQ metric;
  explicit LinePath(int dof) : metric(VecQ::Zero(dof)) {
    metric[6] = 1;
    for (int k = 0; k <= 3; ++k) {
      VecQ q = VecQ::Zero(dof);
      q[6] = 0.01 * k;
      wp.push_back(q);
      tips.push_back(Vec3(0.01 * k, 0, 0));
    }
  }
};

TEST(PathFollower, CarrotIsLookaheadAheadOfTheClosestPoint) {
  const LinePath path(15);
  VecQ q = VecQ::Zero(15);
  q[6] = 0.004;
  q[7] = 0.5;  // off the path in a DOF of weight 0: not counted
  FollowerOptions opt;
  opt.lookahead = 0.015;
  const Carrot c = FollowPath(path.wp, path.tips, path.metric, q, 0, opt);
  EXPECT_EQ(c.piece, 0);
  EXPECT_NEAR(c.fraction, 0.4, 1e-12);
  EXPECT_NEAR(c.off_path, 0, 1e-12);
  EXPECT_EQ(c.carrot_piece, 1);
  EXPECT_NEAR(c.carrot_fraction, 0.9, 1e-12);
  EXPECT_NEAR(c.q[6], 0.019, 1e-12);
  EXPECT_NEAR(c.tip.x(), 0.019, 1e-12);
  EXPECT_FALSE(c.at_end);
  const VecQ pull = CarrotAttraction(c, q, 2.0);
  EXPECT_NEAR(pull[6], 2.0 * 0.015, 1e-12);
}

TEST(PathFollower, EndsAtTheLastWaypointAndNeverGoesBack) {
  const LinePath path(15);
  VecQ q = VecQ::Zero(15);
  q[6] = 0.028;
  Carrot c = FollowPath(path.wp, path.tips, path.metric, q, 0);
  EXPECT_TRUE(c.at_end);
  EXPECT_EQ(c.q, path.wp.back());
  // Back at the start, but progress says piece 2: the closest point stays on piece 2.
  q[6] = 0.0;
  c = FollowPath(path.wp, path.tips, path.metric, q, 2);
  EXPECT_EQ(c.piece, 2);
  EXPECT_NEAR(c.off_path, 0.02, 1e-12);
  // A one-waypoint path is its own carrot.
  const std::vector<VecQ> one{path.wp[1]};
  const std::vector<Vec3> one_tip{path.tips[1]};
  c = FollowPath(one, one_tip, path.metric, q, 0);
  EXPECT_TRUE(c.at_end);
  EXPECT_EQ(c.q, path.wp[1]);
}

// Driven by the carrot alone (an actuator-space pull, the simulated plant's speed limits, no
// potential field), the arm follows a planned path to the target without touching anything.
TEST_F(GuideTest, CarrotAloneTakesTheArmAlongThePath) {
  GuideParams params;
  params.time_budget = 5;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const ReachTask task = GenerateReachTask(model_, planner_, start_, seed);
    const SphereClearance field(model_, task.obstacles);
    const GuidePath path = PlanGuidePath(model_, planner_, params, start_, task.target, field);
    ASSERT_TRUE(path.found()) << path.message;
    VecQ q = start_;
    int progress = 0;
    double min_clearance = 1e9;
    const double dt = 0.001;
    Carrot c;
    for (int cycle = 0; cycle < 30000; ++cycle) {
      c = FollowPath(path.waypoints, path.tip_curve, path.metric, q, progress);
      progress = c.piece;
      VecQ qdot = CarrotAttraction(c, q, 5.0);
      const double tendon = qdot.tail(9).cwiseAbs().maxCoeff() / model_.limits.tendon_speed;
      const double lin = qdot.head<3>().norm() / model_.limits.base_linear_speed;
      const double ang = qdot.segment<3>(3).norm() / model_.limits.base_angular_speed;
      const double over = std::max({1.0, tendon, lin, ang});
      q += dt / over * qdot;
      if (cycle % 20 == 0)
        min_clearance = std::min(min_clearance, DenseClearance(q, task.obstacles));
      if (c.at_end && (q - path.waypoints.back()).norm() < 1e-6) break;
    }
    const double error = (TipPosition(model_, q) - task.target).norm();
    std::printf("task %llu: carrot-only final tip error %.2f mm, min clearance %.1f mm\n",
                static_cast<unsigned long long>(seed), error * 1e3, min_clearance * 1e3);
    EXPECT_TRUE(c.at_end);
    EXPECT_LT(error, 0.002);
    EXPECT_GT(min_clearance, 0.0);
  }
}

TEST_F(GuideTest, ReachTasksAreDeterministicAndReachable) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ReachTask a = GenerateReachTask(model_, planner_, start_, seed);
    const ReachTask b = GenerateReachTask(model_, planner_, start_, seed);
    ASSERT_EQ(a.target, b.target);
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
    EXPECT_GE(a.obstacles.size(), 2u);
    EXPECT_LE(a.obstacles.size(), 3u);
    EXPECT_LE((TipPosition(model_, a.goal) - a.target).norm(), 1e-12);
    EXPECT_LE(MaxTendonStrain(model_, a.goal), 0.5);
    EXPECT_EQ(a.goal.head<6>(), start_.head<6>());  // the base at rest
    EXPECT_GE(DenseClearance(a.start, a.obstacles), 0.012);
    EXPECT_GE(DenseClearance(a.goal, a.obstacles), 0.012);
    const Vec3 line = (a.target - a.start_tip).normalized();
    for (const Obstacle& ob : a.obstacles) {
      const Vec3 rel = ob.center - a.start_tip;
      EXPECT_LE((rel - rel.dot(line) * line).norm(), 0.02 + 1e-12);
      EXPECT_EQ(ob.radius, 0.01);
    }
  }
  EXPECT_NE(GenerateReachTask(model_, planner_, start_, 1).target,
            GenerateReachTask(model_, planner_, start_, 2).target);
}

// An obstacle moved onto a planned path blocks the motion it crosses, and only that one.
TEST_F(GuideTest, ObstacleDraggedOntoThePathBlocksIt) {
  const ReachTask task = GenerateReachTask(model_, planner_, start_, 3);
  GuideParams params;
  params.time_budget = 5;
  const SphereClearance field(model_, task.obstacles);
  const GuidePath path = PlanGuidePath(model_, planner_, params, start_, task.target, field);
  ASSERT_TRUE(path.found()) << path.message;
  const PlanningSpace space(model_, planner_, start_);
  const double res = params.resolution_fraction * params.margin;
  EXPECT_EQ(FirstBlockedMotion(space, field, path.waypoints, params.margin, res), -1);
  const size_t mid = path.waypoints.size() / 2;
  std::vector<Obstacle> moved = task.obstacles;
  moved[0].center = TipPosition(model_, path.waypoints[mid]);
  const SphereClearance now(model_, moved);
  const int blocked = FirstBlockedMotion(space, now, path.waypoints, params.margin, res);
  EXPECT_GE(blocked, 0);
  EXPECT_LE(blocked, static_cast<int>(mid));
}

// Planning times and success on generated tasks (a measurement, not a test):
//   TENDRIL_REACH_N=50 build/rel/tests/tendril_core_tests --gtest_also_run_disabled_tests
//   --gtest_filter='*DISABLED_ReachPlanning*'
// from the straight arm and from the gentle bend of the paper's scenarios.
TEST_F(GuideTest, DISABLED_ReachPlanningTimes) {
  const char* env = std::getenv("TENDRIL_REACH_N");
  const int n = env ? std::atoi(env) : 50;
  VecQ bent = start_;
  const double tendons[9] = {0.11895, 0.12035, 0.1207,  0.12,   0.11951,
                             0.12049, 0.11965, 0.12021, 0.12014};
  for (int i = 0; i < 9; ++i) bent[6 + i] = tendons[i];
  const GuideParams params;
  const std::vector<std::pair<const char*, VecQ>> starts = {
      {"straight", start_}, {"bent", bent}, {"bent, base locked", bent}};
  for (const auto& [name, start] : starts) {
    if (std::string(name).find("locked") != std::string::npos)
      model_.base_locked = {true, true, true, true, true, true};
    const PlanningSpace space(model_, planner_, start);
    std::vector<double> ms, goal_ms, search_ms, lengths, waypoints, evals;
    std::map<std::string, int> failures;
    int found = 0, straight = 0;
    for (int seed = 1; seed <= n; ++seed) {
      const ReachTask task = GenerateReachTask(model_, planner_, start, seed);
      const SphereClearance field(model_, task.obstacles);
      straight += CheckMotion(space, field, start, task.goal, params.margin,
                              params.resolution_fraction * params.margin)
                      .valid;
      const GuidePath p = PlanGuidePath(model_, planner_, params, start, task.target, field);
      ms.push_back(p.plan_ms);
      goal_ms.push_back(p.goals_ms);
      search_ms.push_back(p.search_ms);
      evals.push_back(static_cast<double>(p.evaluations));
      if (p.found()) {
        ++found;
        lengths.push_back(p.length);
        waypoints.push_back(static_cast<double>(p.waypoints.size()));
      } else {
        ++failures[GuideStatusName(p.status)];
      }
    }
    const auto at = [](std::vector<double> v, double f) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))];
    };
    std::printf(
        "reach planning (%s start): %d tasks, found %d, straight line in q clear for %d; plan "
        "median %.1f ms (goals %.1f, search %.1f), p95 %.1f ms, max %.1f ms; clearance evaluations "
        "median %.0f; path "
        "motion bound median %.3f m, %.0f waypoints\n",
        name, n, found, straight, at(ms, 0.5), at(goal_ms, 0.5), at(search_ms, 0.5), at(ms, 0.95),
        at(ms, 1.0), at(evals, 0.5), at(lengths, 0.5), at(waypoints, 0.5));
    for (const auto& [why, count] : failures) std::printf("  %s: %d\n", why.c_str(), count);
  }
}

}  // namespace
}  // namespace tendril
