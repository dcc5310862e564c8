// Record -> replay -> plot, as a user runs them.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "app/png_io.h"
#include "tests/app/tendril_process.h"

namespace {

int Tendril(const std::string& args, std::string* out = nullptr) {
  const tendril::cli_testing::Result r = tendril::cli_testing::RunTendril(args);
  if (out) *out = r.out;
  return r.code;
}

TEST(ReplayCli, RecordThenPlotEveryFigure) {
  const std::string dir = ::testing::TempDir();
  const std::string rec = dir + "/e.trec";
  ASSERT_EQ(Tendril("run --scenario e-prototype-line --duration 30 --record " + rec), 0);
  std::string out;
  ASSERT_EQ(Tendril("replay " + rec + " --info", &out), 0) << out;
  EXPECT_NE(out.find("\"cycles\": 30000"), std::string::npos) << out;
  for (const char* fig : {"distances", "strains", "tip"}) {
    const std::string png = dir + "/" + fig + ".png";
    ASSERT_EQ(Tendril("plot " + rec + " --figure " + fig + " --size 600x400 --out " + png +
                          " --csv " + dir + "/" + fig + ".csv",
                      &out),
              0)
        << out;
    tendril::render::Image img;
    std::string error;
    ASSERT_TRUE(tendril::app::ReadPng(png, &img, &error)) << error;
    ASSERT_EQ(img.width, 600);
    // A white page with dark axes and coloured curves: count non-white pixels.
    int ink = 0, red = 0;
    for (int i = 0; i < img.width * img.height; ++i) {
      const unsigned char* p = &img.rgba[4 * i];
      ink += p[0] < 200 || p[1] < 200 || p[2] < 200;
      red += p[0] > 180 && p[1] < 90 && p[2] < 90;  // the first series is red
    }
    EXPECT_GT(ink, 2000) << fig;
    EXPECT_LT(ink, img.width * img.height / 3) << fig;
    EXPECT_GT(red, 100) << fig;
  }
  EXPECT_EQ(Tendril("plot " + rec + " --figure bogus --out x.png"), 2);
}

TEST(ReplayCli, RefusesForeignFiles) {
  const std::string bad = ::testing::TempDir() + "/not-a-recording.trec";
  std::ofstream(bad) << "hello";
  std::string out;
  EXPECT_EQ(Tendril("replay " + bad, &out), 2);
  EXPECT_NE(out.find("not a Tendril recording"), std::string::npos) << out;
}

TEST(ReplayCli, RendersFramesHeadless) {
  const std::string dir = ::testing::TempDir();
  const std::string rec = dir + "/a1.trec";
  ASSERT_EQ(Tendril("run --scenario a1-moving-obstacles --duration 2 --record " + rec), 0);
  std::string out;
  ASSERT_EQ(
      Tendril("replay " + rec + " --screenshots " + dir + "/frames --every 1 --size 320x240", &out),
      0)
      << out;
  EXPECT_NE(out.find("\"frames\": 3"), std::string::npos) << out;
}

}  // namespace
