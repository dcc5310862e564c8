// ImGui panels shared by the GUI and headless screenshots. Each draws from plain data.
#pragma once

#include <string>
#include <vector>

namespace tendril::app {

// What the metrics panel shows; filled from a planner snapshot (or from the CLI for now).
struct MetricsPanelData {
  std::string title = "Tendril";
  std::string scenario;  // scenario or robot name
  std::string planner;   // planner method, empty when none runs
  double time_s = 0;
  double tip_error_m = -1;       // < 0: no target
  double min_clearance_m = -1;   // < 0: no obstacles
  double max_tendon_strain = 0;  // |l - L| / (zeta L); > 1 violates a limit
  int collisions = 0;
  double frame_ms = -1;  // last frame's render time; < 0 unknown
  float slice_min = 0;   // colour legend range (log10 U), shown when has_slice
  float slice_max = 0;
  bool has_slice = false;
  std::vector<std::string> notes;  // extra lines (faults, HOLD, ...)
};

// Top-left window with the run's key numbers.
void DrawMetricsPanel(const MetricsPanelData& data);
// Labels of the colour legend drawn by the renderer at render::LegendRect.
void DrawLegendLabels(const MetricsPanelData& data, int width, int height);

}  // namespace tendril::app
