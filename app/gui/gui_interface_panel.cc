#include "app/gui/gui_interface_panel.h"

#include <imgui.h>

#include <algorithm>

#include "app/gui/gui_metrics.h"

namespace tendril::app {

void DrawInterfaceWindow(const InterfaceStatus& st, int width, int height, WidgetRects* rects) {
  // At the bottom, between the Input window (which ends at x = 646) and the Metrics window, so
  // that it hides no control (docs/INTERFACE.md, The GUI); its text wraps to that width.
  const float right = static_cast<float>(width - kMetricsWindowWidth - 16);
  const float w = std::clamp(right - 654.0f, 260.0f, 420.0f);
  ImGui::SetNextWindowPos(ImVec2(std::max(8.0f, right - w), static_cast<float>(height) - 8),
                          ImGuiCond_FirstUseEver, ImVec2(0, 1));
  ImGui::SetNextWindowSize(ImVec2(w, 200), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Interface")) {
    ImGui::End();
    return;
  }
  rects->Panel("interface");
  ImGui::TextWrapped("%s", st.address.c_str());
  rects->Item("interface-address");
  ImGui::TextWrapped("%s",
                     st.curve ? "CurveZMQ, allowlisted clients only" : "loopback, no encryption");
  ImGui::Text("clients %d   commands %lld   errors %lld", st.clients_seen, st.commands, st.errors);
  rects->Item("interface-counts");
  ImGui::Text("%.0f commands/s   states %lld", st.commands_per_s, st.publications);
  rects->Item("interface-rate");
  if (st.last_command_age_s < 0) {
    ImGui::TextUnformatted("last command: none yet");
  } else {
    ImGui::Text("last command %.2f s ago", st.last_command_age_s);
  }
  rects->Item("interface-age");
  ImGui::Text("watchdog: %s (%lld stops)", st.twist_active ? "twist in effect" : "idle",
              st.watchdog_stops);
  rects->Item("interface-watchdog");
  // The newest error first, in the error colour (docs/INTERFACE.md, The GUI).
  int n = 0;
  for (auto it = st.last_errors.rbegin(); it != st.last_errors.rend(); ++it, ++n) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.55f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", it->c_str());
    ImGui::PopStyleColor();
    if (n == 0) rects->Item("interface-last-error");
  }
  ImGui::End();
}

}  // namespace tendril::app
