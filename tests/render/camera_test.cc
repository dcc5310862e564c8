// Camera maths: projections of known points in the z-up world.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tendril::render {
namespace {

// Eye on +x at distance 1 looking at the origin, 90 degree vertical field of view.
Camera LookFromPlusX() {
  Camera c;
  c.target = Vec3::Zero();
  c.distance = 1.0;
  c.azimuth = 0;
  c.elevation = 0;
  c.fov_y = M_PI / 2;
  return c;
}

TEST(CameraTest, EyeIsAtDistanceAlongAzimuthAndElevation) {
  Camera c = LookFromPlusX();
  EXPECT_TRUE(c.Eye().isApprox(Vec3(1, 0, 0)));
  c.azimuth = M_PI / 2;
  EXPECT_TRUE(c.Eye().isApprox(Vec3(0, 1, 0), 1e-12));
  c.elevation = M_PI / 4;
  EXPECT_NEAR(c.Eye().z(), std::sqrt(0.5), 1e-12);
}

TEST(CameraTest, TargetProjectsToImageCentre) {
  Camera c = LookFromPlusX();
  c.target = Vec3(0.1, -0.2, 0.3);
  c.azimuth = 0.7;
  c.elevation = 0.4;
  Eigen::Vector2d px;
  ASSERT_TRUE(c.Project(c.target, 640, 480, &px));
  EXPECT_NEAR(px.x(), 320, 1e-9);
  EXPECT_NEAR(px.y(), 240, 1e-9);
}

TEST(CameraTest, WorldZIsUpAndFrameIsRightHanded) {
  // Looking from +x toward the origin with z up, +y must appear on the right (x cross y = z).
  const Camera c = LookFromPlusX();
  Eigen::Vector2d px;
  ASSERT_TRUE(c.Project(Vec3(0, 0.5, 0), 200, 200, &px));
  EXPECT_NEAR(px.x(), 150, 1e-9);  // tan(45 deg) = 1: half a unit is a quarter image
  EXPECT_NEAR(px.y(), 100, 1e-9);
  ASSERT_TRUE(c.Project(Vec3(0, 0, 0.5), 200, 200, &px));
  EXPECT_NEAR(px.x(), 100, 1e-9);
  EXPECT_NEAR(px.y(), 50, 1e-9);  // above the centre: smaller row index
}

TEST(CameraTest, AspectStretchesHorizontally) {
  const Camera c = LookFromPlusX();
  Eigen::Vector2d px;
  ASSERT_TRUE(c.Project(Vec3(0, 0.5, 0), 400, 200, &px));
  EXPECT_NEAR(px.x(), 200 + 0.5 * 100, 1e-9);  // same angle covers the same rows, not columns
}

TEST(CameraTest, PointsBehindTheEyeAreRejected) {
  const Camera c = LookFromPlusX();
  Eigen::Vector2d px;
  EXPECT_FALSE(c.Project(Vec3(2, 0, 0), 100, 100, &px));
}

TEST(CameraTest, NearAndFarPlanesMapToDepthRange) {
  const Camera c = LookFromPlusX();
  const Eigen::Matrix4d p = c.Projection(1.0);
  const Eigen::Vector4d near_clip = p * Eigen::Vector4d(0, 0, -c.near_plane, 1);
  const Eigen::Vector4d far_clip = p * Eigen::Vector4d(0, 0, -c.far_plane, 1);
  EXPECT_NEAR(near_clip.z() / near_clip.w(), -1.0, 1e-9);
  EXPECT_NEAR(far_clip.z() / far_clip.w(), 1.0, 1e-9);
}

TEST(CameraTest, ViewIsARigidTransform) {
  Camera c;
  c.azimuth = 2.1;
  c.elevation = -0.3;
  const Eigen::Matrix3d r = c.View().topLeftCorner<3, 3>();
  EXPECT_TRUE((r * r.transpose()).isIdentity(1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  // The eye maps to the origin of eye space.
  EXPECT_TRUE((c.View() * c.Eye().homogeneous()).head<3>().isZero(1e-12));
}

TEST(CameraTest, OrbitClampsElevationBelowThePole) {
  Camera c;
  c.Orbit(0.1, 10.0);
  EXPECT_LT(c.elevation, M_PI / 2);
  Eigen::Vector2d px;
  EXPECT_TRUE(c.Project(c.target, 10, 10, &px));
  EXPECT_TRUE(px.allFinite());
}

}  // namespace
}  // namespace tendril::render
