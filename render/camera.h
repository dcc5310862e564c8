// An orbit camera around a target point in the z-up world, with view and projection matrices.
#pragma once

#include <Eigen/Core>

#include "core/base/types.h"

namespace tendril::render {

// Right-handed look-at view matrix (OpenGL convention: the camera looks down its -z).
Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up);
// OpenGL perspective projection; fov_y in radians, depth mapped to [-1, 1].
Eigen::Matrix4d Perspective(double fov_y, double aspect, double near_plane, double far_plane);

struct Camera {
  Vec3 target{0.0, 0.0, 0.18};  // point looked at [m, world]
  double distance = 0.9;        // eye to target [m]
  double azimuth = -0.9;        // eye direction around world z, from +x toward +y [rad]
  double elevation = 0.45;      // eye height angle above the xy plane [rad], |el| < pi/2
  double fov_y = 0.7854;        // vertical field of view [rad]
  double near_plane = 0.01;     // [m]
  double far_plane = 20.0;      // [m]

  // Eye position in world [m].
  Vec3 Eye() const;
  // World -> eye transform (OpenGL convention: camera looks along -z, y up on screen).
  Eigen::Matrix4d View() const;
  // Eye -> clip perspective transform for width/height aspect.
  Eigen::Matrix4d Projection(double aspect) const;
  // Pixel coordinates (x right, y down from the top-left corner, pixel centres at +0.5) of a
  // world point in a width x height image; false when the point is behind the camera.
  bool Project(const Vec3& world, int width, int height, Eigen::Vector2d* pixel) const;

  // Interaction helpers for the GUI.
  void Orbit(double d_azimuth, double d_elevation);
  void Zoom(double factor);        // distance *= factor
  void Pan(double dx, double dy);  // move target in the view plane, in units of distance
};

}  // namespace tendril::render
