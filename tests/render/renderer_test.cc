// The renderer under OSMesa: a fixed 256x256 scene against a checked-in golden image, semantic
// pixel checks, panels drawn headless, and the 1280x720 frame time of scenario A1 (printed,
// not asserted).
//
// Regenerate the golden image after an intended change of the picture (then look at it):
//   TENDRIL_UPDATE_GOLDEN=1 build/release/tests/tendril_render_tests
//   --gtest_filter='RendererTest.Golden*'
// A failing comparison writes renderer_golden_actual.png into the working directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "app/headless/headless_renderer.h"
#include "app/headless/sim_frames.h"
#include "app/scene/scene_builder.h"
#include "core/loop/simulation.h"
#include "core/model/kinematics.h"
#include "core/world/scenario.h"
#include "platform/png_io.h"

namespace tendril::app {
namespace {

const std::string kGoldenPath =
    std::string(TENDRIL_SOURCE_DIR) + "/tests/render/golden/fixed_scene_256.png";

// The fixed scene: a gently bent paper-sim arm, one obstacle close to the middle segment (so
// PSP arrows show), a target with its slice behind the arm.
struct FixedScene {
  RobotModel model = LoadRobotModel("paper-sim");
  VecQ q;
  SceneInputs in;
  SceneStyle style;
  render::Camera camera;

  FixedScene() {
    q = model.NeutralQ();
    const double l[9] = {0.115, 0.122, 0.123, 0.12, 0.118, 0.122, 0.124, 0.118, 0.118};
    for (int i = 0; i < 9; ++i) q[kBaseDof + i] = l[i];
    // Beside the middle of segment 2 as the camera sees it, slightly behind it: inside rho0 of
    // the PSPs there, but neither hiding the backbone nor hidden by it.
    KinematicsWorkspace ws;
    UpdateKinematics(model, q, &ws);
    const render::Camera probe;  // default azimuth and elevation, as FrameCamera uses
    const Vec3 right = Vec3(-std::sin(probe.azimuth), std::cos(probe.azimuth), 0);
    const Vec3 away = -Vec3(std::cos(probe.azimuth), std::sin(probe.azimuth), 0);
    in.obstacles.push_back(
        WorldObstacle::Sphere(PointPosition(ws, 1, 0.7) - 0.046 * right + 0.02 * away, 0.027));
    in.has_target = true;
    in.target = Vec3(-0.05, 0.09, 0.33);
    in.target_path = {Vec3(-0.05, 0.09, 0.25), Vec3(-0.05, 0.09, 0.29), in.target};
    style.tendons = false;  // lines on the tube would sit on the backbone pixels we check
    camera = FrameCamera(model, q, in);
  }
  render::Scene Build() const { return BuildScene(model, q, in, style); }
};

std::unique_ptr<HeadlessRenderer> MakeRenderer(int w, int h, bool panels) {
  ScreenshotOptions opt;
  opt.width = w;
  opt.height = h;
  opt.panels = panels;
  std::string error;
  auto r = HeadlessRenderer::Create(opt, &error);
  EXPECT_TRUE(r) << error;
  return r;
}

// Hue in degrees [0, 360) and saturation in [0, 1] of an RGBA8 pixel.
void HueSat(const uint8_t* p, double* hue, double* sat) {
  const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), c = mx - mn;
  *sat = mx > 0 ? c / mx : 0;
  double h = 0;
  if (c > 1e-9) {
    if (mx == r)
      h = 60 * std::fmod((g - b) / c + 6, 6);
    else if (mx == g)
      h = 60 * ((b - r) / c + 2);
    else
      h = 60 * ((r - g) / c + 4);
  }
  *hue = h;
}

double HueDistance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 360 - d);
}

double ColorHue(const render::Color& c) {
  const uint8_t p[4] = {uint8_t(255 * c[0]), uint8_t(255 * c[1]), uint8_t(255 * c[2]), 255};
  double h, s;
  HueSat(p, &h, &s);
  return h;
}

