// What every view of a run shows the same way, from plain data: the key numbers (the headless
// frames' panel, the GUI's Metrics window and the replay draw them with DrawKeyMetrics) and the
// labels of the field slice's colour legend.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "core/planner/planner_params.h"
#include "render/scene.h"

namespace tendril::app {

// The key numbers of a run at one moment: from a Simulation (headless), a worker snapshot (GUI)
// or a recorded cycle (replay).
struct MetricsPanelData {
  static constexpr double kNotKnown = std::numeric_limits<double>::quiet_NaN();
  std::string title = "Tendril";
  std::string scenario;  // scenario or robot name
  std::string planner;   // planner method, empty when none runs
  double time_s = 0;
  double tip_error_m = -1;               // < 0: no target
  bool has_obstacles = false;            // false: no clearance line at all
  double min_clearance_m = kNotKnown;    // < 0: contact; NaN: not measured ("n/a")
  double max_tendon_strain = kNotKnown;  // |l - L| / (zeta L); > 1 violates a limit; NaN: n/a
  int collisions = 0;
  double frame_ms = -1;  // last frame's render time; < 0 unknown
  float slice_min = 0;   // colour legend range (log10 U), shown when has_slice
  float slice_max = 0;
  bool has_slice = false;
  std::vector<std::string> notes;  // extra lines (faults, HOLD, ...)
};

// The planner line of the panels: "pf", "pf, guided (global path)" when the guide is on.
std::string PlannerLabel(const PlannerParams& params);

// Top-left window with the run's key numbers (headless frames).
void DrawMetricsPanel(const MetricsPanelData& data);
// The key numbers as lines in the current ImGui window.
void DrawKeyMetrics(const MetricsPanelData& data);
// Labels of the colour legend drawn by the renderer at render::LegendRect.
void DrawLegendLabels(const MetricsPanelData& data, int width, int height);
// The same for a scene drawn at width x height (nothing when it has no field slice).
void DrawSliceLegend(const render::Scene& scene, int width, int height);

}  // namespace tendril::app
