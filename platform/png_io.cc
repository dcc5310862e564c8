#include "platform/png_io.h"

#include <cstring>

// The stb implementations live in this file only.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>
#include <stb_image_write.h>

namespace tendril::app {

bool WritePng(const std::string& path, const render::Image& image, std::string* error) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != size_t(image.width) * image.height * 4) {
    *error = path + ": refusing to write an empty or inconsistent image";
    return false;
  }
  if (!stbi_write_png(path.c_str(), image.width, image.height, 4, image.rgba.data(),
                      image.width * 4)) {
    *error = path + ": cannot write PNG (does the folder exist and is it writable?)";
    return false;
  }
  return true;
}

bool ReadPng(const std::string& path, render::Image* image, std::string* error) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!data) {
    *error = path + ": cannot read PNG: " + stbi_failure_reason();
    return false;
  }
  image->width = w;
  image->height = h;
  image->rgba.assign(data, data + size_t(w) * h * 4);
  stbi_image_free(data);
  return true;
}

}  // namespace tendril::app
