#include "platform/imgui_layer.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

namespace tendril::app {

ImGuiLayer::~ImGuiLayer() {
  if (!initialized_) return;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

bool ImGuiLayer::Init(std::string* error) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini next to headless runs
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui::DestroyContext();
    *error = "ImGui: the OpenGL3 backend failed to initialise";
    return false;
  }
  initialized_ = true;
  return true;
}

void ImGuiLayer::BeginFrame(int width, int height, double dt) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = dt > 0 ? static_cast<float>(dt) : 1.0f / 60.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::DiscardFrame() { ImGui::EndFrame(); }

void ImGuiLayer::EndFrame() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace tendril::app
