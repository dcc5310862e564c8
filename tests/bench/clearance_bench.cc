// The snapshot's exact clearance of the arm's body to a scene obstacle (docs/ARCHITECTURE.md,
// Distances: coherence), in tube-reach: the arm reaching into the 21,000-triangle tube, as the
// GUI's obstacle list shows it. Plain: searched up to kClearanceFar (1 m), the worker's search
// before; coherent: from the last value and a bound on the motion since.
// The states are the scenario's own run, one every `stride` ms from t = 1 s (the tip at the
// tube's mouth) to 9 s (6 cm inside); "drag" moves the tube too, 5 cm/s back and forth along x
// (a fast drag). Counters: max_us, the slowest refresh; err_um, the largest difference from
// the plain search; full, the share of refreshes that fell back to the 1 m search. The worker's
// clearance thread runs the coherent search once per snapshot (docs/ARCHITECTURE.md, Threads).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/body_clearance.h"
#include "core/loop/simulation.h"
#include "core/world/world.h"

namespace tendril {
namespace {

struct TubeRun {
  Scenario scenario;
  std::vector<VecQ> q;  // one per millisecond from t = 1 s
  std::vector<WorldObstacle> obstacles;
};

const TubeRun& Run() {
  static const TubeRun* run = [] {
    auto r = new TubeRun;
    r->scenario = LoadScenario("tube-reach");
    Simulation sim(r->scenario);
    std::string error;
    if (!sim.Start(&error)) std::abort();
    while (sim.time() < 9.0) {
      sim.Step();
      if (sim.time() >= 1.0) r->q.push_back(sim.reading().q);
    }
    r->obstacles = sim.world().obstacles();
    return r;
  }();
  return *run;
}

// The tube's pose for state k of a run with the tube dragged: 5 cm/s, +-5 mm along x.
Iso3 DraggedPose(const Iso3& base, int k) {
  const double s = std::fmod(k * 0.001 * 0.05, 0.02);
  Iso3 p = base;
  p.translation().x() += (s < 0.01 ? s : 0.02 - s) - 0.005;
  return p;
}

void BM_SnapshotClearance(benchmark::State& state) {
  const bool coherent = state.range(0) != 0;
  const int stride = static_cast<int>(state.range(1));
  const bool drag = state.range(2) != 0;
  const TubeRun& run = Run();
  const RobotModel& robot = run.scenario.robot;
  std::unique_ptr<GeometryScene> scene = SceneOfObstacles(run.obstacles, 0);
  const Iso3 base = scene->Placement(0).pose;
  KinematicsWorkspace kin;
  GeometryScratch scratch;
  BodyClearanceMemo memo;
  int k = 0, refreshes = 0, full = 0;
  double max_us = 0, err = 0, sum = 0;
  for (auto _ : state) {
    UpdateKinematics(robot, run.q[k], &kin);
    if (drag) {
      scene->SetPose(0, DraggedPose(base, k));
      scene->Commit();
    }
    const auto t0 = std::chrono::steady_clock::now();
    ClearanceSearch how = ClearanceSearch::kFull;
    const double c = coherent
                         ? ExactBodyClearanceCoherent(robot, kin, *scene, 0, &scratch, &memo, &how)
                         : ExactBodyClearance(robot, kin, *scene, 0, &scratch);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    max_us = std::max(max_us, us);
    if (coherent) {
      err = std::max(err, std::abs(c - ExactBodyClearance(robot, kin, *scene, 0, &scratch)));
      full += how == ClearanceSearch::kFull;
    }
    sum += c;
    ++refreshes;
    k += stride;
    if (k >= static_cast<int>(run.q.size())) k = 0;
    state.ResumeTiming();
  }
  benchmark::DoNotOptimize(sum);
  state.counters["max_us"] = max_us;
  state.counters["err_um"] = err * 1e6;
  state.counters["full"] = refreshes > 0 ? static_cast<double>(full) / refreshes : 0;
}
// {plain 0 / coherent 1} x {stride: 4 ms (every snapshot), 16 ms (every 4th)} x {drag}
BENCHMARK(BM_SnapshotClearance)
    ->ArgsProduct({{0, 1}, {4, 16}, {0, 1}})
    ->ArgNames({"coherent", "stride_ms", "drag"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tendril
