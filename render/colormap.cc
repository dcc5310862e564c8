#include "render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tendril::render {

Color Viridis(float t) {
  static constexpr std::array<std::array<float, 3>, 6> kStops = {{{0.267f, 0.005f, 0.329f},
                                                                  {0.253f, 0.265f, 0.530f},
                                                                  {0.164f, 0.471f, 0.558f},
                                                                  {0.135f, 0.659f, 0.518f},
                                                                  {0.478f, 0.821f, 0.318f},
                                                                  {0.993f, 0.906f, 0.144f}}};
  if (!std::isfinite(t)) t = 0;
  const float x = std::clamp(t, 0.f, 1.f) * (kStops.size() - 1);
  const int i = std::min(static_cast<int>(x), static_cast<int>(kStops.size()) - 2);
  const float f = x - i;
  Color c;
  for (int k = 0; k < 3; ++k) c[k] = (1 - f) * kStops[i][k] + f * kStops[i + 1][k];
  c[3] = 1;
  return c;
}

}  // namespace tendril::render
