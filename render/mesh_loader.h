// Loads triangle meshes from files through assimp (OBJ, STL, PLY, glTF, ...).
#pragma once

#include <string>

#include "render/mesh.h"

namespace tendril::render {

// Loads all meshes in `path`, flattened into one in the file's coordinates (units as authored;
// Tendril's assets are in metres, z up). On failure returns false and sets *error to
// "<path>: <what is wrong>"; *mesh is then left empty. Never throws.
bool LoadMesh(const std::string& path, MeshData* mesh, std::string* error);

// Resolves a path relative to the project's assets/ folder (absolute paths are kept;
// TENDRIL_ASSET_DIR in the environment overrides the source tree's folder).
std::string AssetPath(const std::string& name);

}  // namespace tendril::render
