// Small RAII wrappers of GL objects used by the renderer. They need the GL context that created
// them to be current when they are destroyed.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "render/gl.h"
#include "render/mesh.h"

namespace tendril::render {

class ShaderProgram {
 public:
  ShaderProgram() = default;
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  // Compiles and links; on failure sets *error to "<name>: <GL info log>".
  bool Build(const std::string& name, const char* vertex, const char* fragment, std::string* error);
  void Use() const { glUseProgram(id_); }
  GLint Uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

// An indexed triangle mesh with attributes position (0) and normal (1).
class GpuMesh {
 public:
  GpuMesh() = default;
  ~GpuMesh();
  GpuMesh(const GpuMesh&) = delete;
  GpuMesh& operator=(const GpuMesh&) = delete;

  void Upload(const MeshData& mesh, GLenum usage = GL_STATIC_DRAW);
  void Draw() const;

 private:
  GLuint vao_ = 0, vbo_ = 0, ebo_ = 0;
  GLsizei count_ = 0;
};

struct ColoredVertex {
  Eigen::Vector3f position;
  Eigen::Vector4f color;
};

// Unindexed vertices with attributes position (0) and colour (1): lines, slices, overlays.
class GpuColored {
 public:
  GpuColored() = default;
  ~GpuColored();
  GpuColored(const GpuColored&) = delete;
  GpuColored& operator=(const GpuColored&) = delete;

  void Upload(const std::vector<ColoredVertex>& vertices);
  void Draw(GLenum mode) const;

 private:
  GLuint vao_ = 0, vbo_ = 0;
  GLsizei count_ = 0;
};

}  // namespace tendril::render
