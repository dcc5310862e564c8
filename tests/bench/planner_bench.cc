// Planner cycle cost: pf / hardlimit / nullspace at the sizes of A1 and B, the
// whole-body mode next to the paper's, and sweeps over segments, PSPs and obstacles.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/planner/planner.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

// One PlanStep per iteration on a fixed state and world.
void RunCycles(benchmark::State& state, const RobotModel& robot, const PlannerParams& params,
               const VecQ& q, const Vec3& target, const std::vector<Obstacle>& obstacles) {
  PlannerWorkspace ws(robot, static_cast<int>(obstacles.size()) + 1);
  PlannerMemory memory;
  PlannerInput in;
  in.q = &q;
  in.tip_measured = TipPosition(robot, q);
  in.target = target;
  in.obstacles = obstacles.data();
  in.num_obstacles = static_cast<int>(obstacles.size());
  for (auto _ : state) {
    PlanStep(robot, params, in, &ws, &memory);
    benchmark::DoNotOptimize(ws.out.qdot.data());
  }
  state.counters["active"] = ws.out.active_repulsions;
}

// A paper scenario's arm, parameters and world at time t (its obstacles nearest the arm).
struct SceneAt {
  Scenario sc;
  std::vector<Obstacle> obstacles;
  Vec3 target;
};
SceneAt PaperScene(const char* name, double t) {
  SceneAt s{LoadScenario(name), {}, Vec3::Zero()};
  for (const WorldObstacle& o : s.sc.obstacles)
    s.obstacles.push_back(o.PlanningSphere(t));  // spheres: {At(t), radius}
  s.target = s.sc.target.At(t);
  return s;
}

// range(0): 0 pf, 1 hardlimit, 2 nullspace, 3 pf whole-body.
void ApplyVariant(int v, PlannerParams* p) {
  p->method = v == 1   ? PlannerMethod::kHardLimit
              : v == 2 ? PlannerMethod::kNullSpace
                       : PlannerMethod::kPotentialField;
  if (v == 3) SetWholeBodyMode(p);
}
const char* VariantName(int v) {
  static const char* names[] = {"pf", "hardlimit", "nullspace", "pf_wholebody"};
  return names[v];
}

// One cycle of a paper scenario at time `t`, planner variant state.range(0).
void PlanStepOfScene(benchmark::State& state, const char* scenario, double t) {
  const SceneAt s = PaperScene(scenario, t);
  PlannerParams p = s.sc.planner;
  ApplyVariant(static_cast<int>(state.range(0)), &p);
  state.SetLabel(VariantName(static_cast<int>(state.range(0))));
  RunCycles(state, s.sc.robot, p, s.sc.initial_q, s.target, s.obstacles);
}

// A1 at t = 8 s: obstacle 1 beside the tip (N = 3, 9 PSPs, 2 obstacles).
void BM_PlanStepA1(benchmark::State& state) { PlanStepOfScene(state, "a1-moving-obstacles", 8.0); }
BENCHMARK(BM_PlanStepA1)->DenseRange(0, 3);

// B halfway along the target's path (N = 3, 9 PSPs, 2 static obstacles).
void BM_PlanStepB(benchmark::State& state) { PlanStepOfScene(state, "b-moving-target", 100.0); }
BENCHMARK(BM_PlanStepB)->DenseRange(0, 3);

// Sweep: N segments (bent, 0.12 m each), m PSPs per segment, `count` obstacles of radius 1 cm
// scattered 1-6 cm (centre to backbone) around random backbone points, so that a realistic
// share of the (PSP, obstacle) pairs is within rho0. range: N, m, count, whole-body (0/1).
void BM_PlanStepSweep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  RobotModel robot;
  robot.name = "sweep";
  robot.segments.resize(n);
  VecQ q = robot.NeutralQ();
  for (int s = 0; s < n; ++s) {
    q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(robot.segments[s], 2.0, 0.7 * s, 0.12);
  }
  KinematicsWorkspace kin;
  UpdateKinematics(robot, q, &kin);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Obstacle> obstacles;
  for (int b = 0; b < state.range(2); ++b) {
    const Vec3 on = PointPosition(kin, static_cast<int>(u(rng) * n) % n, u(rng));
    const Vec3 dir = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    obstacles.push_back({on + (0.01 + 0.05 * u(rng) + 0.0134) * dir, 0.01});
  }
  PlannerParams p;
  p.psp_per_segment = static_cast<int>(state.range(1));
  if (state.range(3)) SetWholeBodyMode(&p);
  const Vec3 target = kin.frame_o[n] + Vec3(0.02, 0, 0);
  RunCycles(state, robot, p, q, target, obstacles);
  state.counters["pairs"] = static_cast<double>(n * p.psp_per_segment * state.range(2));
}
BENCHMARK(BM_PlanStepSweep)
    ->ArgsProduct({{1, 3, 6, 10}, {1, 3, 10}, {0, 2, 10, 100}, {0, 1}})
    ->ArgNames({"N", "psp", "obst", "wholebody"});

}  // namespace
}  // namespace tendril
