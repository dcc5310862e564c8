// An open cylinder of triangles around the z axis, for the tests and benchmarks of distances
// inside a tube (docs/ARCHITECTURE.md, Distances): `around` vertices per ring, `along` bands.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "core/geometry/shapes.h"

namespace tendril::testing_meshes {

inline std::shared_ptr<TriangleMesh> CylinderTube(double radius, double z0, double length,
                                                  int around, int along) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  for (int i = 0; i <= along; ++i) {
    for (int j = 0; j < around; ++j) {
      const double ph = 2 * M_PI * j / around;
      v.emplace_back(radius * std::cos(ph), radius * std::sin(ph), z0 + length * i / along);
    }
  }
  for (int i = 0; i < along; ++i) {
    for (int j = 0; j < around; ++j) {
      const int a = i * around + j, b = i * around + (j + 1) % around;
      t.push_back({a, a + around, b});
      t.push_back({b, a + around, b + around});
    }
  }
  return std::make_shared<TriangleMesh>(v, t);
}

}  // namespace tendril::testing_meshes
