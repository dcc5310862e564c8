// The GUI's panels are readable at 1280 x 800 and 1920 x 1080 (docs/USER_GUIDE.md, The GUI):
// under Xvfb at each size, the app's own widget and panel rectangles (--dump-state `widgets`,
// `widget_panels`, `panels`) show every panel inside the window and no label, value or button
// cut by its panel; the World section's Add buttons are in view; the field slice is framed in
// the home view; the scenario drop-down names the scenario loaded.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <fstream>
#include <string>

#include "app/gui/picking.h"
#include "tests/e2e/gui_e2e_fixture.h"

namespace tendril::app {
namespace {

using namespace std::chrono_literals;
using namespace e2e;

std::array<double, 4> Rect(const YAML::Node& n) {
  return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>(), n[3].as<double>()};
}

class GuiLayoutTest : public ::testing::TestWithParam<std::array<int, 2>> {
 protected:
  void SetUp() override {
    if (!Have("Xvfb")) GTEST_SKIP() << "Xvfb is not installed (Debian package xvfb)";
    const std::string tmp = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp";
    std::string tmpl = tmp + "/tendril-layout-XXXXXX";
    dir_ = mkdtemp(tmpl.data());
    display_ = FreeDisplay();
    ASSERT_FALSE(display_.empty());
    const auto [w, h] = GetParam();
    size_ = std::to_string(w) + "x" + std::to_string(h);
    xvfb_ = Spawn({"Xvfb", display_, "-screen", "0", size_ + "x24", "-nolisten", "tcp"}, {},
                  dir_ + "/xvfb.log");
    ASSERT_TRUE(WaitUntil([&] { return Exists("/tmp/.X11-unix/X" + display_.substr(1)); }, 10s))
        << "Xvfb did not start";
  }
  void TearDown() override {
    if (xvfb_ > 0) {
      kill(xvfb_, SIGTERM);
      WaitExit(xvfb_, 5s);
    }
    if (!dir_.empty() && !HasFailure()) std::system(("rm -rf " + dir_).c_str());
  }
  // Runs the GUI on `scenario` for a few seconds; its last state dump (after the home view).
  YAML::Node RunGui(const std::string& scenario, const std::string& name) {
    const std::string state = dir_ + "/" + name + ".json";
    const pid_t app =
        Spawn({TENDRIL_BINARY, "gui", "--scenario", scenario, "--size", size_, "--quit-after", "4",
               "--dump-state", state, "--screenshot-at", "3.5:" + dir_ + "/" + name + ".png"},
              {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_ + "/" + name,
               "ASAN_OPTIONS=detect_leaks=0"},
              dir_ + "/" + name + ".log");
    EXPECT_EQ(WaitExit(app, 60s), 0) << "see " << dir_ << "/" << name << ".log";
    return ReadState(state);
  }
  std::string dir_, display_, size_;
  pid_t xvfb_ = -1;
};

TEST_P(GuiLayoutTest, NothingIsCutAndTheSliceIsFramed) {
  const auto [width, height] = GetParam();
  const YAML::Node s = RunGui("wholebody-demo", "default");
  ASSERT_TRUE(s && s["panels"] && s["widgets"]) << "no state dump in " << dir_;
  // Every panel inside the window.
  for (const char* panel : {"runbar", "controls", "metrics"}) {
    ASSERT_TRUE(s["panels"][panel]) << panel;
    const auto r = Rect(s["panels"][panel]["rect"]);
    EXPECT_GE(r[0], 0) << panel;
    EXPECT_GE(r[1], 0) << panel;
    EXPECT_LE(r[2], width) << panel;
    EXPECT_LE(r[3], height) << panel;
  }
  // The run bar, Controls and Metrics do not overlap.
  const auto controls = Rect(s["panels"]["controls"]["rect"]);
  const auto metrics = Rect(s["panels"]["metrics"]["rect"]);
  EXPECT_LT(controls[2], metrics[0]);
  EXPECT_LE(Rect(s["panels"]["runbar"]["rect"])[3], controls[1]);
  // Every widget whole inside its panel's visible area: across (no label cut at the right), and
  // down unless the panel scrolls to it.
  int checked = 0;
  for (const auto& kv : s["widget_panels"]) {
    const std::string name = kv.first.as<std::string>(), panel = kv.second.as<std::string>();
    ASSERT_TRUE(s["panels"][panel]) << name << " in " << panel;
    const auto w = Rect(s["widgets"][name]);
    const auto v = Rect(s["panels"][panel]["visible"]);
    const bool scrolls = s["panels"][panel]["scrolls"].as<bool>();
    if (w[1] >= v[3] && scrolls) continue;  // scrolled out of view, below
    EXPECT_GE(w[0], v[0] - 1) << size_ << " " << name << " cut at the left of " << panel;
    EXPECT_LE(w[2], v[2] + 1) << size_ << " " << name << " cut at the right of " << panel;
    EXPECT_GE(w[1], v[1] - 1) << size_ << " " << name << " cut at the top of " << panel;
    EXPECT_LE(w[3], v[3] + 1) << size_ << " " << name << " cut at the bottom of " << panel;
    ++checked;
  }
  EXPECT_GT(checked, 40);  // the planner's fields, the Metrics lines and bars, the buttons
  // The named troublemakers of before, each present and whole.
  for (const char* name :
       {"param-k", "param-sigma", "param-mu", "planner-status", "add-sphere", "add-capsule",
        "add-box", "add-mesh", "add-points", "metrics-frame", "metrics-run-clearance", "strain-l33",
        "scenario-combo", "scenario-load"}) {
    EXPECT_TRUE(s["widget_panels"][name]) << name;
  }
  if (height >= 1000) {  // the whole-body rows are open where the window is tall enough
    for (const char* name : {"param-distance_from", "param-slowdown.clearance",
                             "param-limit_nullspace_below", "param-guide_path.lookahead"}) {
      EXPECT_TRUE(s["widget_panels"][name]) << name;
    }
  }
  // The field slice (xz through the target, half side 0.45 of paper-sim's 0.36 m) is framed.
  const ViewProjection vp = ViewOf(s);
  const YAML::Node t = s["target"]["position"];
  const Vec3 target(t[0].as<double>(), t[1].as<double>(), t[2].as<double>());
  const double h = 0.45 * 0.36;
  for (double du : {-h, h}) {
    for (double dv : {-h, h}) {
      const std::optional<Vec2> px = ProjectToPixel(vp, target + Vec3(du, 0, dv));
      ASSERT_TRUE(px) << "slice corner behind the camera";
      EXPECT_GE(px->x(), 0) << size_;
      EXPECT_LE(px->x(), vp.width) << size_;
      EXPECT_GE(px->y(), 0) << size_ << ": the slice runs off the top";
      EXPECT_LE(px->y(), vp.height) << size_;
    }
  }
  EXPECT_EQ(s["scenario_choice"].as<std::string>(), "wholebody-demo");
}

TEST_P(GuiLayoutTest, TheDropDownNamesTheScenarioLoaded) {
  YAML::Node s = RunGui("b-moving-target", "b");
  ASSERT_TRUE(s && s["scenario_choice"]) << dir_;
  EXPECT_EQ(s["scenario_choice"].as<std::string>(), "b-moving-target");
  // A file of one's own is not one of the shipped scenarios: the drop-down names none.
  const std::string own = dir_ + "/mine.yaml";
  std::ofstream(own) << "name: mine\nrobot: paper-sim\ntarget: {at_tip: true}\n";
  s = RunGui(own, "own");
  ASSERT_TRUE(s && s["scenario_choice"]) << dir_;
  EXPECT_EQ(s["scenario_choice"].as<std::string>().rfind("(own file)", 0), 0u)
      << s["scenario_choice"];
}

INSTANTIATE_TEST_SUITE_P(Sizes, GuiLayoutTest,
                         ::testing::Values(std::array<int, 2>{1280, 800},
                                           std::array<int, 2>{1920, 1080}),
                         [](const auto& info) {
                           return std::to_string(info.param[0]) + "x" +
                                  std::to_string(info.param[1]);
                         });

}  // namespace
}  // namespace tendril::app
