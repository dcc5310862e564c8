// Picking and drag maths of the 3-D view: rays from pixels, hits on spheres, planes and axes,
// and a drag controller in the manner of RViz interactive markers (view-aligned plane, axis
// handles, a depth modifier). Pure maths: no GL, no window.
//
// Pixels: x right, y down, origin at the top-left corner of the viewport, continuous (the
// centre of pixel (i, j) is (i + 0.5, j + 0.5)). Matrices follow OpenGL: view = world -> eye
// (the camera looks along -z), projection = eye -> clip.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/base/types.h"
#include "render/camera.h"

namespace tendril::app {

using Vec2 = Eigen::Vector2d;
using Mat4 = Eigen::Matrix4d;

struct ViewProjection {
  Mat4 view = Mat4::Identity();
  Mat4 projection = Mat4::Identity();
  int width = 1;   // viewport [px]
  int height = 1;  // [px]
};

struct Ray {
  Vec3 origin = Vec3::Zero();      // world [m]
  Vec3 direction = Vec3::UnitZ();  // unit
  Vec3 At(double t) const { return origin + t * direction; }
};

// Right-handed look-at and perspective matrices (the conventions of render::Camera).
// The camera's own view and projection maths (render/camera.h).
using render::LookAt;
using render::Perspective;

// The ray from the eye through `pixel` (starting on the near plane).
Ray PixelRay(const ViewProjection& vp, const Vec2& pixel);
// Pixel of a world point; nullopt when it is behind the camera.
std::optional<Vec2> ProjectToPixel(const ViewProjection& vp, const Vec3& world);
// Camera position and forward direction (unit) in world.
Vec3 EyePosition(const ViewProjection& vp);
Vec3 ViewForward(const ViewProjection& vp);
// World length of one pixel at the depth of `world` (for pixel-sized handles and nudges) [m].
double WorldPerPixel(const ViewProjection& vp, const Vec3& world);

// Nearest ray parameter t >= 0 where the ray enters the sphere; nullopt on a miss.
std::optional<double> RaySphere(const Ray& ray, const Vec3& center, double radius);
// Ray parameter of the intersection with the plane through `point` with `normal`; nullopt when
// parallel or behind the origin.
std::optional<double> RayPlane(const Ray& ray, const Vec3& point, const Vec3& normal);
// Parameter s of the point origin + s*axis (axis unit) closest to the ray; nullopt when the ray
// is (nearly) parallel to the axis.
std::optional<double> ClosestOnAxis(const Ray& ray, const Vec3& origin, const Vec3& axis);

struct SphereHit {
  int index = -1;  // into the candidates
  double t = 0;    // ray parameter
};
// The nearest of `spheres` (centre, radius) the ray hits; index -1 when none.
struct PickSphere {
  Vec3 center = Vec3::Zero();
  double radius = 0;
};
SphereHit NearestSphere(const Ray& ray, const std::vector<PickSphere>& spheres);

// Distance in pixels from `pixel` to the segment between two points on screen [px].
double PixelDistanceToSegment(const Vec2& pixel, const Vec2& a, const Vec2& b);
// The axis handle (0 x, 1 y, 2 z) of length `length` [m] drawn from `center` that lies within
// `tolerance_px` of `pixel`, the nearest one; -1 when none.
int PickAxisHandle(const ViewProjection& vp, const Vec2& pixel, const Vec3& center, double length,
                   double tolerance_px);

enum class DragMode {
  kViewPlane,  // on the plane through the grab point facing the camera
  kAxisX,      // along a world axis (handles)
  kAxisY,
  kAxisZ,
  kDepth,  // toward / away from the camera: vertical mouse motion moves in depth
};

// One drag of an object: Begin at the mouse-down pixel, Update for every mouse move. The
// object keeps its offset from the cursor, so it never jumps when grabbed off-centre.
class DragController {
 public:
  void Begin(const ViewProjection& vp, const Vec2& pixel, const Vec3& center, DragMode mode);
  // Switches the constraint mid-drag (e.g. the depth modifier pressed), from where it is now.
  void SetMode(const ViewProjection& vp, const Vec2& pixel, DragMode mode);
  // The object's centre for the cursor at `pixel` (unchanged where the ray misses the plane).
  Vec3 Update(const ViewProjection& vp, const Vec2& pixel);
  void End() { active_ = false; }
  bool active() const { return active_; }
  DragMode mode() const { return mode_; }
  const Vec3& center() const { return center_; }

 private:
  bool active_ = false;
  DragMode mode_ = DragMode::kViewPlane;
  Vec3 center_ = Vec3::Zero();  // current object centre
  Vec3 anchor_ = Vec3::Zero();  // object centre when the mode began
  Vec3 offset_ = Vec3::Zero();  // centre - grab point on the plane (view plane)
  Vec3 plane_normal_ = Vec3::UnitZ();
  Vec3 axis_ = Vec3::UnitX();
  double axis_s0_ = 0;          // axis parameter of the grab
  Vec2 pixel0_ = Vec2::Zero();  // pixel when the mode began
};

}  // namespace tendril::app
