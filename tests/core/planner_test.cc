// The planner's terms against the paper's equations, and its real-time properties.
#include "core/planner/planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/alloc/alloc_counter.h"
#include "core/loop/simulation.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

struct Fixture {
  RobotModel model = LoadRobotModel("paper-sim");
  PlannerParams params;
  VecQ q = model.NeutralQ();
  PlannerWorkspace ws{model, 16};
  std::vector<Obstacle> obstacles;

  const PlannerOutput& Plan(const Vec3& target) {
    PlannerInput in;
    in.q = &q;
    in.tip_measured = TipPosition(model, q);
    in.target = target;
    in.obstacles = obstacles.data();
    in.num_obstacles = static_cast<int>(obstacles.size());
    PlanStep(model, params, in, &ws);
    return ws.out;
  }
};

TEST(PlannerParams, ChangesAreDescribedFieldByField) {
  PlannerParams a, b;
  EXPECT_EQ(DescribeParamChanges(a, b), "no change");
  b.k = 2.5;
  b.psp_mode = PspMode::kClosest;
  b.method = PlannerMethod::kHardLimit;
  EXPECT_EQ(DescribeParamChanges(a, b),
            "method pf -> hardlimit, k 5 -> 2.5, psp_mode fixed -> closest");
}

TEST(PseudoInverse, ReproducesTheTaskVelocity) {
  Fixture f;
  f.q.segment<3>(TendonIndex(1, 0)) = Vec3(0.11, 0.125, 0.12);
  KinematicsWorkspace kin;
  UpdateKinematics(f.model, f.q, &kin);
  Vec3 x;
  Jac3 J;
  PointJacobian(f.model, kin, 2, 1.0, &x, &J);
  VecQ qdot;
  const Vec3 v(0.01, -0.02, 0.005);
  EXPECT_EQ(PseudoInverseApply(J, v, f.params, &qdot), 0.0);  // well conditioned: no damping
  EXPECT_LT((J * qdot - v).norm(), 1e-12);
}

TEST(Planner, AttractiveTermDrivesTheTipTowardTheTarget) {
  Fixture f;
  const Vec3 tip = TipPosition(f.model, f.q);
  const Vec3 target = tip + Vec3(0.01, 0.0, -0.005);
  const PlannerOutput& out = f.Plan(target);
  EXPECT_LT((out.v_att - f.params.k * (target - tip)).norm(), 1e-12);  // eq. 7
  // Straight arm at L: the limit field is zero, so the tip moves exactly with v_att.
  Jac3 J;
  Vec3 x;
  PointJacobian(f.model, f.ws.kin, 2, 1.0, &x, &J);
  EXPECT_LT((J * out.qdot - out.v_att).norm(), 1e-10);
  EXPECT_NEAR(out.w, 1 - std::exp(-f.params.mu * (tip - target).norm()), 1e-15);  // eq. 13
}

TEST(Planner, RepulsionFollowsEquationEight) {
  Fixture f;
  f.params.psp_per_segment = 1;
  const Vec3 tip = TipPosition(f.model, f.q);
  f.obstacles.push_back({tip + Vec3(0.02, 0, 0), 0.01});  // rho = 0.01 m from the tip PSP
  const PlannerOutput& out = f.Plan(tip);
  ASSERT_EQ(out.num_psps, 3);
  const PspDiagnostics& d = out.psps[2];
  EXPECT_NEAR(d.min_rho, 0.01, 1e-12);
  EXPECT_EQ(d.active, 1);
  const double mag = f.params.eta * (1 / 0.01 - 1 / f.params.rho0) / (0.01 * 0.01);
  EXPECT_LT((d.v_rep - Vec3(-mag, 0, 0)).norm(), 1e-12);
  // The other PSPs are beyond rho0 and inactive.
  EXPECT_EQ(out.psps[0].active, 0);
  EXPECT_EQ(out.active_repulsions, 1);
  // The commanded motion moves the tip away from the obstacle (-x).
  Jac3 J;
  Vec3 x;
  PointJacobian(f.model, f.ws.kin, 2, 1.0, &x, &J);
  EXPECT_LT((J * out.qdot).x(), 0);
}

TEST(Planner, PenetratingPointStaysFinite) {
  Fixture f;
  const Vec3 tip = TipPosition(f.model, f.q);
  f.obstacles.push_back({tip, 0.01});  // centre exactly on the tip
  const PlannerOutput& out = f.Plan(tip);
  EXPECT_TRUE(out.valid);
  EXPECT_TRUE(out.qdot.allFinite());
  EXPECT_GE(out.penetrating, 1);
}

