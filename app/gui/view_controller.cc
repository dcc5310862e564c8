#include "app/gui/view_controller.h"

#include <cmath>

namespace tendril::app {
namespace {
constexpr double kOrbitRadPerPixel = 0.006;
constexpr double kZoomPerStep = 0.9;
}  // namespace

const char* ViewPresetName(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::kFront:
      return "Front (-y)";
    case ViewPreset::kSide:
      return "Side (+x)";
    case ViewPreset::kTop:
      return "Top";
    case ViewPreset::kIso:
      return "Iso";
  }
  return "?";
}

void ViewController::SetHome(const render::Camera& home) {
  home_ = home;
  camera_ = home;
}

void ViewController::Preset(ViewPreset preset) {
  camera_ = home_;
  switch (preset) {
    case ViewPreset::kFront:  // looking along +y
      camera_.azimuth = -M_PI / 2;
      camera_.elevation = 0.05;
      break;
    case ViewPreset::kSide:  // looking along -x
      camera_.azimuth = 0;
      camera_.elevation = 0.05;
      break;
    case ViewPreset::kTop:
      camera_.azimuth = -M_PI / 2;
      camera_.elevation = 1.5;
      break;
    case ViewPreset::kIso:
      camera_.azimuth = -M_PI / 4;
      camera_.elevation = 0.6;
      break;
  }
}

void ViewController::OrbitPixels(double dx, double dy) {
  camera_.Orbit(-dx * kOrbitRadPerPixel, dy * kOrbitRadPerPixel);
}

void ViewController::PanPixels(double dx, double dy, int height) {
  // One pixel moves the target by the view height at the target's depth / height.
  const double per_px = 2.0 * std::tan(0.5 * camera_.fov_y) / std::max(1, height);
  camera_.Pan(-dx * per_px, dy * per_px);
}

void ViewController::ZoomSteps(double steps) { camera_.Zoom(std::pow(kZoomPerStep, steps)); }

ViewProjection ViewController::Matrices(int width, int height) const {
  ViewProjection vp;
  vp.width = std::max(1, width);
  vp.height = std::max(1, height);
  vp.view = camera_.View();
  vp.projection = camera_.Projection(static_cast<double>(vp.width) / vp.height);
  return vp;
}

}  // namespace tendril::app
