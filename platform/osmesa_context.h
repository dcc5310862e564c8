// The one file that talks to OSMesa: an offscreen GL 3.3 core context with its own RGBA buffer,
// for headless screenshots and tests. No display, no X, no GLFW.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "platform/gl_context.h"

struct osmesa_context;  // OSMesaContext from GL/osmesa.h, kept out of this header

namespace tendril::app {

class OsMesaContext : public GlContext {
 public:
  // Creates a width x height context, makes it current and loads glad through
  // OSMesaGetProcAddress. Null with *error on failure.
  static std::unique_ptr<OsMesaContext> Create(int width, int height, std::string* error);
  ~OsMesaContext() override;
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  bool MakeCurrent() override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  // "renderer, GL version" of the context, for logs.
  std::string Description() const override;

 private:
  OsMesaContext() = default;
  osmesa_context* context_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace tendril::app
