// Headless frames: an OSMesa context, the scene renderer and the ImGui panels, read back as an
// image. The same scene and panels as the GUI, without a display (no X, GLFW not initialised).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "app/scene/panels.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace tendril::app {

class GlContext;
class ImGuiLayer;

struct ScreenshotOptions {
  int width = 1280;
  int height = 720;
  bool panels = true;  // draw the ImGui panels on top of the scene
  render::RenderOptions render;
};

class HeadlessRenderer {
 public:
  // Null with *error when OSMesa, glad, the renderer or ImGui cannot start.
  static std::unique_ptr<HeadlessRenderer> Create(const ScreenshotOptions& options,
                                                  std::string* error);
  ~HeadlessRenderer();

  // Draws one frame (panels from `panel` when options.panels and panel is non-null).
  render::Image Render(const render::Scene& scene, const render::Camera& camera,
                       const MetricsPanelData* panel);
  // Draws only ImGui content: clears to `background` (RGB in [0,1]) and calls draw(w, h) inside
  // an ImGui frame (two passes on the first frame so auto-sized items can measure themselves).
  render::Image RenderOverlay(const std::function<void(int, int)>& draw, const float* background);
  // Wall time of the last Render: drawing, finishing and reading back [ms].
  double last_frame_ms() const { return last_frame_ms_; }
  // "renderer, GL version" of the context.
  std::string Description() const;
  int samples() const { return renderer_->samples(); }

 private:
  HeadlessRenderer() = default;
  ScreenshotOptions options_;
  std::unique_ptr<GlContext> context_;  // an OSMesa buffer (platform/osmesa_context.h)
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<ImGuiLayer> imgui_;
  double last_frame_ms_ = 0;
  int imgui_frames_ = 0;
};

}  // namespace tendril::app
