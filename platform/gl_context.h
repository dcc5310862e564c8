// What the drawing code needs of a GL context, whoever made it: the GLFW window of the GUI or the
// offscreen OSMesa buffer of headless frames (docs/ARCHITECTURE.md, Rendering). Both load glad
// when they are created, so a current GlContext is all render/ and the ImGui layer need.
#pragma once

#include <string>

namespace tendril::app {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread; false if it cannot be.
  virtual bool MakeCurrent() = 0;
  // Drawable size [px].
  virtual int width() const = 0;
  virtual int height() const = 0;
  // "GL_RENDERER, GL_VERSION", for logs.
  virtual std::string Description() const = 0;
};

}  // namespace tendril::app
