#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace tendril::render {

namespace {
constexpr double kMaxElevation = 1.55;  // keeps the view's up vector well defined
}

Vec3 Camera::Eye() const {
  const double ce = std::cos(elevation);
  return target +
         distance * Vec3(ce * std::cos(azimuth), ce * std::sin(azimuth), std::sin(elevation));
}

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Perspective(double fov_y, double aspect, double near_plane, double far_plane) {
  const double t = 1.0 / std::tan(0.5 * fov_y);
  const double n = near_plane, f = far_plane;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0 * f * n / (n - f);
  p(3, 2) = -1.0;
  return p;
}

// World z is up.
Eigen::Matrix4d Camera::View() const { return LookAt(Eye(), target, Eigen::Vector3d::UnitZ()); }

Eigen::Matrix4d Camera::Projection(double aspect) const {
  return Perspective(fov_y, aspect, near_plane, far_plane);
}

bool Camera::Project(const Vec3& world, int width, int height, Eigen::Vector2d* pixel) const {
  const Eigen::Vector4d clip = Projection(double(width) / height) * View() * world.homogeneous();
  if (clip.w() <= 0) return false;
  const double x_ndc = clip.x() / clip.w(), y_ndc = clip.y() / clip.w();
  *pixel = Eigen::Vector2d(0.5 * (x_ndc + 1.0) * width, 0.5 * (1.0 - y_ndc) * height);
  return true;
}

void Camera::Orbit(double d_azimuth, double d_elevation) {
  azimuth += d_azimuth;
  elevation = std::clamp(elevation + d_elevation, -kMaxElevation, kMaxElevation);
}

void Camera::Zoom(double factor) { distance = std::clamp(distance * factor, 0.02, 50.0); }

void Camera::Pan(double dx, double dy) {
  const Eigen::Matrix4d v = View();
  const Vec3 right = v.block<1, 3>(0, 0).transpose();
  const Vec3 up = v.block<1, 3>(1, 0).transpose();
  target += distance * (dx * right + dy * up);
}

}  // namespace tendril::render
