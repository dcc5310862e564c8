#include "render/image.h"

#include <cstring>

#include "render/gl.h"

namespace tendril::render {

Image ReadFramebuffer(int width, int height) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(size_t(width) * height * 4);
  std::vector<uint8_t> raw(img.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  // GL rows start at the bottom; images start at the top.
  const size_t row = size_t(width) * 4;
  for (int y = 0; y < height; ++y) {
    std::memcpy(&img.rgba[y * row], &raw[(height - 1 - y) * row], row);
  }
  return img;
}

}  // namespace tendril::render
