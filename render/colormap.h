// The colour map of field slices and their legend (viridis, piecewise linear).
#pragma once

#include "render/scene.h"

namespace tendril::render {

// Colour of t in [0, 1] (clamped), opaque.
Color Viridis(float t);

}  // namespace tendril::render
