#include "render/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <vector>

#include "render/colormap.h"
#include "render/gl.h"
#include "render/gl_resources.h"
#include "render/mesh_loader.h"
#include "render/shaders.h"

namespace tendril::render {

namespace {

using Mat4f = Eigen::Matrix4f;
using Vec3f = Eigen::Vector3f;

// A file mesh on the GPU with its bounding sphere (file coordinates), or a failed load.
struct CachedMesh {
  std::unique_ptr<GpuMesh> gpu;  // null when the file could not be loaded
  Vec3f center = Vec3f::Zero();
  float radius = 1;
  MeshData data;  // kept for the offset surfaces of rho0 bands
};

using Vec4f = Eigen::Vector4f;
const Vec4f kNoClip(0, 0, 0, 1);
constexpr float kCutAwayAlpha = 0.22f;  // the near half of a mesh that encloses the arm

// Model matrix mapping the unit z-axis primitive onto the segment from `origin` along `dir`.
Mat4f AlongAxis(const Vec3& origin, const Vec3& dir, double radius, double length) {
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(origin);
  t.rotate(Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), dir.normalized()));
  t.scale(Vec3(radius, radius, length));
  return t.matrix().cast<float>();
}

Mat4f Scaled(const Iso3& pose, const Vec3& scale) {
  Eigen::Affine3d t(pose.matrix());
  t.scale(scale);
  return t.matrix().cast<float>();
}

Mat4f SphereAt(const Vec3& center, double radius) {
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(center);
  t.scale(radius);
  return t.matrix().cast<float>();
}

void AddLine(std::vector<ColoredVertex>* v, const Vec3& a, const Vec3& b, const Color& c) {
  v->push_back({a.cast<float>(), c});
  v->push_back({b.cast<float>(), c});
}

void AddPolyline(std::vector<ColoredVertex>* v, const ScenePolyline& line) {
  for (size_t i = 1; i < line.points.size(); ++i) {
    AddLine(v, line.points[i - 1], line.points[i], line.color);
  }
}

// Two triangles of a screen-space quad, given in normalised device coordinates.
void AddQuad(std::vector<ColoredVertex>* v, float x0, float y0, float x1, float y1, const Color& c0,
             const Color& c1) {  // c0 at y0, c1 at y1
  const ColoredVertex a{{x0, y0, 0}, c0}, b{{x1, y0, 0}, c0}, c{{x1, y1, 0}, c1},
      d{{x0, y1, 0}, c1};
  v->insert(v->end(), {a, b, c, a, c, d});
}

}  // namespace

PixelRect LegendRect(int width, int height, int inset_right, int inset_bottom) {
  const int bar = std::max(8, height / 32);
  const int free_height = std::max(height / 4, height - std::max(0, inset_bottom));
  PixelRect r;
  r.x1 = std::max(bar, width - std::max(0, inset_right)) - std::max(10, height / 24);
  r.x0 = r.x1 - bar;
  r.y0 = static_cast<int>(0.15 * height);
  r.y1 = std::max(r.y0 + bar, static_cast<int>(0.85 * free_height));
  return r;
}

struct Renderer::Impl {
  RenderOptions options;
  ShaderProgram lit, colored;
  GpuMesh sphere, cylinder, cone, box;
  std::vector<std::unique_ptr<GpuMesh>> tubes;       // one per arm segment, reused every frame
  std::vector<std::unique_ptr<GpuMesh>> path_tubes;  // one per tube path, reused every frame
  GpuColored lines, slice, overlay;
  std::map<std::string, CachedMesh> mesh_cache;
  std::map<std::string, std::unique_ptr<GpuMesh>> band_cache;  // by path, scale and offset
  std::vector<std::unique_ptr<GpuMesh>> capsule_meshes;        // rebuilt every frame
  // Multisampled offscreen buffer; resolved into the caller's framebuffer.
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  int msaa_width = 0, msaa_height = 0, samples = 0;
  bool reported_gl_error = false;
  Mat4f view_projection = Mat4f::Identity();

  ~Impl() { ReleaseMsaa(); }

  void ReleaseMsaa() {
    if (msaa_fbo) glDeleteFramebuffers(1, &msaa_fbo);
    if (msaa_color) glDeleteRenderbuffers(1, &msaa_color);
    if (msaa_depth) glDeleteRenderbuffers(1, &msaa_depth);
    msaa_fbo = msaa_color = msaa_depth = 0;
  }

