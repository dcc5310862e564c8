// Draws a Scene with a Camera into the current GL 3.3 core context. Creates no context: the
// caller (a GLFW window or an OSMesa buffer in app/) makes one current and loads glad first.
#pragma once

#include <memory>
#include <string>

#include "render/camera.h"
#include "render/scene.h"

namespace tendril::render {

struct RenderOptions {
  int samples = 4;       // MSAA samples of the offscreen colour buffer; 0 or 1 disables MSAA
  int tube_slices = 24;  // facets around the arm tube
  bool legend = true;    // colour legend of the field slice (when the slice is visible)
};

// Pixel rectangle of the colour legend in a width x height frame (top-left origin), kept clear of
// `inset_right` pixels at the right and `inset_bottom` at the bottom.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};
PixelRect LegendRect(int width, int height, int inset_right = 0, int inset_bottom = 0);

class Renderer {
 public:
  Renderer();
  ~Renderer();  // the context that Init ran in must still be current
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Compiles shaders and uploads primitives. False with *error when the context cannot.
  bool Init(const RenderOptions& options, std::string* error);
  // Draws the scene into the framebuffer bound on entry (width x height pixels), which stays
  // bound on return, so that panels can be drawn on top.
  void Draw(const Scene& scene, const Camera& camera, int width, int height);
  // MSAA samples actually in use (0 when the context has no multisampled renderbuffers).
  int samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tendril::render
