#include "app/gui/gui_metrics.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/loop/run_metrics.h"

namespace tendril::app {

void TimePlots::Add(std::vector<Series>* set, size_t i, const std::string& label, float v) {
  if (set->size() <= i) set->resize(i + 1);
  Series& s = (*set)[i];
  if (s.values.empty()) s.values.assign(kLength, 0.0f);
  s.label = label;
  s.values[head_] = v;
}

void TimePlots::Push(const Snapshot& s, double frame_ms) {
  if (s.time_s < last_time_) {  // reset or load: start over
    clearance_.clear();
    strain_.clear();
    timing_.clear();
    head_ = count_ = 0;
    last_time_ = -1;
  }
  if (last_time_ >= 0 && s.time_s - last_time_ < kSamplePeriod) return;
  last_time_ = s.time_s;
  // The clearance histories follow their obstacles by id (docs/ARCHITECTURE.md, The obstacle
  // table): reordered to the snapshot's list, a new obstacle's started, a removed one's dropped.
  std::vector<Series> by_id;
  by_id.reserve(s.obstacle_clearance.size());
  for (size_t b = 0; b < s.obstacle_clearance.size(); ++b) {
    const int id = b < s.obstacles.size() ? s.obstacles[b].id : static_cast<int>(b);
    auto it = std::find_if(clearance_.begin(), clearance_.end(),
                           [&](const Series& c) { return c.obstacle_id == id; });
    by_id.push_back(it != clearance_.end() ? std::move(*it) : Series{});
    by_id.back().obstacle_id = id;
    const std::string& name = b < s.obstacles.size() ? s.obstacles[b].name : std::string();
    Add(&by_id, b,
        (name.empty() ? "obstacle " + std::to_string(id + 1) : "'" + name + "'") + " [mm]",
        static_cast<float>(s.obstacle_clearance[b] * 1e3));
  }
  clearance_ = std::move(by_id);
  for (size_t seg = 0; seg * 3 < s.tendon_strain.size(); ++seg) {
    float m = 0;
    for (int j = 0; j < 3; ++j)
      m = std::max(m, std::abs(static_cast<float>(s.tendon_strain[3 * seg + j])));
    Add(&strain_, seg, "segment " + std::to_string(seg + 1) + " |strain|", m);
  }
  Add(&timing_, 0, "cycle [us]", static_cast<float>(s.timing.cycle_us));
  Add(&timing_, 1, "period error p99 [us]", static_cast<float>(s.timing.period_error_p99_us));
  Add(&timing_, 2, "frame [ms]", static_cast<float>(frame_ms));
  head_ = (head_ + 1) % kLength;
  count_ = std::min(count_ + 1, kLength);
}

void TimePlots::Draw() const {
  auto draw = [&](const std::vector<Series>& set, float lo, float hi, bool auto_range) {
    for (const Series& s : set) {
      if (s.values.empty()) continue;
      // Oldest sample first: PlotLines' offset is the index of the first value.
      const int offset = count_ < kLength ? 0 : head_;
      const int n = count_;
      float mn = hi, mx = lo;
      for (int i = 0; i < n; ++i) {
        const float v = s.values[(offset + i) % kLength];
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
      char overlay[96];
      const float last = n ? s.values[(head_ + kLength - 1) % kLength] : 0;
      std::snprintf(overlay, sizeof overlay, "%s: %.2f", s.label.c_str(), last);
      const float a = auto_range ? std::min(lo, mn) : lo;
      const float b = auto_range ? std::max(hi, mx * 1.1f) : hi;
      ImGui::PlotLines("##plot", s.values.data(), n, offset, overlay, a, b,
                       ImVec2(ImGui::GetContentRegionAvail().x, 48));
    }
  };
  ImGui::TextDisabled("obstacle to body surface distance (Fig. 6b), last %.0f s",
                      kLength * kSamplePeriod);
  ImGui::PushID("clear");
  draw(clearance_, 0.0f, 30.0f, true);
  ImGui::PopID();
  ImGui::TextDisabled("tendon strain |l - L| / (zeta L); 1 = limit");
  ImGui::PushID("strain");
  draw(strain_, 0.0f, 1.0f, true);
  ImGui::PopID();
  ImGui::PushID("timing");
  draw(timing_, 0.0f, 1.0f, true);
  ImGui::PopID();
}

void FrameStats::Add(double ms) {
  last_ = ms;
  sum_ += ms;
  ++n_;
  recent_.push_back(ms);
  if (recent_.size() > 1000) recent_.pop_front();
}

double FrameStats::Percentile(double p) const {
  if (recent_.empty()) return 0;
  std::vector<double> v(recent_.begin(), recent_.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * v.size())) - 1);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

MetricsPanelData KeyMetricsOf(const Snapshot& s) {
  MetricsPanelData d;
  d.scenario = s.scenario ? s.scenario->name : "";
  d.planner = PlannerLabel(s.params);
  d.time_s = s.time_s;
  d.tip_error_m = s.tip_error;
  d.has_obstacles = !s.obstacles.empty();
  if (s.min_clearance < RunMetrics::kNotMeasured) d.min_clearance_m = s.min_clearance;
  if (!s.tendon_strain.empty()) d.max_tendon_strain = 0;
  for (double e : s.tendon_strain) d.max_tendon_strain = std::max(d.max_tendon_strain, std::abs(e));
  d.collisions = static_cast<int>(s.collisions);
  if (s.holding) d.notes.push_back("HOLD");
  return d;
}

// The worker's global guide (docs/CONVENTIONS.md, Global guide: in the loop): state, plans and
// the last planning time.
static void DrawGuideMetrics(const GuideView& g) {
  if (!g.active) return;
  const char* state = g.planning ? "planning" : g.following ? "following" : "no path";
  ImGui::Text("guide: %s  plans %d (failed %d)", state, g.plans, g.failures);
  ImGui::Text("  last plan %.1f ms", g.last_plan_ms);
  if (g.message[0]) ImGui::TextWrapped("  %s", g.message);
}

void DrawMetricsWindow(const Snapshot& s, const FrameStats& frames, const TimePlots& plots,
                       WidgetRects* rects) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Size.x - kMetricsWindowWidth - 8, 64), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(kMetricsWindowWidth, std::max(200.0f, vp->Size.y - 72)),
                           ImGuiCond_FirstUseEver);
  ImGui::Begin("Metrics");
  rects->Panel("metrics");
  ImGui::PushTextWrapPos(0.0f);  // a long line wraps at the panel's edge instead of being cut
  const WorkerTiming& t = s.timing;
  ImGui::Text("planner %.0f Hz (of %.0f)  cycle %.1f us", t.achieved_hz, t.rate_hz, t.cycle_us);
  rects->Item("metrics-rate");
  ImGui::Text("period error p99 %.0f us  max %.0f us", t.period_error_p99_us,
              t.period_error_max_us);
  rects->Item("metrics-period");
  ImGui::Text("overruns %lld  %s", t.overruns, t.realtime ? "SCHED_FIFO" : "normal prio");
  rects->Item("metrics-overruns");
  ImGui::Text("UI frame %.1f ms (p99 %.1f ms)", frames.last_ms(), frames.Percentile(0.99));
  rects->Item("metrics-frame");
  ImGui::Separator();
  DrawKeyMetrics(KeyMetricsOf(s));
  // The run summary's target_reached and miss reason (docs/CONVENTIONS.md, Command line).
  if (!s.reach.judged) {
    ImGui::TextUnformatted("target moving");
  } else if (s.reach.reached) {
    ImGui::TextColored(ImVec4(0.4f, 0.9f, 0.4f, 1), "target reached (within %.1f mm)",
                       1e3 * s.reach.tolerance);
  } else {
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "target not reached, %.1f mm off",
                       1e3 * s.reach.error);
    ImGui::TextWrapped("likely %s", s.reach.reason);
  }
  rects->Item("metrics-reach");
  char run_clearance[32] = "n/a";
  if (s.run_min_clearance < RunMetrics::kNotMeasured) {
    std::snprintf(run_clearance, sizeof run_clearance, "%.2f mm", 1e3 * s.run_min_clearance);
  }
  ImGui::Text("run: min clearance %s", run_clearance);
  rects->Item("metrics-run-clearance");
  ImGui::Text("run: max strain %.3f  limit cycles %lld", s.max_strain, s.limit_violations);
  rects->Item("metrics-run");
  ImGui::Text("w(x) %.3f   repulsions %d", s.w, s.active_repulsions);
  // What the planner plans on (docs/USER_GUIDE.md, Homing and the backbone observer).
  const SnapshotEstimate& e = s.estimate;
  if (std::strcmp(e.mode, "model") == 0) {
    ImGui::Text("estimate: model (encoders)");
  } else {
    ImGui::Text("estimate: %s  tip innovation %.2f mm", e.mode, e.innovation.norm() * 1e3);
    ImGui::Text("  offset sigma %.3f mm  model off %.2f mm", e.sigma * 1e3, e.disagreement * 1e3);
  }
  if (s.local_minimum || s.local_minimum_events > 0) {
    const ImVec4 amber(1.0f, 0.7f, 0.2f, 1.0f);
    ImGui::TextColored(amber, "local minimum: %s%s  (events %lld)", s.local_minimum ? "now" : "no",
                       s.escaping ? ", escaping" : "", s.local_minimum_events);
  }
  DrawGuideMetrics(s.guide);
  if (s.q.size() >= 6) {
    ImGui::Text("base xyz %.3f %.3f %.3f m", s.q[0], s.q[1], s.q[2]);
    ImGui::Text("base rpy %.1f %.1f %.1f deg", s.q[3] * 180 / M_PI, s.q[4] * 180 / M_PI,
                s.q[5] * 180 / M_PI);
  }
  if (ImGui::CollapsingHeader("Tendon strain", ImGuiTreeNodeFlags_DefaultOpen)) {
    // Bars from -1 (at (1 - zeta) L) to +1 (at (1 + zeta) L); centre = normal length.
    for (size_t i = 0; i < s.tendon_strain.size(); ++i) {
      const double e = s.tendon_strain[i];
      const float frac = static_cast<float>(std::clamp(0.5 + 0.5 * e, 0.0, 1.0));
      const bool near = std::abs(e) > 0.9;
      if (near) ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ImVec4(0.9f, 0.2f, 0.2f, 1));
      // The name and value left of the bar, not over its fill (where they were unreadable).
      const std::string name = "strain-l" + std::to_string(i / 3 + 1) + std::to_string(i % 3 + 1);
      ImGui::Text("l%zu%zu %+.2f", i / 3 + 1, i % 3 + 1, e);
      rects->Item(name);
      ImGui::SameLine(ImGui::CalcTextSize("l00 +0.000").x + ImGui::GetStyle().ItemSpacing.x);
      ImGui::ProgressBar(frac, ImVec2(-1, 14), "");
      rects->Item(name + "-bar");
      if (near) ImGui::PopStyleColor();
    }
  }
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) plots.Draw();
  if (ImGui::CollapsingHeader("Events")) {
    for (auto it = s.events.rbegin(); it != s.events.rend(); ++it) {
      ImGui::TextWrapped("%.2f s  %s  %s", it->time_s, it->name(), it->detail.c_str());
    }
  }
  ImGui::PopTextWrapPos();
  ImGui::End();
}

}  // namespace tendril::app
