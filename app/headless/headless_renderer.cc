#include "app/headless/headless_renderer.h"

#include <chrono>

#include "platform/imgui_layer.h"
#include "platform/osmesa_context.h"
#include "render/gl.h"

namespace tendril::app {

std::unique_ptr<HeadlessRenderer> HeadlessRenderer::Create(const ScreenshotOptions& options,
                                                           std::string* error) {
  std::unique_ptr<HeadlessRenderer> h(new HeadlessRenderer());
  h->options_ = options;
  h->context_ = OsMesaContext::Create(options.width, options.height, error);
  if (!h->context_) return nullptr;
  h->renderer_ = std::make_unique<render::Renderer>();
  if (!h->renderer_->Init(options.render, error)) return nullptr;
  if (options.panels) {
    h->imgui_ = std::make_unique<ImGuiLayer>();
    if (!h->imgui_->Init(error)) return nullptr;
  }
  return h;
}

HeadlessRenderer::~HeadlessRenderer() {
  // GL objects are released in this context; then the context goes.
  if (context_) context_->MakeCurrent();
  imgui_.reset();
  renderer_.reset();
  context_.reset();
}

render::Image HeadlessRenderer::Render(const render::Scene& scene, const render::Camera& camera,
                                       const MetricsPanelData* panel) {
  const auto start = std::chrono::steady_clock::now();
  context_->MakeCurrent();
  const int w = context_->width(), h = context_->height();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  renderer_->Draw(scene, camera, w, h);
  if (imgui_ && panel) {
    for (int pass = 0; pass < 2; ++pass, ++imgui_frames_) {
      imgui_->BeginFrame(w, h, 1.0 / 60);
      DrawMetricsPanel(*panel);
      DrawLegendLabels(*panel, w, h);
      if (pass == 0) {
        imgui_->DiscardFrame();  // layout pass: the panel's rows change between frames
      } else {
        imgui_->EndFrame();
      }
    }
  }
  glFinish();
  render::Image image = render::ReadFramebuffer(w, h);
  last_frame_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return image;
}

render::Image HeadlessRenderer::RenderOverlay(const std::function<void(int, int)>& draw,
                                              const float* background) {
  context_->MakeCurrent();
  const int w = context_->width(), h = context_->height();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  glClearColor(background[0], background[1], background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (imgui_) {
    for (int pass = imgui_frames_ == 0 ? 0 : 1; pass < 2; ++pass, ++imgui_frames_) {
      imgui_->BeginFrame(w, h, 1.0 / 60);
      draw(w, h);
      if (pass == 0) {
        imgui_->DiscardFrame();
      } else {
        imgui_->EndFrame();
      }
    }
  }
  glFinish();
  return render::ReadFramebuffer(w, h);
}

std::string HeadlessRenderer::Description() const { return context_->Description(); }

}  // namespace tendril::app
