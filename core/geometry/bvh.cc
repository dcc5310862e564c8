#include "core/geometry/bvh.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tendril {
namespace {

// 10 bits of x, spread to every third bit.
std::uint32_t Spread(std::uint32_t v) {
  v = (v * 0x00010001u) & 0xFF0000FFu;
  v = (v * 0x00000101u) & 0x0F00F00Fu;
  v = (v * 0x00000011u) & 0xC30C30C3u;
  v = (v * 0x00000005u) & 0x49249249u;
  return v;
}

}  // namespace

void Bvh::Reserve(int capacity) {
  capacity_ = std::max(capacity, 0);
  const int leaves = (capacity_ + kLeafSize - 1) / kLeafSize;
  nodes_.resize(2 * leaves + kMaxDepth);  // each level carries at most one odd node
  order_.resize(capacity_);
  order_tmp_.resize(capacity_);
  codes_.resize(capacity_);
  codes_tmp_.resize(capacity_);
}

void Bvh::Build(const Aabb* boxes, int n) {
  if (n > capacity_) {
    throw std::length_error("Bvh: " + std::to_string(n) + " items over the capacity of " +
                            std::to_string(capacity_));
  }
  root_ = -1;
  if (n <= 0) return;
  // 1. Morton codes of the box centres in the centres' bounding box.
  Aabb extent;
  for (int i = 0; i < n; ++i) extent.Extend(boxes[i].Centre());
  const Vec3 size = (extent.hi - extent.lo).cwiseMax(Vec3::Constant(1e-300));
  for (int i = 0; i < n; ++i) {
    const Vec3 u = ((boxes[i].Centre() - extent.lo).cwiseQuotient(size) * 1023.0)
                       .cwiseMax(Vec3::Zero())
                       .cwiseMin(Vec3::Constant(1023.0));
    codes_[i] = (Spread(static_cast<std::uint32_t>(u.x())) << 2) |
                (Spread(static_cast<std::uint32_t>(u.y())) << 1) |
                Spread(static_cast<std::uint32_t>(u.z()));
    order_[i] = i;
  }
  // 2. LSD radix sort of the 30-bit codes, three passes of 10 bits.
  for (int shift = 0; shift < 30; shift += 10) {
    int count[1025] = {};
    for (int i = 0; i < n; ++i) ++count[((codes_[i] >> shift) & 1023u) + 1];
    for (int b = 0; b < 1024; ++b) count[b + 1] += count[b];
    for (int i = 0; i < n; ++i) {
      const int dst = count[(codes_[i] >> shift) & 1023u]++;
      codes_tmp_[dst] = codes_[i];
      order_tmp_[dst] = order_[i];
    }
    codes_.swap(codes_tmp_);
    order_.swap(order_tmp_);
  }
  // 3. Leaves of consecutive items, then pairs of neighbours up to the root.
  int num = 0;
  for (int first = 0; first < n; first += kLeafSize) {
    Node& leaf = nodes_[num++];
    leaf = Node();
    leaf.first = first;
    leaf.count = std::min(kLeafSize, n - first);
    for (int k = 0; k < leaf.count; ++k) leaf.box.Extend(boxes[order_[first + k]]);
  }
  int level_begin = 0, level_end = num;
  while (level_end - level_begin > 1) {
    for (int i = level_begin; i < level_end; i += 2) {
      if (i + 1 == level_end) {  // an odd node out moves up unchanged
        nodes_[num++] = nodes_[i];
        continue;
      }
      Node& parent = nodes_[num++];
      parent = Node();
      parent.left = i;
      parent.right = i + 1;
      parent.box = nodes_[i].box;
      parent.box.Extend(nodes_[i + 1].box);
    }
    level_begin = level_end;
    level_end = num;
  }
  root_ = num - 1;
}

}  // namespace tendril
