// Headless frames of a running Simulation, for `tendril screenshot --scenario` and
// `tendril run --screenshots`: the scene, the camera kept fixed over a run, the target trail
// and the metrics panel.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/headless/headless_renderer.h"
#include "app/scene/scene_builder.h"

namespace tendril {
class Simulation;
}

namespace tendril::app {

// The metrics panel of a simulation's current state.
MetricsPanelData PanelFromSimulation(const Simulation& sim);

class SimFrameRecorder {
 public:
  static std::unique_ptr<SimFrameRecorder> Create(const ScreenshotOptions& options,
                                                  const SceneStyle& style, std::string* error);
  // Call after every Step: records the target's trail.
  void Observe(const Simulation& sim);
  // Renders the current state (the camera frames the first state rendered or observed).
  render::Image Render(const Simulation& sim);
  // Renders and writes a PNG; false with *error naming the file.
  bool Write(const Simulation& sim, const std::string& path, std::string* error);
  double last_frame_ms() const { return renderer_->last_frame_ms(); }
  const HeadlessRenderer& renderer() const { return *renderer_; }
  // The camera of the run (valid after the first Observe or Render); set_camera replaces it.
  const render::Camera& camera() const { return camera_; }
  void set_camera(const render::Camera& camera) {
    camera_ = camera;
    framed_ = true;
  }

  // The panel's render time row (off for figures: it differs from run to run).
  void set_show_frame_time(bool show) { show_frame_time_ = show; }

 private:
  bool show_frame_time_ = true;
  SimFrameRecorder() = default;
  void FrameOnce(const Simulation& sim);

  std::unique_ptr<HeadlessRenderer> renderer_;
  SceneStyle style_;
  bool framed_ = false;
  render::Camera camera_;
  std::vector<Vec3> trail_;
  double last_trail_time_ = -1;
};

}  // namespace tendril::app
