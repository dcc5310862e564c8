// Publication-style plots drawn with ImGui's draw lists into a headless frame: axes, ticks,
// labels, legend (DejaVu Sans from Debian's fonts-dejavu-core when present).
#pragma once

#include <string>

#include "core/record/figures.h"

namespace tendril::app {

// Renders `plot` at width x height into a PNG. False with *error on failure.
bool RenderPlotPng(const PlotSpec& plot, int width, int height, const std::string& path,
                   std::string* error);

}  // namespace tendril::app
