// The global guide's path in a frame (docs/USER_GUIDE.md, Global guide; render/scene.h
// SceneTubePath): the tip curve as an opaque purple tube and the ghost arms as translucent thin
// backbones, both where they project, and nothing there without a path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "app/headless/headless_renderer.h"
#include "app/scene/scene_builder.h"
#include "core/model/kinematics.h"

namespace tendril::app {
namespace {

constexpr int kW = 320, kH = 320;

struct GuideScene {
  RobotModel model = LoadRobotModel("paper-sim");
  VecQ q = model.NeutralQ();  // straight up
  VecQ ghost;                 // bent to +x, base in place
  SceneInputs in;
  SceneStyle style;
  render::Camera camera;

  GuideScene() {
    ghost = q;
    for (int s = 0; s < 3; ++s) {
      ghost[TendonIndex(s, 0)] = 0.113;  // the tendon at +x shortened: bends toward it
      ghost[TendonIndex(s, 1)] = ghost[TendonIndex(s, 2)] = 0.1235;
    }
    style.slice = SlicePlane::kNone;
    style.psps = false;
    style.tendons = false;
    in.has_target = false;
    // A tip curve in a free part of the view: an arc from beside the tip, over to the right.
    for (int k = 0; k <= 20; ++k) {
      const double a = M_PI * k / 20;
      in.guide_tip_curve.push_back(Vec3(0.08 + 0.05 * std::cos(a), 0, 0.3 + 0.05 * std::sin(a)));
    }
    in.guide_ghosts = {ghost};
    camera.target = Vec3(0.05, 0, 0.2);
    camera.azimuth = -M_PI / 2;  // looking along +y: x to the right, z up
    camera.elevation = 0;
    camera.distance = 0.9;
  }
};

render::Image Render(const render::Scene& scene, const render::Camera& camera) {
  ScreenshotOptions opt;
  opt.width = kW;
  opt.height = kH;
  opt.panels = false;
  std::string error;
  auto r = HeadlessRenderer::Create(opt, &error);
  EXPECT_TRUE(r) << error;
  return r ? r->Render(scene, camera, nullptr) : render::Image();
}

// Purple: blue over red over green, clearly saturated.
bool Purple(const uint8_t* p) { return p[2] > p[0] && p[0] > p[1] + 30 && p[2] > p[1] + 60; }
// Anything but the light background.
bool NotBackground(const uint8_t* p) { return std::min({p[0], p[1], p[2]}) < 200; }

// Whether `is` holds within 2 px of the projection of `x`.
bool NearPixel(const render::Image& img, const render::Camera& cam, const Vec3& x,
               bool (*is)(const uint8_t*)) {
  Eigen::Vector2d px;
  if (!cam.Project(x, kW, kH, &px)) return false;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      const int u = static_cast<int>(px.x()) + dx, v = static_cast<int>(px.y()) + dy;
      if (u >= 0 && v >= 0 && u < kW && v < kH && is(img.At(u, v))) return true;
    }
  }
  return false;
}

TEST(GuidePathRender, TipCurveAndGhostArmAreDrawnWhereTheyProject) {
  const GuideScene g;
  const render::Scene scene = BuildScene(g.model, g.q, g.in, g.style);
  ASSERT_EQ(scene.tube_paths.size(), 2u);  // the tip curve, one ghost
  EXPECT_EQ(scene.tube_paths[0].color[3], 1.0f);
  EXPECT_LT(scene.tube_paths[1].color[3], 1.0f);
  const render::Image with = Render(scene, g.camera);
  SceneInputs none = g.in;
  none.guide_tip_curve.clear();
  none.guide_ghosts.clear();
  const render::Scene bare = BuildScene(g.model, g.q, none, g.style);
  EXPECT_TRUE(bare.tube_paths.empty());
  const render::Image without = Render(bare, g.camera);

  // The tip curve: purple along it (not at its ends, which the goal ball widens).
  int purple = 0, plain = 0;
  for (size_t k = 2; k + 2 < g.in.guide_tip_curve.size(); ++k) {
    purple += NearPixel(with, g.camera, g.in.guide_tip_curve[k], Purple);
    plain += !NearPixel(without, g.camera, g.in.guide_tip_curve[k], NotBackground);
  }
  EXPECT_GE(purple, 15) << "of 17 points on the tip curve";
  EXPECT_GE(plain, 15) << "the frame without a path is not background there";

  // The ghost arm: its upper segments bend away from the straight arm; drawn there (tinted,
  // translucent), the background without it.
  KinematicsWorkspace ws;
  UpdateKinematics(g.model, g.ghost, &ws);
  int ghost = 0, tested = 0;
  for (int k = 2; k <= 10; ++k) {
    const Vec3 x = PointPosition(ws, 2, k / 10.0);
    if (x.x() < 0.03) continue;  // still in front of the arm
    ++tested;
    ghost += NearPixel(with, g.camera, x, NotBackground) &&
             !NearPixel(without, g.camera, x, NotBackground);
  }
  ASSERT_GT(tested, 3);
  EXPECT_GE(ghost, tested - 1);
}

}  // namespace
}  // namespace tendril::app
