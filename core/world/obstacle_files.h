// Obstacle geometry from files (docs/CONVENTIONS.md, Scenario and robot files): triangle meshes
// through assimp, point sets from .xyz or ASCII .ply files. Errors are ConfigError "file:line:
// what is wrong" (the line 0 when the file as a whole is wrong).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/geometry/shapes.h"

namespace tendril {

// The triangles of every mesh in `path`, in file coordinates times `scale` (> 0).
std::shared_ptr<const TriangleMesh> LoadTriangleMesh(const std::string& path, double scale);
// The points of `path`: ".xyz" (x y z per line, more columns and '#' comments ignored) or
// ".ply" (format ascii 1.0, the x y z properties of its vertex element). More than
// `capacity` points is an error.
std::vector<Vec3> LoadPointFile(const std::string& path, int capacity);

}  // namespace tendril
