// The two obstacle shapes with inner structure: a triangle mesh (a surface in its own frame, with
// its BVH built once) and a point set (balls of one radius, replaced as a whole each frame, its
// BVH rebuilt without allocation) (docs/ARCHITECTURE.md, Distances).
#pragma once

#include <array>
#include <vector>

#include "core/geometry/bvh.h"

namespace tendril {

class TriangleMesh {
 public:
  // Vertices [m] in the mesh frame and triangles as vertex index triples. Throws
  // std::invalid_argument for no triangles, a non-finite vertex or an index out of range.
  TriangleMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles);

  int num_triangles() const { return static_cast<int>(triangles_.size()); }
  const Vec3& vertex(int triangle, int corner) const {
    return vertices_[triangles_[triangle][corner]];
  }
  const Aabb& triangle_box(int t) const { return boxes_[t]; }
  const Bvh& bvh() const { return bvh_; }
  const Aabb& box() const { return bvh_.node(bvh_.root()).box; }  // in the mesh frame

 private:
  std::vector<Vec3> vertices_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Aabb> boxes_;
  Bvh bvh_;
};

class PointSet {
 public:
  // Room for `capacity` points of radius `radius` >= 0 [m] (allocates).
  PointSet(int capacity, double radius);

  // Replaces every point [m] (world frame) and rebuilds the BVH; no allocation. Throws
  // std::length_error over the capacity, std::invalid_argument for a non-finite point.
  void Set(const Vec3* points, int n);

  int size() const { return size_; }
  int capacity() const { return static_cast<int>(points_.size()); }
  double radius() const { return radius_; }
  const Vec3& point(int i) const { return points_[i]; }
  const Bvh& bvh() const { return bvh_; }
  Aabb box() const { return size_ > 0 ? bvh_.node(bvh_.root()).box : Aabb(); }

 private:
  double radius_ = 0;
  int size_ = 0;
  std::vector<Vec3> points_;
  std::vector<Aabb> boxes_;
  Bvh bvh_;
};

}  // namespace tendril
