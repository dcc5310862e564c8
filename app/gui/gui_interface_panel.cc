#include "app/gui/gui_interface_panel.h"

#include <imgui.h>

namespace tendril::app {

void DrawInterfaceWindow(const InterfaceStatus& st, int width, int height) {
  (void)width;
  ImGui::SetNextWindowPos(ImVec2(8, static_cast<float>(height) - 190), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(380, 180), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Interface")) {
    ImGui::End();
    return;
  }
  ImGui::TextUnformatted(st.address.c_str());
  ImGui::Text("%s", st.curve ? "CurveZMQ, allowlisted clients only" : "loopback, no encryption");
  ImGui::Text("clients seen %d   commands %lld   errors %lld", st.clients_seen, st.commands,
              st.errors);
  ImGui::Text("%.0f commands/s   states sent %lld", st.commands_per_s, st.publications);
  if (st.last_command_age_s < 0) {
    ImGui::TextUnformatted("last command: none yet");
  } else {
    ImGui::Text("last command %.2f s ago", st.last_command_age_s);
  }
  ImGui::Text("watchdog: %s (%lld stops)", st.twist_active ? "twist in effect" : "idle",
              st.watchdog_stops);
  for (auto it = st.last_errors.rbegin(); it != st.last_errors.rend(); ++it) {
    ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.4f, 1.0f), "%s", it->c_str());
  }
  ImGui::End();
}

}  // namespace tendril::app
