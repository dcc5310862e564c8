// One backbone observer update (docs/USER_GUIDE.md, Homing and the backbone observer): a cycle
// with a tracker frame (the EKF correction) and one without (prediction only), on the paper's arm
// and the prototype, with the robot file's plant model and with constant curvature only.
#include <benchmark/benchmark.h>

#include "core/estimate/backbone_observer.h"

namespace tendril {
namespace {

// range(0): 1 = every cycle has a frame, 0 = none; range(1): 1 = plant model, 0 = CC only.
void ObserverUpdate(benchmark::State& state, const char* robot) {
  RobotModel m = LoadRobotModel(robot);
  if (state.range(1) == 0) m.plant_model = PlantModelConfig();
  BackboneObserver obs(m);
  VecQ q = m.NeutralQ();
  for (int i = 0; i < m.num_segments(); ++i) {
    q.segment<3>(TendonIndex(i, 0)) = TendonsFromArc(m.segments[i], 5.0, 0.7 * i, 0.12);
  }
  obs.Reset(0, q);
  TrackerFrame f;
  f.has_axis = true;
  f.position = obs.kinematics().frame_o[m.num_segments()] + Vec3(0.0005, -0.0003, 0.0002);
  f.axis = obs.kinematics().frame_R[m.num_segments()].col(2);
  const bool with_frame = state.range(0) == 1;
  double t = 0;
  for (auto _ : state) {
    t += 0.001;
    q[TendonIndex(0, 0)] += 1e-6;  // the encoders move
    f.time_s = t - 0.01;
    obs.Update(t, q, with_frame ? &f : nullptr);
    benchmark::DoNotOptimize(obs.estimate().data());
  }
}

void BM_ObserverPaperSim(benchmark::State& s) { ObserverUpdate(s, "paper-sim-realistic"); }
void BM_ObserverPrototype(benchmark::State& s) { ObserverUpdate(s, "prototype-realistic"); }
BENCHMARK(BM_ObserverPaperSim)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"frame", "plant_model"});
BENCHMARK(BM_ObserverPrototype)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"frame", "plant_model"});

}  // namespace
}  // namespace tendril
