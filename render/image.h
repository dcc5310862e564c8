// An RGBA8 image, rows top first, and readback of the current GL framebuffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tendril::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width*height*4, row 0 at the top

  const uint8_t* At(int x, int y) const { return &rgba[4 * (size_t(y) * width + x)]; }
};

// Reads the current read framebuffer (w x h, from the lower-left corner) into an image with the
// top row first. Needs a current GL context.
Image ReadFramebuffer(int width, int height);

}  // namespace tendril::render
