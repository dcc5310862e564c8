#include "render/gl_resources.h"

#include <cstddef>

namespace tendril::render {

namespace {
bool CompileStage(GLenum stage, const char* source, GLuint* shader, std::string* log) {
  *shader = glCreateShader(stage);
  glShaderSource(*shader, 1, &source, nullptr);
  glCompileShader(*shader);
  GLint ok = 0;
  glGetShaderiv(*shader, GL_COMPILE_STATUS, &ok);
  if (ok) return true;
  char buffer[2048] = {0};
  glGetShaderInfoLog(*shader, sizeof(buffer) - 1, nullptr, buffer);
  *log = std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + buffer;
  return false;
}
}  // namespace

ShaderProgram::~ShaderProgram() {
  if (id_) glDeleteProgram(id_);
}

bool ShaderProgram::Build(const std::string& name, const char* vertex, const char* fragment,
                          std::string* error) {
  GLuint vs = 0, fs = 0;
  std::string log;
  bool ok = CompileStage(GL_VERTEX_SHADER, vertex, &vs, &log) &&
            CompileStage(GL_FRAGMENT_SHADER, fragment, &fs, &log);
  if (ok) {
    id_ = glCreateProgram();
    glAttachShader(id_, vs);
    glAttachShader(id_, fs);
    glLinkProgram(id_);
    GLint linked = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &linked);
    if (!linked) {
      char buffer[2048] = {0};
      glGetProgramInfoLog(id_, sizeof(buffer) - 1, nullptr, buffer);
      log = std::string("link: ") + buffer;
      ok = false;
    }
  }
  if (vs) glDeleteShader(vs);
  if (fs) glDeleteShader(fs);
  if (!ok) *error = "shader program '" + name + "': " + log;
  return ok;
}

GpuMesh::~GpuMesh() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (ebo_) glDeleteBuffers(1, &ebo_);
}

void GpuMesh::Upload(const MeshData& mesh, GLenum usage) {
  if (!vao_) {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glGenBuffers(1, &ebo_);
  }
  // Interleave position and normal.
  std::vector<float> data;
  data.reserve(mesh.positions.size() * 6);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    data.insert(data.end(), mesh.positions[i].data(), mesh.positions[i].data() + 3);
    data.insert(data.end(), mesh.normals[i].data(), mesh.normals[i].data() + 3);
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), usage);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.size() * sizeof(uint32_t), mesh.indices.data(),
               usage);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  count_ = mesh.indices.size();
}

void GpuMesh::Draw() const {
  if (!count_) return;
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

GpuColored::~GpuColored() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
}

void GpuColored::Upload(const std::vector<ColoredVertex>& vertices) {
  if (!vao_) {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
  }
  std::vector<float> data;
  data.reserve(vertices.size() * 7);
  for (const ColoredVertex& v : vertices) {
    data.insert(data.end(), v.position.data(), v.position.data() + 3);
    data.insert(data.end(), v.color.data(), v.color.data() + 4);
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  count_ = vertices.size();
}

void GpuColored::Draw(GLenum mode) const {
  if (!count_) return;
  glBindVertexArray(vao_);
  glDrawArrays(mode, 0, count_);
  glBindVertexArray(0);
}

}  // namespace tendril::render
