// ImGui on top of the current GL 3.3 core context, through the OpenGL3 backend built against
// glad (docs/ARCHITECTURE.md, Rendering). The GUI feeds input through the GLFW backend before
// BeginFrame; the headless path only sets the display size.
#pragma once

#include <string>

namespace tendril::app {

class ImGuiLayer {
 public:
  ImGuiLayer() = default;
  ~ImGuiLayer();  // needs the context of Init to be current
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Creates the ImGui context and the OpenGL3 backend objects. False with *error on failure.
  bool Init(std::string* error);
  // Starts a frame of width x height pixels; dt is the time since the last frame [s].
  void BeginFrame(int width, int height, double dt);
  // Renders the frame's draw lists into the currently bound framebuffer.
  void EndFrame();
  // Ends a frame without drawing it: auto-sized windows need one frame to measure themselves,
  // so a single headless frame runs one of these first.
  void DiscardFrame();

 private:
  bool initialized_ = false;
};

}  // namespace tendril::app