  // (Re)creates the MSAA buffer for width x height; false leaves MSAA off.
  bool EnsureMsaa(int width, int height) {
    if (options.samples <= 1) return false;
    if (msaa_fbo && msaa_width == width && msaa_height == height) return samples > 1;
    ReleaseMsaa();
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::min(options.samples, static_cast<int>(max_samples));
    if (samples <= 1) return false;
    glGenFramebuffers(1, &msaa_fbo);
    glGenRenderbuffers(1, &msaa_color);
    glGenRenderbuffers(1, &msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    msaa_width = width;
    msaa_height = height;
    if (!complete) {
      std::cerr << "tendril render: multisampled framebuffer incomplete; drawing without MSAA\n";
      ReleaseMsaa();
      samples = 0;
      options.samples = 0;
    }
    return complete;
  }

  // Loads a file mesh once; failures are reported once and remembered.
  const CachedMesh& Mesh(const std::string& path) {
    auto it = mesh_cache.find(path);
    if (it != mesh_cache.end()) return it->second;
    CachedMesh& cached = mesh_cache[path];
    MeshData data;
    std::string error;
    if (!LoadMesh(AssetPath(path), &data, &error)) {
      std::cerr << "tendril render: " << error << "; drawing a primitive instead\n";
      return cached;
    }
    Eigen::AlignedBox3f bounds;
    for (const Vec3f& p : data.positions) bounds.extend(p);
    cached.center = bounds.center();
    cached.radius = std::max(1e-6f, 0.5f * bounds.diagonal().norm());
    cached.gpu = std::make_unique<GpuMesh>();
    cached.gpu->Upload(data);
    cached.data = std::move(data);
    return cached;
  }

  // The rho0 band of a file mesh: its surface offset by m.influence_radius (OffsetMesh: the
  // vertices pushed out along their averaged normals, an approximation for drawing), in the
  // mesh frame [m]; null when the file did not load.
  const GpuMesh* BandMesh(const SceneMesh& m) {
    const CachedMesh& cached = Mesh(m.path);
    if (!cached.gpu) return nullptr;
    char key[96];
    std::snprintf(key, sizeof key, "|%.9g|%.9g|%.9g|%.9g", m.scale.x(), m.scale.y(), m.scale.z(),
                  m.influence_radius);
    std::unique_ptr<GpuMesh>& band = band_cache[m.path + key];
    if (!band) {
      if (band_cache.size() > 32) {  // rho0 or a scale edited many times: start over
        band_cache.clear();
        return BandMesh(m);
      }
      band = std::make_unique<GpuMesh>();
      band->Upload(
          OffsetMesh(cached.data, m.scale.cast<float>(), static_cast<float>(m.influence_radius)));
    }
    return band.get();
  }

  void SetClip(const Vec4f& plane) { glUniform4fv(lit.Uniform("u_clip"), 1, plane.data()); }

  // The plane through a mesh's middle facing the camera; `keep_far` keeps the half behind it
  // (the cut-away mesh's opaque part), else the half in front of it.
  Vec4f CutPlane(const SceneMesh& m, const Camera& camera, bool keep_far) {
    const CachedMesh* cached = m.path.empty() ? nullptr : &Mesh(m.path);
    const Vec3 local = cached && cached->gpu
                           ? Vec3(cached->center.cast<double>().cwiseProduct(m.scale))
                           : Vec3::Zero();
    const Vec3 c = m.pose * local;
    Vec3 n = (c - camera.Eye()).normalized();
    if (!keep_far) n = -n;
    return Vec4f(n.x(), n.y(), n.z(), -n.dot(c));
  }

  // A mesh obstacle, a base part or a box (the fallback), opaque, as scene.meshes has it.
  void DrawSceneMesh(const SceneMesh& m, const Color& color) {
    const CachedMesh* cached = m.path.empty() ? nullptr : &Mesh(m.path);
    if (cached && cached->gpu) {
      DrawLit(*cached->gpu, Scaled(m.pose, m.scale), color);
    } else {
      DrawLit(box, Scaled(m.pose, m.fallback_box), color);
    }
  }

  // The capsule of `radius` around a..b, uploaded into capsule_meshes[slot].
  void DrawCapsule(size_t slot, const Vec3& a, const Vec3& b, double radius, const Color& color) {
    if (capsule_meshes.size() <= slot) capsule_meshes.resize(slot + 1);
    if (!capsule_meshes[slot]) capsule_meshes[slot] = std::make_unique<GpuMesh>();
    const double length = (b - a).norm();
    capsule_meshes[slot]->Upload(MakeCapsule(length, radius, 32, 16), GL_STREAM_DRAW);
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    t.translate(a);
    if (length > 1e-12) t.rotate(Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), b - a));
    DrawLit(*capsule_meshes[slot], t.matrix().cast<float>(), color);
  }

  // The rho0 bands of the kinds that are not spheres (meshes, boxes, capsules; point sets are
  // spheres with shell_union) and the translucent near halves of cut-away meshes, front faces
  // only. Inside DrawTranslucent: blending on, depth writes off.
  void DrawKindBands(const Scene& scene, const Camera& camera) {
    lit.Use();
    glEnable(GL_CULL_FACE);
    for (const SceneMesh& m : scene.meshes) {
      if (!(m.influence_radius > 0)) continue;
      // Only the far half of an enclosing mesh's band: the near one would veil the arm.
      SetClip(m.cut_away ? CutPlane(m, camera, true) : kNoClip);
      const GpuMesh* band = m.path.empty() ? nullptr : BandMesh(m);
      if (band) {
        DrawLit(*band, Scaled(m.pose, Vec3::Ones()), m.shell_color);
      } else {  // a box: the box grown by rho0 (its rounded edges drawn square)
        DrawLit(box, Scaled(m.pose, m.fallback_box + Vec3::Constant(2 * m.influence_radius)),
                m.shell_color);
      }
    }
    for (const SceneMesh& m : scene.meshes) {
      if (!m.cut_away) continue;
      SetClip(CutPlane(m, camera, false));
      Color c = m.color;
      c[3] = kCutAwayAlpha;
      DrawSceneMesh(m, c);
    }
    SetClip(kNoClip);
    size_t slot = scene.capsules.size();  // after the opaque pass' slots
    for (const SceneCapsule& cap : scene.capsules) {
      if (cap.influence_radius > 0) {
        DrawCapsule(slot++, cap.a, cap.b, cap.radius + cap.influence_radius, cap.shell_color);
      }
    }
    glDisable(GL_CULL_FACE);
  }

  // The shells of a point set's balls as the one surface of their union: nearest first with
  // depth writes, so that each pixel gets the front-most shell only (one translucent layer).
  // Last in the translucent pass, as it writes depth.
  void DrawUnionShells(const Scene& scene, const Camera& camera) {
    std::vector<const SceneObstacle*> shells;
    for (const SceneObstacle& ob : scene.obstacles) {
      if (ob.shell_union && ob.influence_radius > 0) shells.push_back(&ob);
    }
    if (shells.empty()) return;
    const Vec3 eye = camera.Eye();
    std::sort(shells.begin(), shells.end(), [&](const SceneObstacle* a, const SceneObstacle* b) {
      return (a->center - eye).squaredNorm() < (b->center - eye).squaredNorm();
    });
    lit.Use();
    glEnable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    for (const SceneObstacle* ob : shells) {
      DrawLit(sphere, SphereAt(ob->center, ob->radius + ob->influence_radius), ob->shell_color);
    }
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
  }

  void DrawLit(const GpuMesh& mesh, const Mat4f& model, const Color& color) {
    const Eigen::Matrix3f normal = model.topLeftCorner<3, 3>().inverse().transpose();
    glUniformMatrix4fv(lit.Uniform("u_model"), 1, GL_FALSE, model.data());
    glUniformMatrix3fv(lit.Uniform("u_normal_matrix"), 1, GL_FALSE, normal.data());
    glUniform4fv(lit.Uniform("u_color"), 1, color.data());
    mesh.Draw();
  }

  void DrawArrow(const SceneArrow& arrow) {
    const double length = arrow.vector.norm();
    if (!(length > 1e-6)) return;
    const Vec3 dir = arrow.vector / length;
    const double shaft = std::clamp(0.04 * length, 0.00015, 0.004);
    const double head = std::min(0.35 * length, 6 * shaft);
    DrawLit(cylinder, AlongAxis(arrow.origin, dir, shaft, length - head), arrow.color);
    DrawLit(cone, AlongAxis(arrow.origin + (length - head) * dir, dir, 2.4 * shaft, head),
            arrow.color);
  }

  void DrawOpaque(const Scene& scene, const Camera& camera) {
    lit.Use();
    glUniformMatrix4fv(lit.Uniform("u_view_projection"), 1, GL_FALSE, view_projection.data());
    const Vec3f eye = camera.Eye().cast<float>();
    glUniform3fv(lit.Uniform("u_eye"), 1, eye.data());
    const Vec3f key = Vec3f(0.4f, -0.3f, 1.0f).normalized();
    glUniform3fv(lit.Uniform("u_key_direction"), 1, key.data());
    SetClip(kNoClip);

    // World axes at the origin: x red, y green, z blue.
    if (scene.show_axes) {
      const Color axis_color[3] = {
          {0.85f, 0.1f, 0.1f, 1}, {0.1f, 0.65f, 0.1f, 1}, {0.1f, 0.25f, 0.9f, 1}};
      for (int k = 0; k < 3; ++k) {
        DrawArrow({Vec3::Zero(), scene.axes_length * Vec3::Unit(k), axis_color[k]});
      }
    }
    // Base assembly, environment and obstacle meshes; a box where a mesh is missing (or none
    // is named: a box obstacle).
    // A mesh that encloses the arm: here only its half behind its middle (DrawKindBands adds
    // the near half translucent).
    for (const SceneMesh& m : scene.meshes) {
      if (m.cut_away) SetClip(CutPlane(m, camera, true));
      DrawSceneMesh(m, m.color);
      if (m.cut_away) SetClip(kNoClip);
    }
    for (size_t i = 0; i < scene.capsules.size(); ++i) {
      const SceneCapsule& cap = scene.capsules[i];
      DrawCapsule(i, cap.a, cap.b, cap.radius, cap.color);
    }
    // Arm: a tube per segment, a rounded tip, rings at the segment ends.
    if (tubes.size() < scene.segments.size()) tubes.resize(scene.segments.size());
    for (size_t i = 0; i < scene.segments.size(); ++i) {
      const SceneSegment& seg = scene.segments[i];
      if (seg.backbone.size() < 2) continue;
      if (!tubes[i]) tubes[i] = std::make_unique<GpuMesh>();
      tubes[i]->Upload(MakeTube(seg.backbone, seg.body_radius, options.tube_slices),
                       GL_STREAM_DRAW);
      DrawLit(*tubes[i], Mat4f::Identity(), seg.color);
      if (i + 1 == scene.segments.size()) {
        DrawLit(sphere, SphereAt(seg.backbone.back(), seg.body_radius), seg.color);
      }
    }
    for (const SceneRing& ring : scene.rings) {
      Iso3 pose = ring.pose;
      pose.translate(Vec3(0, 0, -0.12 * ring.radius));
      DrawLit(cylinder, Scaled(pose, Vec3(ring.radius, ring.radius, 0.24 * ring.radius)),
              ring.color);
    }
    // Obstacles: the mesh scaled onto the proxy sphere, or the sphere itself.
    for (const SceneObstacle& ob : scene.obstacles) {
      const CachedMesh* cached = ob.mesh_path.empty() ? nullptr : &Mesh(ob.mesh_path);
      if (cached && cached->gpu) {
        Eigen::Affine3d t = Eigen::Affine3d::Identity();
        t.translate(ob.center);
        t.scale(ob.radius / cached->radius);
        t.translate(-cached->center.cast<double>());
        DrawLit(*cached->gpu, t.matrix().cast<float>(), ob.color);
      } else {
        DrawLit(sphere, SphereAt(ob.center, ob.radius), ob.color);
      }
    }
    if (scene.has_target) {
      DrawLit(sphere, SphereAt(scene.target, scene.target_radius), scene.target_color);
    }
    for (const ScenePsp& psp : scene.psps) {
      DrawLit(sphere, SphereAt(psp.position, psp.radius), {0.95f, 0.8f, 0.1f, 1});
      DrawArrow(psp.repulsion);
    }
    if (scene.slice.visible) {
      for (const SceneArrow& a : scene.slice.arrows) DrawArrow(a);
    }
  }

  // The tube paths of one kind: opaque ones with the opaque scene, translucent ones after the
  // translucent pass (front faces only, depth not written, so the arm shows through a ghost).
  void DrawTubePaths(const Scene& scene, bool translucent) {
    if (path_tubes.size() < scene.tube_paths.size()) path_tubes.resize(scene.tube_paths.size());
    bool any = false;
    for (size_t i = 0; i < scene.tube_paths.size(); ++i) {
      const SceneTubePath& p = scene.tube_paths[i];
      if (p.points.size() < 2 || (p.color[3] < 1.0f) != translucent) continue;
      if (!any) {
        any = true;
        lit.Use();
        glUniformMatrix4fv(lit.Uniform("u_view_projection"), 1, GL_FALSE, view_projection.data());
        if (translucent) {
          glEnable(GL_BLEND);
          glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
          glDepthMask(GL_FALSE);
          glEnable(GL_CULL_FACE);
        }
      }
      if (!path_tubes[i]) path_tubes[i] = std::make_unique<GpuMesh>();
      path_tubes[i]->Upload(MakeTube(p.points, p.radius, 12), GL_STREAM_DRAW);
      DrawLit(*path_tubes[i], Mat4f::Identity(), p.color);
      if (p.end_ball_radius > 0) {
        DrawLit(sphere, SphereAt(p.points.back(), p.end_ball_radius), p.color);
      }
    }
    if (any && translucent) {
      glDisable(GL_CULL_FACE);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
    }
  }

  void DrawLines(const Scene& scene) {
    std::vector<ColoredVertex> v;
    if (scene.show_ground) {
      const double h = scene.ground_half_extent, s = scene.ground_spacing;
      const double z = scene.ground_height;
      const int n = static_cast<int>(std::floor(h / s));
      for (int i = -n; i <= n; ++i) {
        const Color c = i == 0 ? Color(0.55f, 0.56f, 0.6f, 1) : Color(0.75f, 0.76f, 0.79f, 1);
        AddLine(&v, Vec3(i * s, -h, z), Vec3(i * s, h, z), c);
        AddLine(&v, Vec3(-h, i * s, z), Vec3(h, i * s, z), c);
      }
    }
    for (const ScenePolyline& t : scene.tendons) AddPolyline(&v, t);
    AddPolyline(&v, scene.target_path);
    if (v.empty()) return;
    lines.Upload(v);
    colored.Use();
    glUniformMatrix4fv(colored.Uniform("u_mvp"), 1, GL_FALSE, view_projection.data());
    lines.Draw(GL_LINES);
  }

  // Translucent pass: the field slice, then influence shells far to near.
  void DrawTranslucent(const Scene& scene, const Camera& camera) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    const FieldSlice& fs = scene.slice;
    if (fs.visible && fs.nu >= 2 && fs.nv >= 2 &&
        static_cast<int>(fs.value.size()) == fs.nu * fs.nv) {
      const float range = std::max(1e-12f, fs.value_max - fs.value_min);
      auto node = [&](int iu, int iv) {
        const Vec3 local(fs.half_u * (2.0 * iu / (fs.nu - 1) - 1),
                         fs.half_v * (2.0 * iv / (fs.nv - 1) - 1), 0);
        Color c = Viridis((fs.value[iv * fs.nu + iu] - fs.value_min) / range);
        c[3] = fs.alpha;
        return ColoredVertex{(fs.pose * local).cast<float>(), c};
      };
      std::vector<ColoredVertex> v;
      for (int iv = 0; iv + 1 < fs.nv; ++iv) {
        for (int iu = 0; iu + 1 < fs.nu; ++iu) {
          const ColoredVertex a = node(iu, iv), b = node(iu + 1, iv), c = node(iu + 1, iv + 1),
                              d = node(iu, iv + 1);
          v.insert(v.end(), {a, b, c, a, c, d});
        }
      }
      slice.Upload(v);
      colored.Use();
      glUniformMatrix4fv(colored.Uniform("u_mvp"), 1, GL_FALSE, view_projection.data());
      slice.Draw(GL_TRIANGLES);
    }
    std::vector<const SceneObstacle*> shells;
    for (const SceneObstacle& ob : scene.obstacles) {
      if (ob.influence_radius > 0 && !ob.shell_union) shells.push_back(&ob);
    }
    const Vec3 eye = camera.Eye();
    std::sort(shells.begin(), shells.end(), [&](const SceneObstacle* a, const SceneObstacle* b) {
      return (a->center - eye).squaredNorm() > (b->center - eye).squaredNorm();
    });
    lit.Use();
    glEnable(GL_CULL_FACE);  // front faces only: one translucent layer per shell
    for (const SceneObstacle* ob : shells) {
      DrawLit(sphere, SphereAt(ob->center, ob->radius + ob->influence_radius), ob->shell_color);
    }
    glDisable(GL_CULL_FACE);
    DrawKindBands(scene, camera);
    DrawUnionShells(scene, camera);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // Colour legend of the slice: a vertical viridis bar with a dark frame, in screen space.
  void DrawLegend(const FieldSlice& slice, int width, int height) {
    const PixelRect r =
        LegendRect(width, height, slice.legend_inset_right, slice.legend_inset_bottom);
    auto nx = [&](float x) { return 2.f * x / width - 1.f; };
    auto ny = [&](float y) { return 1.f - 2.f * y / height; };
    std::vector<ColoredVertex> v;
    const Color frame(0.1f, 0.1f, 0.12f, 1);
    AddQuad(&v, nx(r.x0 - 2), ny(r.y1 + 2), nx(r.x1 + 2), ny(r.y0 - 2), frame, frame);
    constexpr int kSteps = 16;
    for (int k = 0; k < kSteps; ++k) {
      const float y_bottom = r.y1 - float(r.y1 - r.y0) * k / kSteps;
      const float y_top = r.y1 - float(r.y1 - r.y0) * (k + 1) / kSteps;
      AddQuad(&v, nx(r.x0), ny(y_bottom), nx(r.x1), ny(y_top), Viridis(float(k) / kSteps),
              Viridis(float(k + 1) / kSteps));
    }
    overlay.Upload(v);
    colored.Use();
    const Mat4f identity = Mat4f::Identity();
    glUniformMatrix4fv(colored.Uniform("u_mvp"), 1, GL_FALSE, identity.data());
    glDisable(GL_DEPTH_TEST);
    overlay.Draw(GL_TRIANGLES);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

int Renderer::samples() const { return impl_->samples; }

bool Renderer::Init(const RenderOptions& options, std::string* error) {
  Impl& im = *impl_;
  im.options = options;
  if (!glCreateShader) {
    *error = "no GL 3.3 core functions loaded (load glad after making a context current)";
    return false;
  }
  if (!im.lit.Build("lit", shaders::kLitVertex, shaders::kLitFragment, error) ||
      !im.colored.Build("colored", shaders::kColoredVertex, shaders::kColoredFragment, error)) {
    return false;
  }
  im.sphere.Upload(MakeSphere(32, 16));
  im.cylinder.Upload(MakeCylinder(20));
  im.cone.Upload(MakeCone(20));
  im.box.Upload(MakeBox(Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
  return true;
}

void Renderer::Draw(const Scene& scene, const Camera& camera, int width, int height) {
  Impl& im = *impl_;
  if (width <= 0 || height <= 0) return;
  GLint target_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target_fbo);
  const bool msaa = im.EnsureMsaa(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa ? im.msaa_fbo : target_fbo);
  glViewport(0, 0, width, height);
  glClearColor(scene.background[0], scene.background[1], scene.background[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  if (msaa) glEnable(GL_MULTISAMPLE);

  im.view_projection = (camera.Projection(double(width) / height) * camera.View()).cast<float>();
  im.DrawLines(scene);
  im.DrawOpaque(scene, camera);
  im.DrawTubePaths(scene, /*translucent=*/false);
  im.DrawTranslucent(scene, camera);
  im.DrawTubePaths(scene, /*translucent=*/true);

  // Resolve into the caller's framebuffer, then draw screen-space overlays there.
  if (msaa) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, im.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_fbo);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, target_fbo);
  if (im.options.legend && scene.slice.visible) im.DrawLegend(scene.slice, width, height);
  glEnable(GL_DEPTH_TEST);
  glBindVertexArray(0);
  glUseProgram(0);

  const GLenum err = glGetError();
  if (err != GL_NO_ERROR && !im.reported_gl_error) {
    std::cerr << "tendril render: GL error 0x" << std::hex << err << std::dec
              << " while drawing a frame\n";
    im.reported_gl_error = true;
  }
}

}  // namespace tendril::render
