#include "app/scene/panels.h"

#include <imgui.h>

#include <cmath>
#include <cstdio>

#include "render/renderer.h"

namespace tendril::app {

std::string PlannerLabel(const PlannerParams& p) {
  std::string label = PlannerMethodName(p.method);
  if (p.guide == GuideMode::kGlobal) label += ", guided (global path)";
  return label;
}

void DrawMetricsPanel(const MetricsPanelData& d) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.75f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing;
  ImGui::Begin(d.title.c_str(), nullptr, flags);
  DrawKeyMetrics(d);
  if (d.frame_ms >= 0) ImGui::Text("frame      %.1f ms", d.frame_ms);
  ImGui::End();
}

void DrawKeyMetrics(const MetricsPanelData& d) {
  if (!d.scenario.empty()) ImGui::Text("scenario   %s", d.scenario.c_str());
  if (!d.planner.empty()) ImGui::Text("planner    %s", d.planner.c_str());
  ImGui::Text("time       %.3f s", d.time_s);
  if (d.tip_error_m >= 0) ImGui::Text("tip error  %.2f mm", 1e3 * d.tip_error_m);
  // A quantity that does not exist reads n/a, never a number (docs/CONVENTIONS.md, Command line).
  if (d.has_obstacles && std::isfinite(d.min_clearance_m)) {
    ImGui::Text("clearance  %.2f mm", 1e3 * d.min_clearance_m);
  } else if (d.has_obstacles) {
    ImGui::TextUnformatted("clearance  n/a");
  }
  if (std::isfinite(d.max_tendon_strain)) {
    ImGui::Text("strain     %.2f", d.max_tendon_strain);
  } else {
    ImGui::TextUnformatted("strain     n/a");
  }
  if (d.collisions > 0) {
    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "collisions %d", d.collisions);
  }
  for (const std::string& note : d.notes) ImGui::TextUnformatted(note.c_str());
}

namespace {

void DrawLegendLabelsAt(const render::PixelRect& r, float value_min, float value_max) {
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const ImU32 color = IM_COL32(20, 20, 25, 255);
  char text[32];
  auto right_aligned = [&](float y, const char* s) {
    const ImVec2 size = ImGui::CalcTextSize(s);
    draw->AddText(ImVec2(r.x0 - 6 - size.x, y - 0.5f * size.y), color, s);
  };
  std::snprintf(text, sizeof(text), "%.1f", value_max);
  right_aligned(static_cast<float>(r.y0), text);
  std::snprintf(text, sizeof(text), "%.1f", value_min);
  right_aligned(static_cast<float>(r.y1), text);
  const char* label = "log10 U";
  const ImVec2 size = ImGui::CalcTextSize(label);
  draw->AddText(ImVec2(r.x1 - size.x, r.y0 - 8 - size.y), color, label);
}

}  // namespace

void DrawLegendLabels(const MetricsPanelData& d, int width, int height) {
  if (!d.has_slice) return;
  DrawLegendLabelsAt(render::LegendRect(width, height), d.slice_min, d.slice_max);
}

void DrawSliceLegend(const render::Scene& scene, int width, int height) {
  const render::FieldSlice& f = scene.slice;
  if (!f.visible) return;
  DrawLegendLabelsAt(render::LegendRect(width, height, f.legend_inset_right, f.legend_inset_bottom),
                     f.value_min, f.value_max);
}

}  // namespace tendril::app
