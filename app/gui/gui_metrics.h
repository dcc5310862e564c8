// The metrics window of the GUI: tip error, clearance, each tendon's strain against its
// limits, w(x), base pose, planner timing and frame time, events; and time plots of obstacle
// distances (paper Fig. 6b), strains and cycle time, sampled from snapshots.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "app/gui/widget_rects.h"
#include "app/scene/panels.h"
#include "app/worker/worker_types.h"

namespace tendril::app {

// Fixed-length histories for ImGui::PlotLines.
class TimePlots {
 public:
  static constexpr int kLength = 600;            // samples kept
  static constexpr double kSamplePeriod = 0.02;  // simulated seconds between samples

  // Takes a sample from `s` when enough simulated time passed (resets when time goes back).
  void Push(const Snapshot& s, double frame_ms);
  void Draw() const;

  struct Series {
    int obstacle_id = -1;  // clearance series: the obstacle's stable id
    std::string label;
    std::vector<float> values;  // ring buffer of kLength
  };
  // Per obstacle, in the snapshot's order, each history kept with its obstacle's id (an obstacle
  // removed takes its history with it; the others keep theirs).
  const std::vector<Series>& clearance() const { return clearance_; }
  // Sample k of the last `count` (0 the oldest) of a series.
  float Sample(const Series& s, int k) const {
    return s.values[((count_ < kLength ? 0 : head_) + k) % kLength];
  }
  int count() const { return count_; }

 private:
  void Add(std::vector<Series>* set, size_t i, const std::string& label, float v);

  double last_time_ = -1;
  int head_ = 0;                   // next write position
  int count_ = 0;                  // valid samples
  std::vector<Series> clearance_;  // per obstacle [mm]
  std::vector<Series> strain_;     // max |strain| per segment
  std::vector<Series> timing_;     // cycle time [us], period error p99 [us], frame [ms]
};

// Frame-time statistics of the UI loop.
class FrameStats {
 public:
  void Add(double ms);
  double last_ms() const { return last_; }
  double mean_ms() const { return n_ ? sum_ / n_ : 0; }
  double Percentile(double p) const;  // over the last 1000 frames
  long long frames() const { return n_; }

 private:
  std::deque<double> recent_;
  double last_ = 0, sum_ = 0;
  long long n_ = 0;
};

// Default width of the Metrics window, placed at the right edge [px].
inline constexpr int kMetricsWindowWidth = 340;

// The key numbers of a snapshot, as the headless frames show them.
MetricsPanelData KeyMetricsOf(const Snapshot& s);

void DrawMetricsWindow(const Snapshot& s, const FrameStats& frames, const TimePlots& plots,
                       WidgetRects* rects);

}  // namespace tendril::app
