// An AABB tree over item boxes, built in linear time without allocation once reserved: items
// sorted along a Morton curve (radix sort), consecutive runs of kLeafSize as leaves, and
// neighbouring nodes paired level by level (docs/ARCHITECTURE.md, Distances). Cheap enough to
// rebuild every frame for a point cloud.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/aabb.h"

namespace tendril {

class Bvh {
 public:
  static constexpr int kLeafSize = 4;
  static constexpr int kMaxDepth = 64;  // traversal stacks of this size always suffice
  struct Node {
    Aabb box;
    int left = -1;  // child nodes; -1 for a leaf
    int right = -1;
    int first = 0;  // leaf: items item(first) .. item(first + count - 1)
    int count = 0;
  };

  // Sizes every buffer for up to `capacity` items (allocates; outside the loop).
  void Reserve(int capacity);
  int capacity() const { return capacity_; }
  // Builds over boxes[0..n): no allocation when n <= capacity(). Throws std::length_error
  // otherwise.
  void Build(const Aabb* boxes, int n);

  int root() const { return root_; }  // -1 when empty
  const Node& node(int i) const { return nodes_[i]; }
  int item(int slot) const { return order_[slot]; }

 private:
  int capacity_ = 0;
  int root_ = -1;
  std::vector<Node> nodes_;
  std::vector<int> order_, order_tmp_;
  std::vector<std::uint32_t> codes_, codes_tmp_;
};

}  // namespace tendril
