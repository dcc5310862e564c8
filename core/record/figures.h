// The data of the paper's figures, taken from a recording: Fig. 6b's distances, tendon strains
// against their limits, and the tip path against the target path. Plain data; app/ draws it.
#pragma once

#include <string>
#include <vector>

#include "core/model/robot_model.h"
#include "core/record/recording.h"

namespace tendril {

enum class Figure { kDistances, kStrains, kTip };
bool ParseFigure(const std::string& name, Figure* figure);

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  unsigned color = 0xFF000000;  // ImGui ABGR
  bool dashed = false;
};

// Series i's colour (ImGui ABGR): nine of a palette, then hues a golden angle apart, so that
// many series (a calibration plan's patterns, many obstacles) do not share colours.
unsigned PlotColor(size_t i);

struct PlotReference {  // a horizontal line (limit, influence distance)
  double y = 0;
  std::string label;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotReference> references;
  bool equal_aspect = false;
};

// At most `max_points` points per series (even decimation).
PlotSpec MakeFigure(const Recording& rec, const RobotModel& robot, Figure figure,
                    int max_points = 2000);
// Writes the plotted series as CSV columns (x and y of each series).
bool WritePlotCsv(const PlotSpec& plot, const std::string& path, std::string* error);
// Nice tick positions covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target_count = 6);

}  // namespace tendril