TEST(Planner, LimitFieldPullsTendonsTowardNormalLength) {
  Fixture f;
  f.q[TendonIndex(0, 0)] = 0.10;  // shortened tendon
  f.q[TendonIndex(0, 1)] = 0.13;
  const Vec3 far_target = TipPosition(f.model, f.q) + Vec3(1, 0, 0);  // w ~ 1
  const PlannerOutput& out = f.Plan(far_target);
  EXPECT_GT(out.qdot_limit[TendonIndex(0, 0)], 0);
  EXPECT_LT(out.qdot_limit[TendonIndex(0, 1)], 0);
  for (int i = 0; i < kBaseDof; ++i) EXPECT_EQ(out.qdot_limit[i], 0);  // eq. 14
  // With g dt << 1 it is eq. 12 weighted by w.
  const double g = 2 * f.params.sigma / std::pow(0.3 * 0.12, 2);
  EXPECT_NEAR(out.qdot_limit[TendonIndex(0, 0)], out.w * g * 0.02, 0.02 * out.w * g * 0.05);
}

TEST(Planner, LockedBaseGetsNoVelocity) {
  RobotModel proto = LoadRobotModel("prototype");
  PlannerParams params;
  PlannerWorkspace ws(proto, 4);
  VecQ q = proto.NeutralQ();
  PlannerInput in;
  in.q = &q;
  in.tip_measured = TipPosition(proto, q);
  in.target = in.tip_measured + Vec3(0.01, 0.01, 0);
  PlanStep(proto, params, in, &ws);
  for (int i = 0; i < kBaseDof; ++i) EXPECT_EQ(ws.out.qdot[i], 0);
  EXPECT_GT(ws.out.qdot.tail<3>().norm(), 0);
}

TEST(Planner, CycleAllocatesNothing) {
  for (PlannerMethod m :
       {PlannerMethod::kPotentialField, PlannerMethod::kHardLimit, PlannerMethod::kNullSpace}) {
    Fixture f;
    f.params.method = m;
    const Vec3 tip = TipPosition(f.model, f.q);
    f.obstacles.push_back({tip + Vec3(0.02, 0, -0.05), 0.01});
    f.obstacles.push_back({tip + Vec3(-0.02, 0.01, -0.2), 0.01});
    f.Plan(tip);  // warm up
    const long long before = ThreadAllocationCount();
    for (int i = 0; i < 1000; ++i) {
      f.q += 0.001 * f.ws.out.qdot;
      f.Plan(tip + Vec3(0.001 * i, 0, 0));
    }
    EXPECT_EQ(ThreadAllocationCount() - before, 0) << PlannerMethodName(m);
  }
}

TEST(Simulation, StepAllocatesNothing) {
  Simulation sim(LoadScenario("a1-moving-obstacles"));
  ASSERT_TRUE(sim.Start(nullptr));
  sim.Step();
  const long long before = ThreadAllocationCount();
  for (int i = 0; i < 2000; ++i) sim.Step();
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
}

TEST(Planner, StiffLimitFieldNeverOvershootsInOneCycle) {
  // Table I's L = 0.012 m gives 2 sigma / (zeta L)^2 ~ 6,430 1/s, 6.4 per 1 ms cycle: an
  // explicit Euler step of eq. 12 would throw the tendon past L to the other side.
  const RobotModel model = LoadRobotModel("paper-table1");
  PlannerParams params;
  PlannerWorkspace ws(model, 1);
  VecQ q = model.NeutralQ();
  q.segment<3>(TendonIndex(0, 0)) = Vec3(0.0095, 0.0125, 0.013);
  PlannerInput in;
  in.q = &q;
  in.tip_measured = TipPosition(model, q);
  in.target = in.tip_measured + Vec3(2.0, 0, 0);  // w ~ 1
  in.dt = 0.001;
  PlanStep(model, params, in, &ws);
  ASSERT_GT(ws.out.w, 0.99);
  const double L = model.segments[0].normal_length;
  for (int j = 0; j < 3; ++j) {
    const double dev = q[TendonIndex(0, j)] - L;
    const double next = dev + ws.out.qdot_limit[TendonIndex(0, j)] * in.dt;
    EXPECT_GE(next * dev, 0) << "tendon " << j << " overshoots L";
    EXPECT_LT(std::abs(next), std::abs(dev) + 1e-15);
  }
}

TEST(Simulation, TableOneRobotStaysWithinLimits) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.robot = LoadRobotModel("paper-table1");
  sc.initial_q = sc.robot.NeutralQ();
  sc.initial_q.segment<3>(TendonIndex(0, 0)) = Vec3(0.0095, 0.0125, 0.013);
  sc.target.position = TipPosition(sc.robot, sc.robot.NeutralQ()) + Vec3(0.003, 0.002, 0);
  sc.obstacles.clear();
  sc.sim.duration = 5;
  Simulation sim(sc);
  ASSERT_TRUE(sim.Start(nullptr));
  for (long long c = 0; c < sim.TotalCycles(); ++c) sim.Step();
  EXPECT_TRUE(sim.reading().q.allFinite());
  EXPECT_LT(sim.metrics().max_strain, 1.0);
  EXPECT_FALSE(sim.holding());
}

}  // namespace
}  // namespace tendril

namespace tendril {
namespace {
TEST(AllocationCounter, CountsAllocations) {
  const long long before = ThreadAllocationCount();
  auto* p = new std::vector<double>(100);
  EXPECT_GE(ThreadAllocationCount() - before, 2);
  delete p;
}
}  // namespace
}  // namespace tendril
