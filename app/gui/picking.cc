#include "app/gui/picking.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace tendril::app {
namespace {

// World point of a pixel at normalised device depth z (-1 near, 1 far).
Vec3 Unproject(const ViewProjection& vp, const Vec2& pixel, double z) {
  const Eigen::Vector4d ndc(2.0 * pixel.x() / vp.width - 1.0, 1.0 - 2.0 * pixel.y() / vp.height, z,
                            1.0);
  const Eigen::Vector4d w = (vp.projection * vp.view).inverse() * ndc;
  return w.head<3>() / w.w();
}

Vec3 AxisOf(DragMode mode) {
  switch (mode) {
    case DragMode::kAxisX:
      return Vec3::UnitX();
    case DragMode::kAxisY:
      return Vec3::UnitY();
    case DragMode::kAxisZ:
      return Vec3::UnitZ();
    default:
      return Vec3::UnitX();
  }
}

}  // namespace

Vec3 EyePosition(const ViewProjection& vp) {
  const Mat3 R = vp.view.block<3, 3>(0, 0);
  return -R.transpose() * vp.view.block<3, 1>(0, 3);
}

Vec3 ViewForward(const ViewProjection& vp) {
  return -vp.view.block<1, 3>(2, 0).transpose().normalized();
}

Ray PixelRay(const ViewProjection& vp, const Vec2& pixel) {
  const Vec3 a = Unproject(vp, pixel, -1.0);
  const Vec3 b = Unproject(vp, pixel, 1.0);
  return Ray{a, (b - a).normalized()};
}

std::optional<Vec2> ProjectToPixel(const ViewProjection& vp, const Vec3& world) {
  const Eigen::Vector4d clip = vp.projection * vp.view * world.homogeneous();
  if (clip.w() <= 1e-12) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return Vec2((x + 1.0) * 0.5 * vp.width, (1.0 - y) * 0.5 * vp.height);
}

double WorldPerPixel(const ViewProjection& vp, const Vec3& world) {
  const double depth = std::max(1e-6, (world - EyePosition(vp)).dot(ViewForward(vp)));
  // projection(1,1) = 1 / tan(fov_y / 2): the view height at unit depth is 2 / P(1,1).
  return 2.0 * depth / (vp.projection(1, 1) * vp.height);
}

std::optional<double> RaySphere(const Ray& ray, const Vec3& center, double radius) {
  const Vec3 oc = ray.origin - center;
  const double b = oc.dot(ray.direction);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double sq = std::sqrt(disc);
  const double t0 = -b - sq, t1 = -b + sq;
  if (t1 < 0) return std::nullopt;
  return t0 >= 0 ? t0 : 0.0;  // inside the sphere: hit at the origin
}

std::optional<double> RayPlane(const Ray& ray, const Vec3& point, const Vec3& normal) {
  const double denom = ray.direction.dot(normal);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double t = (point - ray.origin).dot(normal) / denom;
  if (t < 0) return std::nullopt;
  return t;
}

std::optional<double> ClosestOnAxis(const Ray& ray, const Vec3& origin, const Vec3& axis) {
  // Minimise |origin + s*axis - (ray.origin + t*dir)| over s and t.
  const Vec3 w = origin - ray.origin;
  const double b = axis.dot(ray.direction);
  const double denom = 1.0 - b * b;
  if (denom < 1e-6) return std::nullopt;
  const double d = axis.dot(w), e = ray.direction.dot(w);
  return (b * e - d) / denom;
}

SphereHit NearestSphere(const Ray& ray, const std::vector<PickSphere>& spheres) {
  SphereHit best;
  best.t = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < spheres.size(); ++i) {
    const std::optional<double> t = RaySphere(ray, spheres[i].center, spheres[i].radius);
    if (t && *t < best.t) {
      best.index = static_cast<int>(i);
      best.t = *t;
    }
  }
  return best;
}

double PixelDistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

int PickAxisHandle(const ViewProjection& vp, const Vec2& pixel, const Vec3& center, double length,
                   double tolerance_px) {
  const std::optional<Vec2> c = ProjectToPixel(vp, center);
  if (!c) return -1;
  int best = -1;
  double best_d = tolerance_px;
  for (int a = 0; a < 3; ++a) {
    const std::optional<Vec2> e = ProjectToPixel(vp, center + length * Vec3::Unit(a));
    if (!e) continue;
    // A handle seen end-on (along the view) is a dot on the centre: not a handle there, or a
    // click on the object would start an axis drag toward the camera.
    if ((*e - *c).norm() < 2 * tolerance_px) continue;
    // Ignore the part next to the centre, where the three handles overlap.
    const Vec2 from = *c + 0.25 * (*e - *c);
    const double d = PixelDistanceToSegment(pixel, from, *e);
    if (d <= best_d) {
      best = a;
      best_d = d;
    }
  }
  return best;
}

void DragController::Begin(const ViewProjection& vp, const Vec2& pixel, const Vec3& center,
                           DragMode mode) {
  active_ = true;
  center_ = center;
  SetMode(vp, pixel, mode);
}

void DragController::SetMode(const ViewProjection& vp, const Vec2& pixel, DragMode mode) {
  mode_ = mode;
  anchor_ = center_;
  pixel0_ = pixel;
  const Ray ray = PixelRay(vp, pixel);
  switch (mode) {
    case DragMode::kViewPlane: {
      // The plane through the object's centre facing the camera; keep the cursor's offset.
      plane_normal_ = ViewForward(vp);
      const std::optional<double> t = RayPlane(ray, center_, plane_normal_);
      offset_ = t ? Vec3(center_ - ray.At(*t)) : Vec3::Zero();
      break;
    }
    case DragMode::kAxisX:
    case DragMode::kAxisY:
    case DragMode::kAxisZ: {
      axis_ = AxisOf(mode);
      axis_s0_ = ClosestOnAxis(ray, center_, axis_).value_or(0.0);
      break;
    }
    case DragMode::kDepth:
      break;
  }
}

Vec3 DragController::Update(const ViewProjection& vp, const Vec2& pixel) {
  if (!active_) return center_;
  const Ray ray = PixelRay(vp, pixel);
  switch (mode_) {
    case DragMode::kViewPlane: {
      const std::optional<double> t = RayPlane(ray, anchor_ - offset_, plane_normal_);
      if (t) center_ = ray.At(*t) + offset_;
      break;
    }
    case DragMode::kAxisX:
    case DragMode::kAxisY:
    case DragMode::kAxisZ: {
      const std::optional<double> s = ClosestOnAxis(ray, anchor_, axis_);
      if (s) center_ = anchor_ + (*s - axis_s0_) * axis_;
      break;
    }
    case DragMode::kDepth: {
      // Mouse up moves away from the camera, at the world size of a pixel at the object.
      const double up_px = pixel0_.y() - pixel.y();
      center_ = anchor_ + up_px * WorldPerPixel(vp, anchor_) * ViewForward(vp);
      break;
    }
  }
  return center_;
}

}  // namespace tendril::app
