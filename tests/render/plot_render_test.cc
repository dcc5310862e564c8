// The headless plots (app/headless/plot_render.h), by their pixels: a legend of many series sits
// beside the axes instead of over the data.
#include "app/headless/plot_render.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "platform/png_io.h"

namespace tendril::app {
namespace {

bool Red(const uint8_t* p) { return p[0] > 200 && p[1] < 60 && p[2] < 60; }

// 22 horizontal red lines, labelled (a calibration plan's patterns); the top one's pixel row.
render::Image RenderLines(int series, int* top_row) {
  PlotSpec p;
  p.title = "many series";
  for (int i = 0; i < series; ++i) {
    p.series.push_back(
        {"pattern-" + std::to_string(i + 1), {0.0, 1.0}, {1.0 * i, 1.0 * i}, 0xFF0000FF, false});
  }
  char dir[] = "/tmp/tendril-plot-test-XXXXXX";
  EXPECT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/p.png";
  std::string error;
  EXPECT_TRUE(RenderPlotPng(p, 1200, 800, path, &error)) << error;
  render::Image img;
  EXPECT_TRUE(ReadPng(path, &img, &error)) << error;
  std::remove(path.c_str());
  rmdir(dir);
  // The frame's rows (plot_render.cc, FitFrame): axes from 0.11 h to 0.87 h, 6 % margins.
  const double y0 = -0.06 * (series - 1), y1 = (series - 1) * 1.06;
  *top_row = static_cast<int>(0.87 * 800 - (series - 1 - y0) / (y1 - y0) * 0.76 * 800 + 0.5);
  return img;
}

// The top line's red pixels: how many on its reddest row, and the first and last of them.
struct Line {
  int row = -1, red = 0, first = 0, last = 0;
};
Line TopLine(const render::Image& img, int row) {
  Line best;
  for (int y = row - 2; y <= row + 2; ++y) {  // whichever row the anti-aliasing made red
    Line l{y, 0, img.width, -1};
    for (int x = 0; x < img.width; ++x) {
      if (Red(img.At(x, y))) ++l.red, l.first = std::min(l.first, x), l.last = std::max(l.last, x);
    }
    if (l.red > best.red) best = l;
  }
  return best;
}

TEST(PlotRender, ALegendOfManySeriesSitsBesideTheAxesNotOverTheData) {
  int row = 0;
  const render::Image img = RenderLines(22, &row);
  ASSERT_EQ(img.width, 1200);
  const Line l = TopLine(img, row);
  ASSERT_GE(l.row, 0) << "no red line near row " << row;
  // Red all the way from the axes' left to their right: no legend box over its right end.
  EXPECT_GT(l.red, 0.98 * (l.last - l.first)) << "covered between " << l.first << " and " << l.last;
  EXPECT_GT(l.last - l.first, 600);
  EXPECT_LT(l.last, 1100);  // the axes made narrower for the legend
  // The legend's labels: dark pixels right of the axes, beside the top lines.
  int text = 0;
  for (int y = 0; y < row + 40; ++y) {
    for (int x = l.last + 10; x < img.width; ++x) {
      const uint8_t* p = img.At(x, y);
      text += p[0] < 80 && p[1] < 80 && p[2] < 80;
    }
  }
  EXPECT_GT(text, 50);
}

TEST(PlotRender, AFewSeriesKeepTheWholeWidthWithTheLegendInTheCorner) {
  // The paper's figures: the axes to 0.96 of the width, the legend over the top right corner.
  int row = 0;
  const render::Image img = RenderLines(3, &row);
  const Line l = TopLine(img, row);
  ASSERT_GE(l.row, 0) << "no red line near row " << row;
  EXPECT_GT(l.last, 1140);
  EXPECT_LT(l.red, 0.9 * (l.last - l.first));  // the legend box hides its right part
}

}  // namespace
}  // namespace tendril::app
