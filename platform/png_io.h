// PNG files through stb_image / stb_image_write (libstb-dev).
#pragma once

#include <string>

#include "render/image.h"

namespace tendril::app {

// Writes an RGBA PNG; false with *error "<path>: ..." on failure.
bool WritePng(const std::string& path, const render::Image& image, std::string* error);
// Reads a PNG as RGBA; false with *error "<path>: ..." on failure.
bool ReadPng(const std::string& path, render::Image* image, std::string* error);

}  // namespace tendril::app