TEST(RendererTest, GoldenFixedScene256) {
  const FixedScene fixed;
  auto r = MakeRenderer(256, 256, false);
  ASSERT_TRUE(r);
  const render::Image image = r->Render(fixed.Build(), fixed.camera, nullptr);
  if (const char* update = std::getenv("TENDRIL_UPDATE_GOLDEN"); update && *update == '1') {
    std::string error;
    ASSERT_TRUE(WritePng(kGoldenPath, image, &error)) << error;
    GTEST_SKIP() << "wrote " << kGoldenPath;
  }
  render::Image golden;
  std::string error;
  ASSERT_TRUE(ReadPng(kGoldenPath, &golden, &error)) << error;
  ASSERT_EQ(golden.width, image.width);
  ASSERT_EQ(golden.height, image.height);
  // Tolerance: llvmpipe versions may move edges by a pixel; allow a small mean difference and
  // at most 0.5% of pixels off by more than 48 in any channel.
  double sum = 0;
  int bad = 0;
  for (size_t i = 0; i < image.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(image.rgba[i + c]) - int(golden.rgba[i + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    bad += worst > 48;
  }
  const double pixels = image.width * image.height;
  const double mean = sum / (3 * pixels);
  if (mean > 1.5 || bad > 0.005 * pixels) WritePng("renderer_golden_actual.png", image, &error);
  EXPECT_LE(mean, 1.5) << "mean absolute difference to " << kGoldenPath;
  EXPECT_LE(bad, 0.005 * pixels) << "pixels off by more than 48 (see renderer_golden_actual.png)";
}

TEST(RendererTest, SemanticPixels) {
  const FixedScene fixed;
  const render::Scene scene = fixed.Build();
  constexpr int kW = 256, kH = 256;
  auto r = MakeRenderer(kW, kH, false);
  ASSERT_TRUE(r);
  const render::Image image = r->Render(scene, fixed.camera, nullptr);
  Eigen::Vector2d px;
  double hue, sat;

  // The obstacle's colour (red, seen through its translucent shell) at its projected centre.
  ASSERT_TRUE(fixed.camera.Project(scene.obstacles[0].center, kW, kH, &px));
  HueSat(image.At(int(px.x()), int(px.y())), &hue, &sat);
  EXPECT_LT(HueDistance(hue, 0), 20) << "obstacle centre at " << px.transpose();
  EXPECT_GT(sat, 0.4);

  // Arm pixels along the projected backbone carry their segment's hue (the middle half of each
  // segment, away from the rings).
  for (const render::SceneSegment& seg : scene.segments) {
    const double want = ColorHue(seg.color);
    const int m = seg.backbone.size() - 1;
    int hits = 0, tested = 0;
    for (int k = m / 4; k <= 3 * m / 4; ++k) {
      // Skip the PSP beads, drawn over the body in yellow.
      const bool on_bead = std::any_of(scene.psps.begin(), scene.psps.end(), [&](const auto& p) {
        return (p.position - seg.backbone[k]).norm() < 1.5 * p.radius;
      });
      if (on_bead) continue;
      ASSERT_TRUE(fixed.camera.Project(seg.backbone[k], kW, kH, &px));
      ASSERT_TRUE(px.x() >= 0 && px.x() < kW && px.y() >= 0 && px.y() < kH);
      HueSat(image.At(int(px.x()), int(px.y())), &hue, &sat);
      ++tested;
      hits += HueDistance(hue, want) < 25 && sat > 0.3;
    }
    EXPECT_GE(hits, tested - 1) << "segment of hue " << want;
  }

  // The arm rises along +z: the tip is higher in the image than the base.
  Eigen::Vector2d base_px, tip_px;
  ASSERT_TRUE(fixed.camera.Project(scene.segments.front().backbone.front(), kW, kH, &base_px));
  ASSERT_TRUE(fixed.camera.Project(scene.segments.back().backbone.back(), kW, kH, &tip_px));
  EXPECT_LT(tip_px.y(), base_px.y() - 50);

  // The legend: viridis from purple (bottom) through green to yellow (top).
  const render::PixelRect legend = render::LegendRect(kW, kH);
  const int x = (legend.x0 + legend.x1) / 2;
  const uint8_t* top = image.At(x, legend.y0 + 2);
  const uint8_t* mid = image.At(x, (legend.y0 + legend.y1) / 2);
  const uint8_t* bottom = image.At(x, legend.y1 - 3);
  EXPECT_TRUE(top[0] > 180 && top[1] > 180 && top[2] < 90) << "legend top is not yellow";
  EXPECT_TRUE(mid[1] > mid[0] && mid[1] > 90) << "legend middle is not green-teal";
  EXPECT_TRUE(bottom[2] > bottom[1] && bottom[0] > bottom[1]) << "legend bottom is not purple";
}

TEST(RendererTest, MissingMeshFallsBackToAPrimitive) {
  FixedScene fixed;
  render::Scene scene = fixed.Build();
  scene.meshes.push_back({"/nonexistent/missing.obj", Iso3::Identity(), {0, 0, 1, 1}});
  scene.obstacles[0].mesh_path = "/nonexistent/rock.obj";
  auto r = MakeRenderer(128, 128, false);
  ASSERT_TRUE(r);
  const render::Image image = r->Render(scene, fixed.camera, nullptr);
  // The obstacle is drawn as its sphere instead.
  Eigen::Vector2d px;
  ASSERT_TRUE(fixed.camera.Project(scene.obstacles[0].center, 128, 128, &px));
  double hue, sat;
  HueSat(image.At(int(px.x()), int(px.y())), &hue, &sat);
  EXPECT_LT(HueDistance(hue, 0), 20);
}

TEST(RendererTest, PanelsAreDrawnHeadless) {
  const FixedScene fixed;
  const render::Scene scene = fixed.Build();
  auto r = MakeRenderer(320, 240, true);
  ASSERT_TRUE(r);
  MetricsPanelData panel;
  panel.scenario = "fixed";
  const render::Image with = r->Render(scene, fixed.camera, &panel);
  const render::Image without = r->Render(scene, fixed.camera, nullptr);
  // The metrics window sits at the top-left corner: dark ImGui background and text there.
  int changed = 0, dark = 0;
  for (int y = 10; y < 50; ++y) {
    for (int x = 10; x < 100; ++x) {
      const uint8_t* a = with.At(x, y);
      const uint8_t* b = without.At(x, y);
      changed += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 30;
      dark += a[0] + a[1] + a[2] < 3 * 110;
    }
  }
  EXPECT_GT(changed, 40 * 90 / 2);
  EXPECT_GT(dark, 40 * 90 / 3);
}

TEST(RendererTest, FrameTime1280x720OfA1) {
  // Scenario A1 at t = 12 s (both obstacles near the arm), with panels, as `tendril screenshot`
  // draws it. Printed for the record; the target (<= 100 ms) is not asserted.
  const Scenario sc = LoadScenario("a1-moving-obstacles");
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  ScreenshotOptions options;  // 1280x720, panels, 4x MSAA
  auto recorder = SimFrameRecorder::Create(options, SceneStyle(), &error);
  ASSERT_TRUE(recorder) << error;
  for (int c = 0; c < 12000; ++c) {
    sim.Step();
    recorder->Observe(sim);
  }
  recorder->Render(sim);  // first frame: shader JIT, font atlas, MSAA buffer
  const double first = recorder->last_frame_ms();
  std::vector<double> ms;
  for (int i = 0; i < 7; ++i) {
    recorder->Render(sim);
    ms.push_back(recorder->last_frame_ms());
  }
  EXPECT_TRUE(recorder->Write(sim, "renderer_a1_1280x720.png", &error)) << error;
  std::sort(ms.begin(), ms.end());
  std::cout << "[ timing ] A1 1280x720 headless frame (" << recorder->renderer().Description()
            << ", MSAA " << recorder->renderer().samples() << "): first " << first << " ms, median "
            << ms[ms.size() / 2] << " ms, max " << ms.back() << " ms (target <= 100 ms)\n";
}

// The legend keeps clear of what windows cover (the GUI's Metrics window at the right, the
// replay's timeline at the bottom), and without insets it is where headless frames put it.
TEST(LegendRectTest, StaysClearOfTheInsets) {
  const render::PixelRect plain = render::LegendRect(1280, 720);
  EXPECT_EQ(plain.y0, static_cast<int>(0.15 * 720));
  EXPECT_EQ(plain.y1, static_cast<int>(0.85 * 720));
  EXPECT_EQ(plain.x1, 1280 - 30);
  const render::PixelRect r = render::LegendRect(1280, 720, 348, 241);
  EXPECT_LE(r.x1, 1280 - 348);
  EXPECT_LE(r.y1, 720 - 241);
  EXPECT_GT(r.y1 - r.y0, 100);  // still a usable bar
  EXPECT_EQ(r.x1 - r.x0, plain.x1 - plain.x0);
  // A window taller than the frame leaves a quarter of it.
  const render::PixelRect squeezed = render::LegendRect(1280, 720, 0, 5000);
  EXPECT_GT(squeezed.y1, squeezed.y0);
}

}  // namespace
}  // namespace tendril::app
