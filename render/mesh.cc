#include "render/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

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

namespace tendril::render {

MeshData MakeCapsule(double length, double radius, int slices, int stacks) {
  // The sphere's rings from the north pole, the upper half lifted by `length`; the equator twice
  // (lifted and not), so that the band between them is the cylinder.
  MeshData m;
  const int half = std::max(1, stacks / 2);
  int rows = 0;
  for (int i = 0; i <= 2 * half; ++i) {
    for (int lifted = 1; lifted >= 0; --lifted) {
      if ((i < half && !lifted) || (i > half && lifted)) continue;
      const float t = kPi * i / (2 * half);
      const float z = lifted ? static_cast<float>(length) : 0.f;
      for (int k = 0; k <= slices; ++k) {
        const float a = 2 * kPi * k / slices;
        const Eigen::Vector3f n(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
        m.positions.push_back(static_cast<float>(radius) * n + Eigen::Vector3f(0, 0, z));
        m.normals.push_back(n);
      }
      ++rows;
    }
  }
  for (int r = 0; r + 1 < rows; ++r) {
    Stitch(&m, (r + 1) * (slices + 1), r * (slices + 1), slices);
  }
  return m;
}

MeshData OffsetMesh(const MeshData& mesh, const Eigen::Vector3f& scale, float offset) {
  // Positions within a micrometre share one normal: the area-weighted sum of their triangles'.
  std::map<std::array<long long, 3>, int> weld;
  std::vector<int> group(mesh.positions.size());
  std::vector<Eigen::Vector3f> normal;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f p = mesh.positions[i].cwiseProduct(scale);
    const std::array<long long, 3> key = {std::llround(p.x() * 1e6), std::llround(p.y() * 1e6),
                                          std::llround(p.z() * 1e6)};
    const auto [it, added] = weld.emplace(key, static_cast<int>(normal.size()));
    if (added) normal.push_back(Eigen::Vector3f::Zero());
    group[i] = it->second;
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    const Eigen::Vector3f p0 = mesh.positions[i0].cwiseProduct(scale);
    Eigen::Vector3f n = (mesh.positions[i1].cwiseProduct(scale) - p0)
                            .cross(mesh.positions[i2].cwiseProduct(scale) - p0);
    // Oriented as the file's normals say (outward), whatever the winding.
    if (n.dot(mesh.normals[i0] + mesh.normals[i1] + mesh.normals[i2]) < 0) n = -n;
    for (uint32_t i : {i0, i1, i2}) normal[group[i]] += n;
  }
  MeshData out;
  out.indices = mesh.indices;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    Eigen::Vector3f n = normal[group[i]];
    n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : mesh.normals[i];
    out.positions.push_back(mesh.positions[i].cwiseProduct(scale) + offset * n);
    out.normals.push_back(n);
  }
  return out;
}

}  // namespace tendril::render
