// GLSL 3.30 core sources of the renderer's two programs.
#pragma once

namespace tendril::render::shaders {

// Lit triangles: positions and normals, a uniform colour, key light + hemisphere + headlight.
inline constexpr const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_projection * world;
}
)";

inline constexpr const char* kLitFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
uniform vec4 u_color;
uniform vec3 u_eye;
uniform vec3 u_key_direction;  // toward the key light, unit
uniform vec4 u_clip;  // cut away where dot(u_clip, (world, 1)) < 0; (0, 0, 0, 1) keeps all
out vec4 frag_color;
void main() {
  if (dot(u_clip, vec4(v_world, 1.0)) < 0.0) discard;
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;  // two-sided (shells, open meshes)
  float key = max(dot(n, u_key_direction), 0.0);
  float hemisphere = 0.5 + 0.5 * n.z;
  float head = max(dot(n, v), 0.0);
  vec3 h = normalize(u_key_direction + v);
  float specular = 0.3 * pow(max(dot(n, h), 0.0), 48.0);
  vec3 c = u_color.rgb * (0.18 + 0.22 * hemisphere + 0.5 * key + 0.25 * head) + specular;
  frag_color = vec4(min(c, vec3(1.0)), u_color.a);
}
)";

// Unlit coloured vertices: lines, field slices, screen-space overlays.
inline constexpr const char* kColoredVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
uniform mat4 u_mvp;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

inline constexpr const char* kColoredFragment = R"(#version 330 core
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; }
)";

}  // namespace tendril::render::shaders
