#include "core/geometry/shapes.h"

#include <stdexcept>
#include <string>

namespace tendril {

TriangleMesh::TriangleMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  if (triangles_.empty()) throw std::invalid_argument("mesh has no triangles");
  for (size_t i = 0; i < vertices_.size(); ++i) {
    if (!vertices_[i].allFinite()) {
      throw std::invalid_argument("mesh vertex " + std::to_string(i) + " is not finite");
    }
  }
  const int nv = static_cast<int>(vertices_.size());
  boxes_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int v = triangles_[t][c];
      if (v < 0 || v >= nv) {
        throw std::invalid_argument("mesh triangle " + std::to_string(t) + " refers to vertex " +
                                    std::to_string(v) + " of " + std::to_string(nv));
      }
      boxes_[t].Extend(vertices_[v]);
    }
  }
  bvh_.Reserve(num_triangles());
  bvh_.Build(boxes_.data(), num_triangles());
}

PointSet::PointSet(int capacity, double radius) : radius_(radius) {
  if (capacity < 0 || !(radius >= 0)) {
    throw std::invalid_argument("point set needs a capacity >= 0 and a radius >= 0");
  }
  points_.resize(capacity);
  boxes_.resize(capacity);
  bvh_.Reserve(capacity);
}

void PointSet::Set(const Vec3* points, int n) {
  if (n > capacity()) {
    throw std::length_error("point set of " + std::to_string(n) + " points over its capacity of " +
                            std::to_string(capacity()));
  }
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("point " + std::to_string(i) + " is not finite");
    }
    points_[i] = points[i];
    boxes_[i] = PointBox(points[i], radius_);
  }
  size_ = n;
  bvh_.Build(boxes_.data(), n);
}

}  // namespace tendril
