// `tendril screenshot` and `tendril run --screenshots` as a user runs them, without a display.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "platform/png_io.h"
#include "tests/e2e/tendril_process.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

using cli_testing::Result;

// Runs the tendril binary with `args`; stderr is folded into the output.
Result Tendril(const std::string& args) {
  return cli_testing::RunTendril(args, "env -u DISPLAY -u WAYLAND_DISPLAY ");
}

// In a folder of this process's own (tests/temp_dir.h), removed when the tests end.
std::string TempPath(const std::string& name) {
  static const testing_support::TempDir dir("screenshot-cli");
  return dir.File(name);
}

TEST(ScreenshotCli, ScenarioFrameIsWrittenHeadless) {
  const std::string out = TempPath("tendril_a1.png");
  std::filesystem::remove(out);
  const Result r =
      Tendril("screenshot --scenario a1-moving-obstacles --time 1 --size 320x180 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"frame_ms\""), std::string::npos) << r.out;
  EXPECT_GT(std::filesystem::file_size(out), 1000u);
}

TEST(ScreenshotCli, ArmFromTheCommandLine) {
  const std::string out = TempPath("tendril_arm.png");
  const Result r = Tendril(
      "screenshot --robot paper-sim --q 0,0,0,0,0,0,0.11,0.125,0.13,0.12,0.12,0.12,0.12,0.12,0.12 "
      "--obstacle 0.05,0,0.3,0.02 --target 0,0.05,0.3 --size 200x150 --view 30,20 --out " +
      out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(ScreenshotCli, BadInputsExitWithUsageErrors) {
  const std::string out = TempPath("tendril_bad.png");
  EXPECT_EQ(Tendril("screenshot --scenario no-such-scenario --out " + out).code, 2);
  const Result size = Tendril("screenshot --size 12by3 --out " + out);
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.out.find("--size"), std::string::npos) << size.out;
  EXPECT_EQ(Tendril("screenshot --obstacle 1,2,3 --out " + out).code, 2);
  EXPECT_EQ(Tendril("screenshot --slice diagonal --out " + out).code, 2);
  EXPECT_EQ(Tendril("screenshot --scenario a1-moving-obstacles --time 99 --out " + out).code, 2);
  const Result dir = Tendril("screenshot --size 64x64 --out /nonexistent/dir/x.png");
  EXPECT_EQ(dir.code, 3);
  EXPECT_NE(dir.out.find("/nonexistent/dir/x.png"), std::string::npos) << dir.out;
}

TEST(ScreenshotCli, RunWritesFramesEverySoManySeconds) {
  const std::string dir = TempPath("tendril_run_frames");
  std::filesystem::remove_all(dir);
  const Result r = Tendril("run --scenario a1-moving-obstacles --duration 2 --screenshots " + dir +
                           " --every 1 --size 160x90");
  ASSERT_EQ(r.code, 0) << r.out;
  int frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    frames += entry.path().extension() == ".png";
  }
  EXPECT_EQ(frames, 3);  // t = 0.001, 1, 2
}

// The paper's Figs. 3-5 are four moments of a run: --times renders them into one montage, two
// per row, each frame the one --time would give.
TEST(ScreenshotCli, TimesMakeAMontageOfSingleFrames) {
  const std::string montage = TempPath("tendril_montage.png"), single = TempPath("tendril_t2.png");
  Result r = Tendril(
      "screenshot --scenario a1-moving-obstacles --times 0,1,2 --size 160x100 --no-panels --out " +
      montage);
  ASSERT_EQ(r.code, 0) << r.out;
  r = Tendril(
      "screenshot --scenario a1-moving-obstacles --time 2 --size 160x100 --no-panels --out " +
      single);
  ASSERT_EQ(r.code, 0) << r.out;
  render::Image m, s;
  std::string error;
  ASSERT_TRUE(app::ReadPng(montage, &m, &error)) << error;
  ASSERT_TRUE(app::ReadPng(single, &s, &error)) << error;
  ASSERT_EQ(m.width, 320);
  ASSERT_EQ(m.height, 200);
  // The third frame (row 2, column 1) is the single frame at t = 2; the fourth tile is blank.
  long long diff = 0, blank = 0;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 160; ++x) {
      for (int c = 0; c < 3; ++c) {
        diff += std::abs(m.rgba[((100 + y) * 320 + x) * 4 + c] - s.rgba[(y * 160 + x) * 4 + c]);
        blank += m.rgba[((100 + y) * 320 + 160 + x) * 4 + c] != 255;
      }
    }
  }
  EXPECT_LT(static_cast<double>(diff) / (160 * 100 * 3), 1.0);
  EXPECT_EQ(blank, 0);
  EXPECT_EQ(Tendril("screenshot --scenario a1-moving-obstacles --times 2,1 --out x.png").code, 2);
  EXPECT_EQ(Tendril("screenshot --scenario a1-moving-obstacles --times 0,99 --out x.png").code, 2);
  EXPECT_EQ(Tendril("screenshot --scenario a1-moving-obstacles --times 0,abc --out x.png").code, 2);
}

}  // namespace
}  // namespace tendril
