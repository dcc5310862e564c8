// CPU-side triangle meshes and the primitives the renderer builds (spheres, cylinders, cones,
// boxes, tubes along a polyline). No GL here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/base/types.h"

namespace tendril::render {

struct MeshData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // one per position, unit length
  std::vector<uint32_t> indices;         // triangles, counter-clockwise seen from outside

  bool empty() const { return indices.empty(); }
  void Append(const MeshData& other);
};

// Unit sphere (radius 1) centred at the origin.
MeshData MakeSphere(int slices, int stacks);
// Cylinder of radius 1 from z = 0 to z = 1, with caps.
MeshData MakeCylinder(int slices);
// Cone of base radius 1 at z = 0 and apex at z = 1, with a base cap.
MeshData MakeCone(int slices);
// Axis-aligned box with half extents `half`, centred at the origin.
MeshData MakeBox(const Eigen::Vector3f& half);
// Capsule of `radius` around the z axis from z = 0 to z = length (hemispherical ends).
MeshData MakeCapsule(double length, double radius, int slices, int stacks);
// `mesh` scaled by `scale` with every vertex pushed `offset` along its normal, the normals being
// averaged over the triangles that share a position (so that flat-shaded files do not crack
// open): an approximation of the surface at distance `offset`, for drawing (exact for a
// sphere, a little inside the true offset at sharp edges and corners).
MeshData OffsetMesh(const MeshData& mesh, const Eigen::Vector3f& scale, float offset);
// Tube of `radius` along `points` (at least 2), with rotation-minimising frames.
MeshData MakeTube(const std::vector<Vec3>& points, double radius, int slices);

}  // namespace tendril::render
