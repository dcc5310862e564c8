// A headless frame of each paper scenario at a telling moment, written to the build folder
// (tests/scenario_<name>.png) for a person to look at; checked only for being a real picture.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "app/headless/sim_frames.h"
#include "core/loop/simulation.h"
#include "core/world/scenario.h"
#include "platform/png_io.h"

namespace tendril::app {
namespace {

// Moments that show what each scenario is about (see the comments in config/scenarios).
const std::map<std::string, double> kTellingTime = {
    {"a1-moving-obstacles", 12.0},  // the second obstacle passes segment 3
    {"a2-base-obstacle", 10.0},     // the obstacle at the bottom segment, the base gives way
    {"b-moving-target", 150.0},     // the tendons near their limits, the base has moved
    {"e-prototype-line", 45.0},     // the single segment beside the obstacle on the line
};

TEST(ScenarioFramesTest, EachPaperScenarioRendersATellingFrame) {
  ScreenshotOptions options;
  options.width = 960;
  options.height = 540;
  std::string error;
  for (const auto& [name, time] : kTellingTime) {
    SCOPED_TRACE(name);
    const Scenario sc = LoadScenario(name);
    Simulation sim(sc);
    ASSERT_TRUE(sim.Start(&error)) << error;
    auto recorder = SimFrameRecorder::Create(options, SceneStyle(), &error);
    ASSERT_TRUE(recorder) << error;
    const long long cycles = std::min(sim.TotalCycles(), std::llround(time / sc.sim.dt));
    for (long long c = 0; c < cycles; ++c) {
      sim.Step();
      recorder->Observe(sim);
    }
    const render::Image image = recorder->Render(sim);
    const std::string path = "scenario_" + name + ".png";
    ASSERT_TRUE(WritePng(path, image, &error)) << error;
    std::cout << "[ frame  ] " << path << " at t = " << sim.time() << " s, "
              << recorder->last_frame_ms() << " ms\n";
    // A real picture: many distinct colours, not a cleared buffer.
    std::map<uint32_t, int> colours;
    for (size_t i = 0; i < image.rgba.size(); i += 4 * 97) {
      colours[(image.rgba[i] >> 4) << 8 | (image.rgba[i + 1] >> 4) << 4 | image.rgba[i + 2] >> 4]++;
    }
    EXPECT_GT(colours.size(), 40u);
  }
}

}  // namespace
}  // namespace tendril::app
