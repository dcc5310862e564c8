// Picking and drag maths: rays from pixels, sphere / plane / axis hits, the drag controller.
#include "app/gui/picking.h"

#include <gtest/gtest.h>

namespace tendril::app {
namespace {

ViewProjection TestView(const Vec3& eye = Vec3(0.6, -0.5, 0.5),
                        const Vec3& target = Vec3(0, 0, 0.2)) {
  ViewProjection vp;
  vp.view = LookAt(eye, target, Vec3::UnitZ());
  vp.width = 1280;
  vp.height = 800;
  vp.projection = Perspective(0.7854, 1280.0 / 800.0, 0.01, 20.0);
  return vp;
}

TEST(PickingTest, RayThroughProjectedPointPassesThroughIt) {
  const ViewProjection vp = TestView();
  for (const Vec3& p : {Vec3(0, 0, 0.2), Vec3(0.05, 0.1, 0.35), Vec3(-0.1, 0.02, 0.0)}) {
    const std::optional<Vec2> px = ProjectToPixel(vp, p);
    ASSERT_TRUE(px);
    const Ray r = PixelRay(vp, *px);
    const Vec3 to_p = p - r.origin;
    // Distance from p to the ray.
    EXPECT_NEAR((to_p - to_p.dot(r.direction) * r.direction).norm(), 0, 1e-9);
    EXPECT_GT(to_p.dot(r.direction), 0);
  }
  // The centre of the viewport looks at the target; the ray starts near the eye.
  const Ray c = PixelRay(vp, Vec2(640, 400));
  EXPECT_NEAR(c.direction.dot((Vec3(0, 0, 0.2) - Vec3(0.6, -0.5, 0.5)).normalized()), 1, 1e-9);
  EXPECT_NEAR((EyePosition(vp) - Vec3(0.6, -0.5, 0.5)).norm(), 0, 1e-12);
  EXPECT_LT((c.origin - EyePosition(vp)).norm(), 0.02);
}

TEST(PickingTest, ProjectionIsYDownFromTheTopLeft) {
  const ViewProjection vp = TestView(Vec3(1, 0, 0.2), Vec3(0, 0, 0.2));
  const Vec2 centre = *ProjectToPixel(vp, Vec3(0, 0, 0.2));
  const Vec2 above = *ProjectToPixel(vp, Vec3(0, 0, 0.3));
  const Vec2 left = *ProjectToPixel(vp, Vec3(0, -0.1, 0.2));  // -y is to the left seen from +x
  EXPECT_NEAR(centre.x(), 640, 1e-9);
  EXPECT_NEAR(centre.y(), 400, 1e-9);
  EXPECT_LT(above.y(), centre.y());
  EXPECT_LT(left.x(), centre.x());
  EXPECT_FALSE(ProjectToPixel(vp, Vec3(2, 0, 0.2)));  // behind the camera
}

TEST(PickingTest, RaySphereNearestEntryAndMisses) {
  const Ray r{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_NEAR(*RaySphere(r, Vec3(1, 0, 0), 0.1), 0.9, 1e-12);
  EXPECT_FALSE(RaySphere(r, Vec3(1, 0.2, 0), 0.1));
  EXPECT_FALSE(RaySphere(r, Vec3(-1, 0, 0), 0.1));              // behind
  EXPECT_NEAR(*RaySphere(r, Vec3(0.05, 0, 0), 0.1), 0, 1e-12);  // origin inside
  const SphereHit hit =
      NearestSphere(r, {{Vec3(2, 0, 0), 0.1}, {Vec3(1, 0.05, 0), 0.1}, {Vec3(1, 1, 0), 0.1}});
  EXPECT_EQ(hit.index, 1);
  EXPECT_EQ(NearestSphere(r, {{Vec3(1, 1, 0), 0.1}}).index, -1);
}

TEST(PickingTest, RayPlaneAndAxis) {
  const Ray r{Vec3(0, 0, 1), Vec3(0, 0, -1)};
  EXPECT_NEAR(*RayPlane(r, Vec3(5, 5, 0.25), Vec3::UnitZ()), 0.75, 1e-12);
  EXPECT_FALSE(RayPlane(r, Vec3(0, 0, 0), Vec3::UnitX()));  // parallel
  EXPECT_FALSE(RayPlane(r, Vec3(0, 0, 2), Vec3::UnitZ()));  // behind
  // The x-axis through (0, 0, 0) passes under the ray at s = 0; shifted origin gives -0.3.
  EXPECT_NEAR(*ClosestOnAxis(r, Vec3(0.3, 0, 0), Vec3::UnitX()), -0.3, 1e-12);
  EXPECT_FALSE(ClosestOnAxis(r, Vec3::Zero(), Vec3::UnitZ()));  // parallel
}

TEST(PickingTest, ViewPlaneDragKeepsGrabOffsetAndDepth) {
  const ViewProjection vp = TestView();
  const Vec3 center(0.02, 0.03, 0.3);
  const Vec2 c_px = *ProjectToPixel(vp, center);
  DragController drag;
  drag.Begin(vp, c_px + Vec2(3, -2), center, DragMode::kViewPlane);  // grabbed off-centre
  // No motion: no jump.
  EXPECT_NEAR((drag.Update(vp, c_px + Vec2(3, -2)) - center).norm(), 0, 1e-12);
  // Moved by (100, 50) px: the centre follows under the cursor, at the same view depth.
  const Vec3 moved = drag.Update(vp, c_px + Vec2(103, 48));
  EXPECT_NEAR((*ProjectToPixel(vp, moved) - (c_px + Vec2(100, 50))).norm(), 0, 1e-6);
  EXPECT_NEAR((moved - center).dot(ViewForward(vp)), 0, 1e-12);
}

TEST(PickingTest, AxisDragMovesOnlyAlongTheAxis) {
  const ViewProjection vp = TestView();
  const Vec3 center(0.02, 0.03, 0.3);
  const Vec2 c_px = *ProjectToPixel(vp, center);
  DragController drag;
  drag.Begin(vp, c_px, center, DragMode::kAxisZ);
  const Vec3 moved = drag.Update(vp, c_px + Vec2(40, -120));
  EXPECT_NEAR(moved.x(), center.x(), 1e-12);
  EXPECT_NEAR(moved.y(), center.y(), 1e-12);
  EXPECT_GT(moved.z(), center.z() + 0.02);  // mouse up: z up
  // The handle picked along the projected +x handle is x.
  const Vec2 x_end = *ProjectToPixel(vp, center + 0.05 * Vec3::UnitX());
  EXPECT_EQ(PickAxisHandle(vp, c_px + 0.8 * (x_end - c_px), center, 0.05, 6), 0);
  EXPECT_EQ(PickAxisHandle(vp, c_px + Vec2(300, 300), center, 0.05, 6), -1);
}

// A handle that points at the camera is a dot on the object's centre: a click there selects and
// drags the object on the view plane, not along that handle toward the camera.
TEST(PickingTest, AHandleSeenEndOnIsNotPicked) {
  ViewProjection vp;
  vp.view = LookAt(Vec3(0.0, -0.8, 0.3), Vec3(0, 0, 0.3), Vec3::UnitZ());  // along +y
  vp.width = 1280;
  vp.height = 800;
  vp.projection = Perspective(0.7854, 1280.0 / 800.0, 0.01, 20.0);
  const Vec3 center(0.0, 0.0, 0.3);
  const Vec2 c_px = *ProjectToPixel(vp, center);
  EXPECT_EQ(PickAxisHandle(vp, c_px + Vec2(1, 1), center, 0.05, 7), -1);
  const Vec2 z_end = *ProjectToPixel(vp, center + 0.05 * Vec3::UnitZ());
  EXPECT_EQ(PickAxisHandle(vp, c_px + 0.8 * (z_end - c_px), center, 0.05, 7), 2);
}

TEST(PickingTest, DepthModifierMovesAlongTheViewDirection) {
  const ViewProjection vp = TestView();
  const Vec3 center(0.0, 0.0, 0.25);
  const Vec2 c_px = *ProjectToPixel(vp, center);
  DragController drag;
  drag.Begin(vp, c_px, center, DragMode::kViewPlane);
  drag.Update(vp, c_px + Vec2(20, 0));
  const Vec3 before = drag.center();
  drag.SetMode(vp, c_px + Vec2(20, 0), DragMode::kDepth);
  const Vec3 deeper = drag.Update(vp, c_px + Vec2(20, -100));  // 100 px up: away
  const Vec3 d = deeper - before;
  EXPECT_NEAR(d.normalized().dot(ViewForward(vp)), 1, 1e-9);
  EXPECT_NEAR(d.norm(), 100 * WorldPerPixel(vp, before), 1e-12);
  // Back to the plane mode: continues from there without a jump.
  drag.SetMode(vp, c_px + Vec2(20, -100), DragMode::kViewPlane);
  EXPECT_NEAR((drag.Update(vp, c_px + Vec2(20, -100)) - deeper).norm(), 0, 1e-12);
}

TEST(PickingTest, WorldPerPixelMatchesProjection) {
  const ViewProjection vp = TestView();
  const Vec3 p(0.0, 0.0, 0.2);
  const Vec3 right = -ViewForward(vp).cross(Vec3::UnitZ()).normalized();  // screen-parallel
  const double wpp = WorldPerPixel(vp, p);
  const Vec2 a = *ProjectToPixel(vp, p), b = *ProjectToPixel(vp, p + 100 * wpp * right);
  EXPECT_NEAR((b - a).norm(), 100, 1e-6);
}

}  // namespace
}  // namespace tendril::app
