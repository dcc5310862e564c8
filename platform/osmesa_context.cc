// glad first: it defines the GL types and keeps GL/gl.h (pulled in by osmesa.h) out.
#include "render/gl.h"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include "platform/osmesa_context.h"

namespace tendril::app {

std::unique_ptr<OsMesaContext> OsMesaContext::Create(int width, int height, std::string* error) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    *error = "OSMesa: bad buffer size " + std::to_string(width) + "x" + std::to_string(height);
    return nullptr;
  }
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  std::unique_ptr<OsMesaContext> ctx(new OsMesaContext());
  ctx->context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx->context_) {
    *error = "OSMesa: OSMesaCreateContextAttribs failed for a 3.3 core profile context";
    return nullptr;
  }
  ctx->width_ = width;
  ctx->height_ = height;
  ctx->buffer_.resize(size_t(width) * height * 4);
  if (!ctx->MakeCurrent()) {
    *error = "OSMesa: OSMesaMakeCurrent failed";
    return nullptr;
  }
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress));
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
    *error = "OSMesa: glad could not load GL 3.3 core functions (got " +
             std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
             std::to_string(GLAD_VERSION_MINOR(version)) + ")";
    return nullptr;
  }
  return ctx;
}

OsMesaContext::~OsMesaContext() {
  if (!context_) return;
  if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context_);
}

bool OsMesaContext::MakeCurrent() {
  return OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
}

std::string OsMesaContext::Description() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", GL " + (version ? version : "?");
}

}  // namespace tendril::app
