#include "render/mesh.h"

#include <cmath>

namespace tendril::render {

namespace {
constexpr float kPi = 3.14159265358979f;

// A ring of `slices` vertices around axis z of (origin, x, y) with radius r, normals outward.
void AddRing(MeshData* m, const Eigen::Vector3f& o, const Eigen::Vector3f& x,
             const Eigen::Vector3f& y, float r, int slices) {
  for (int k = 0; k <= slices; ++k) {
    const float a = 2 * kPi * k / slices;
    const Eigen::Vector3f n = std::cos(a) * x + std::sin(a) * y;
    m->positions.push_back(o + r * n);
    m->normals.push_back(n);
  }
}

// Triangles between two consecutive rings starting at vertex a and b (slices+1 vertices each).
void Stitch(MeshData* m, uint32_t a, uint32_t b, int slices) {
  for (int k = 0; k < slices; ++k) {
    m->indices.insert(m->indices.end(), {a + k, a + k + 1, b + k + 1, a + k, b + k + 1, b + k});
  }
}

// Flat disc at height z with normal +z (up) or -z.
void AddDisc(MeshData* m, float z, bool up, int slices) {
  const uint32_t c = m->positions.size();
  const Eigen::Vector3f n(0, 0, up ? 1.f : -1.f);
  m->positions.emplace_back(0, 0, z);
  m->normals.push_back(n);
  for (int k = 0; k <= slices; ++k) {
    const float a = 2 * kPi * k / slices;
    m->positions.emplace_back(std::cos(a), std::sin(a), z);
    m->normals.push_back(n);
  }
  for (int k = 0; k < slices; ++k) {
    if (up) {
      m->indices.insert(m->indices.end(), {c, c + 1 + k, c + 2 + k});
    } else {
      m->indices.insert(m->indices.end(), {c, c + 2 + k, c + 1 + k});
    }
  }
}
}  // namespace

void MeshData::Append(const MeshData& other) {
  const uint32_t base = positions.size();
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  for (uint32_t i : other.indices) indices.push_back(base + i);
}

MeshData MakeSphere(int slices, int stacks) {
  MeshData m;
  for (int i = 0; i <= stacks; ++i) {
    const float t = kPi * i / stacks;  // from the north pole
    for (int k = 0; k <= slices; ++k) {
      const float a = 2 * kPi * k / slices;
      const Eigen::Vector3f n(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
      m.positions.push_back(n);
      m.normals.push_back(n);
    }
  }
  for (int i = 0; i < stacks; ++i) {
    const uint32_t a = i * (slices + 1), b = (i + 1) * (slices + 1);
    // Rings run from top to bottom, so swap to keep the winding counter-clockwise outside.
    Stitch(&m, b, a, slices);
  }
  return m;
}

MeshData MakeCylinder(int slices) {
  MeshData m;
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY();
  AddRing(&m, Eigen::Vector3f::Zero(), x, y, 1, slices);
  AddRing(&m, Eigen::Vector3f::UnitZ(), x, y, 1, slices);
  Stitch(&m, 0, slices + 1, slices);
  AddDisc(&m, 0, false, slices);
  AddDisc(&m, 1, true, slices);
  return m;
}

MeshData MakeCone(int slices) {
  MeshData m;
  const float s = 1.0f / std::sqrt(2.0f);  // slant normal of a 45 degree cone
  for (int k = 0; k <= slices; ++k) {
    const float a = 2 * kPi * (k + 0.5f) / slices;
    const Eigen::Vector3f n(s * std::cos(a), s * std::sin(a), s);
    m.positions.emplace_back(std::cos(2 * kPi * k / slices), std::sin(2 * kPi * k / slices), 0);
    m.normals.push_back(n);
    m.positions.emplace_back(0, 0, 1);
    m.normals.push_back(n);
  }
  for (int k = 0; k < slices; ++k) {
    const uint32_t b = 2 * k;
    m.indices.insert(m.indices.end(), {b, b + 2, b + 1});
  }
  AddDisc(&m, 0, false, slices);
  return m;
}

MeshData MakeBox(const Eigen::Vector3f& half) {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      const Eigen::Vector3f u = Eigen::Vector3f::Unit((axis + 1) % 3) * sign;
      const Eigen::Vector3f v = n.cross(u);
      const uint32_t b = m.positions.size();
      for (int c = 0; c < 4; ++c) {
        const float su = (c == 1 || c == 2) ? 1.f : -1.f, sv = (c >= 2) ? 1.f : -1.f;
        m.positions.push_back((n + su * u + sv * v).cwiseProduct(half));
        m.normals.push_back(n);
      }
      m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
  }
  return m;
}

MeshData MakeTube(const std::vector<Vec3>& points, double radius, int slices) {
  MeshData m;
  const int n = points.size();
  if (n < 2) return m;
  // Initial normal: any direction perpendicular to the first tangent.
  Vec3 t = (points[1] - points[0]).normalized();
  Vec3 x = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  x = (x - x.dot(t) * t).normalized();
  for (int i = 0; i < n; ++i) {
    // Tangent: central difference inside, one-sided at the ends.
    const Vec3 d = points[std::min(i + 1, n - 1)] - points[std::max(i - 1, 0)];
    if (d.norm() > 1e-12) {
      const Vec3 t_new = d.normalized();
      // Parallel transport of x from the previous tangent to the new one.
      x = (x - x.dot(t_new) * t_new).normalized();
      t = t_new;
    }
    const Vec3 y = t.cross(x);
    AddRing(&m, points[i].cast<float>(), x.cast<float>(), y.cast<float>(), radius, slices);
    if (i > 0) Stitch(&m, (i - 1) * (slices + 1), i * (slices + 1), slices);
  }
  return m;
}

}  // namespace tendril::render
