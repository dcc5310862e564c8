#include "core/world/obstacle_files.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/base/config_error.h"

namespace tendril {
namespace {

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw ConfigError(path + ":" + std::to_string(line) + ": " + what);
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// One point from the first three numbers of `text` (nan and inf read as such, to be refused
// by the caller); false if there are fewer.
bool ParsePoint(const std::string& text, Vec3* p) {
  const char* at = text.c_str();
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    const double v = std::strtod(at, &end);
    if (end == at) return false;
    (*p)[k] = v;
    at = end;
  }
  return true;
}

void AddPoint(const std::string& path, int line, const Vec3& p, int capacity,
              std::vector<Vec3>* out) {
  if (!p.allFinite()) Fail(path, line, "point is not finite");
  if (static_cast<int>(out->size()) >= capacity) {
    Fail(path, line, "more than the point capacity of " + std::to_string(capacity) + " points");
  }
  out->push_back(p);
}

std::vector<Vec3> LoadXyz(std::ifstream& in, const std::string& path, int capacity) {
  std::vector<Vec3> out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const size_t start = text.find_first_not_of(" \t\r");
    if (start == std::string::npos || text[start] == '#') continue;
    Vec3 p;
    if (!ParsePoint(text, &p)) Fail(path, line, "expected 'x y z'");
    AddPoint(path, line, p, capacity, &out);
  }
  return out;
}

// The header of an ASCII .ply: the vertex count and the columns of x, y and z.
struct PlyHeader {
  long vertices = -1;
  std::array<int, 3> column = {-1, -1, -1};
  int properties = 0;
};

PlyHeader ReadPlyHeader(std::ifstream& in, const std::string& path, int* line) {
  PlyHeader h;
  std::string text;
  bool in_vertex = false;
  if (!std::getline(in, text) || text.rfind("ply", 0) != 0) Fail(path, 1, "not a .ply file");
  for (*line = 2; std::getline(in, text); ++*line) {
    std::istringstream is(text);
    std::string word;
    is >> word;
    if (word == "format") {
      is >> word;
      if (word != "ascii") Fail(path, *line, "only ASCII .ply files are read");
    } else if (word == "element") {
      std::string name;
      is >> name;
      in_vertex = name == "vertex";
      if (in_vertex && !(is >> h.vertices)) Fail(path, *line, "vertex element without a count");
    } else if (word == "property" && in_vertex) {
      std::string type, name;
      is >> type >> name;
      if (type == "list") Fail(path, *line, "list properties of vertices are not read");
      for (int k = 0; k < 3; ++k) {
        if (name == std::string(1, static_cast<char>('x' + k))) h.column[k] = h.properties;
      }
      ++h.properties;
    } else if (word == "end_header") {
      ++*line;
      break;
    }
  }
  if (h.vertices < 0) Fail(path, *line, "no vertex element");
  for (int k = 0; k < 3; ++k) {
    if (h.column[k] < 0) Fail(path, *line, "the vertex element has no x, y and z");
  }
  return h;
}

std::vector<Vec3> LoadPly(std::ifstream& in, const std::string& path, int capacity) {
  int line = 0;
  const PlyHeader h = ReadPlyHeader(in, path, &line);
  if (h.vertices > capacity) {
    Fail(path, line,
         std::to_string(h.vertices) + " points, more than the point capacity of " +
             std::to_string(capacity));
  }
  std::vector<Vec3> out;
  out.reserve(static_cast<size_t>(h.vertices));
  std::string text;
  std::vector<double> row(h.properties);
  for (long v = 0; v < h.vertices; ++v, ++line) {
    if (!std::getline(in, text)) Fail(path, line, "fewer vertices than the header says");
    std::istringstream is(text);
    for (int c = 0; c < h.properties; ++c) {
      if (!(is >> row[c])) Fail(path, line, "expected " + std::to_string(h.properties) + " values");
    }
    AddPoint(path, line, Vec3(row[h.column[0]], row[h.column[1]], row[h.column[2]]), capacity,
             &out);
  }
  return out;
}

}  // namespace

std::shared_ptr<const TriangleMesh> LoadTriangleMesh(const std::string& path, double scale) {
  std::ifstream probe(path);
  if (!probe) Fail(path, 0, "no such mesh file");
  Assimp::Importer importer;
  // PreTransformVertices bakes the node hierarchy, so every mesh is in file coordinates.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr)
    Fail(path, 0, std::string("cannot read mesh: ") + importer.GetErrorString());
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* src = scene->mMeshes[mi];
    if (!(src->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(vertices.size());
    for (unsigned v = 0; v < src->mNumVertices; ++v) {
      const aiVector3D& p = src->mVertices[v];
      const Vec3 x = scale * Vec3(p.x, p.y, p.z);
      if (!x.allFinite()) Fail(path, 0, "mesh has non-finite vertex coordinates");
      vertices.push_back(x);
    }
    for (unsigned f = 0; f < src->mNumFaces; ++f) {
      const aiFace& face = src->mFaces[f];
      if (face.mNumIndices != 3) continue;
      triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                           base + static_cast<int>(face.mIndices[1]),
                           base + static_cast<int>(face.mIndices[2])});
    }
  }
  if (triangles.empty()) Fail(path, 0, "mesh file contains no triangles");
  return std::make_shared<const TriangleMesh>(std::move(vertices), std::move(triangles));
}

std::vector<Vec3> LoadPointFile(const std::string& path, int capacity) {
  std::ifstream in(path);
  if (!in) Fail(path, 0, "no such point file");
  if (EndsWith(path, ".xyz")) return LoadXyz(in, path, capacity);
  if (EndsWith(path, ".ply")) return LoadPly(in, path, capacity);
  Fail(path, 0, "point files are .xyz or .ply");
}

}  // namespace tendril
