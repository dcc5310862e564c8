#include "app/headless/sim_frames.h"

#include "core/loop/simulation.h"
#include "platform/png_io.h"

namespace tendril::app {

namespace {
constexpr double kTrailPeriod = 0.05;  // seconds between trail points
constexpr size_t kMaxTrailPoints = 4000;
}  // namespace

MetricsPanelData PanelFromSimulation(const Simulation& sim) {
  MetricsPanelData d;
  d.scenario = sim.scenario().name;
  d.planner = PlannerLabel(sim.params());
  d.time_s = sim.time();
  d.tip_error_m = (sim.reading().tip - sim.target()).norm();
  d.has_obstacles = sim.world().num_obstacles() > 0;
  if (sim.metrics().HasClearance()) d.min_clearance_m = sim.metrics().min_clearance;
  d.max_tendon_strain = MaxTendonStrain(sim.robot(), sim.reading().q);
  d.collisions = static_cast<int>(sim.metrics().collisions);
  if (sim.holding()) d.notes.push_back("HOLD");
  for (const LoggedEvent& f : sim.faults()) {
    d.notes.push_back(std::string("fault ") + f.name() + ": " + f.detail);
  }
  return d;
}

std::unique_ptr<SimFrameRecorder> SimFrameRecorder::Create(const ScreenshotOptions& options,
                                                           const SceneStyle& style,
                                                           std::string* error) {
  std::unique_ptr<SimFrameRecorder> r(new SimFrameRecorder());
  r->renderer_ = HeadlessRenderer::Create(options, error);
  if (!r->renderer_) return nullptr;
  r->style_ = style;
  return r;
}

void SimFrameRecorder::FrameOnce(const Simulation& sim) {
  if (framed_) return;
  camera_ = FrameCamera(sim.robot(), sim.reading().q, InputsFromSimulation(sim, {}));
  framed_ = true;
}

void SimFrameRecorder::Observe(const Simulation& sim) {
  FrameOnce(sim);
  if (last_trail_time_ >= 0 && sim.time() - last_trail_time_ < kTrailPeriod) return;
  last_trail_time_ = sim.time();
  if (!trail_.empty() && (trail_.back() - sim.target()).norm() < 1e-4) return;
  if (trail_.size() < kMaxTrailPoints) trail_.push_back(sim.target());
}

render::Image SimFrameRecorder::Render(const Simulation& sim) {
  FrameOnce(sim);
  std::vector<Vec3> trail = trail_;
  trail.push_back(sim.target());
  const SceneInputs in = InputsFromSimulation(sim, trail);
  const render::Scene scene = BuildScene(sim.robot(), sim.reading().q, in, style_);
  MetricsPanelData panel = PanelFromSimulation(sim);
  panel.has_slice = scene.slice.visible;
  panel.slice_min = scene.slice.value_min;
  panel.slice_max = scene.slice.value_max;
  panel.frame_ms =
      show_frame_time_ && renderer_->last_frame_ms() > 0 ? renderer_->last_frame_ms() : -1;
  return renderer_->Render(scene, camera_, &panel);
}

bool SimFrameRecorder::Write(const Simulation& sim, const std::string& path, std::string* error) {
  return WritePng(path, Render(sim), error);
}

}  // namespace tendril::app
