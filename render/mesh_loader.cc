#include "render/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdlib>
#include <filesystem>

namespace tendril::render {

bool LoadMesh(const std::string& path, MeshData* mesh, std::string* error) {
  *mesh = MeshData();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *error = path + ": no such mesh file";
    return false;
  }
  Assimp::Importer importer;
  // PreTransformVertices bakes the node hierarchy, so every mesh is in file coordinates.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    *error = path + ": cannot read mesh: " + importer.GetErrorString();
    return false;
  }
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* src = scene->mMeshes[mi];
    if (!(src->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !src->HasNormals()) continue;
    const uint32_t base = mesh->positions.size();
    for (unsigned v = 0; v < src->mNumVertices; ++v) {
      const aiVector3D& p = src->mVertices[v];
      const aiVector3D& n = src->mNormals[v];
      mesh->positions.emplace_back(p.x, p.y, p.z);
      Eigen::Vector3f normal(n.x, n.y, n.z);
      mesh->normals.push_back(normal.norm() > 0 ? normal.normalized() : Eigen::Vector3f::UnitZ());
    }
    for (unsigned f = 0; f < src->mNumFaces; ++f) {
      const aiFace& face = src->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) mesh->indices.push_back(base + face.mIndices[k]);
    }
  }
  if (mesh->empty()) {
    *error = path + ": mesh file contains no triangles";
    *mesh = MeshData();
    return false;
  }
  for (const Eigen::Vector3f& p : mesh->positions) {
    if (!p.allFinite()) {
      *error = path + ": mesh has non-finite vertex coordinates";
      *mesh = MeshData();
      return false;
    }
  }
  return true;
}

std::string AssetPath(const std::string& name) {
  if (name.empty() || name.front() == '/') return name;
  const char* env = std::getenv("TENDRIL_ASSET_DIR");
  const std::string dir = env && *env ? env : TENDRIL_ASSET_DIR;
  return dir + "/" + name;
}

}  // namespace tendril::render
