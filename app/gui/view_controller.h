// The GUI's camera: orbit, pan and zoom from mouse and keys, preset views and reset, and the
// view/projection matrices for picking. Wraps render::Camera; no window calls here.
#pragma once

#include "app/gui/picking.h"
#include "render/camera.h"

namespace tendril::app {

enum class ViewPreset { kFront, kSide, kTop, kIso };
const char* ViewPresetName(ViewPreset preset);

class ViewController {
 public:
  // The home view (reset goes back here).
  void SetHome(const render::Camera& home);
  void Reset() { camera_ = home_; }
  void Preset(ViewPreset preset);

  // Mouse motion in pixels, for a viewport `height` pixels tall.
  void OrbitPixels(double dx, double dy);
  void PanPixels(double dx, double dy, int height);
  // Wheel steps (positive zooms in).
  void ZoomSteps(double steps);

  ViewProjection Matrices(int width, int height) const;
  const render::Camera& camera() const { return camera_; }

 private:
  render::Camera camera_;
  render::Camera home_;
};

}  // namespace tendril::app
