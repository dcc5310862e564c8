// FK and Jacobian cost per backbone point (Google Benchmark).
#include <benchmark/benchmark.h>

#include "core/model/kinematics.h"

namespace tendril {
namespace {

RobotModel Arm(int n) {
  RobotModel m;
  m.name = "bench";
  m.segments.resize(n);
  return m;
}

VecQ BentQ(const RobotModel& m) {
  VecQ q = m.NeutralQ();
  for (int s = 0; s < m.num_segments(); ++s) {
    q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(m.segments[s], 3.0, 0.5 * s, 0.12);
  }
  return q;
}

void BM_UpdateKinematics(benchmark::State& state) {
  const RobotModel m = Arm(static_cast<int>(state.range(0)));
  const VecQ q = BentQ(m);
  KinematicsWorkspace ws;
  for (auto _ : state) {
    UpdateKinematics(m, q, &ws);
    benchmark::DoNotOptimize(ws.frame_o[m.num_segments()]);
  }
}
BENCHMARK(BM_UpdateKinematics)->Arg(1)->Arg(3)->Arg(6)->Arg(10);

void BM_PointPosition(benchmark::State& state) {
  const RobotModel m = Arm(3);
  KinematicsWorkspace ws;
  UpdateKinematics(m, BentQ(m), &ws);
  for (auto _ : state) benchmark::DoNotOptimize(PointPosition(ws, 2, 0.5));
}
BENCHMARK(BM_PointPosition);

void BM_PointJacobian(benchmark::State& state) {
  const RobotModel m = Arm(static_cast<int>(state.range(0)));
  KinematicsWorkspace ws;
  UpdateKinematics(m, BentQ(m), &ws);
  Vec3 x;
  Jac3 J;
  for (auto _ : state) {
    PointJacobian(m, ws, m.num_segments() - 1, 1.0, &x, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_PointJacobian)->Arg(1)->Arg(3)->Arg(6)->Arg(10);

}  // namespace
}  // namespace tendril

BENCHMARK_MAIN();
