// What every window of the app opens the same way: the GLFW window with its GL context, the
// renderer (MSAA off on software rasterisers) and ImGui with its layout file; plus the camera's
// mouse bindings and the --screenshot-at option, shared by `tendril gui` and `tendril replay`.
#pragma once

#include <memory>
#include <string>

#include "app/gui/view_controller.h"
#include "platform/glfw_window.h"
#include "platform/imgui_layer.h"
#include "render/renderer.h"

namespace tendril::app {

class GuiContext {
 public:
  // Opens the window, the renderer with `msaa` samples (-1: 4, or 0 on a software
  // rasteriser) and ImGui. False with *error on failure.
  bool Open(const WindowOptions& options, int msaa, std::string* error);
  // Tears down in the order GL needs: ImGui backend, ImGui, renderer, window.
  void Close();
  ~GuiContext() { Close(); }

  GlfwWindow& window() { return *window_; }
  render::Renderer& renderer() { return *renderer_; }
  ImGuiLayer& imgui() { return *imgui_; }

 private:
  std::unique_ptr<GlfwWindow> window_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<ImGuiLayer> imgui_;
  std::string ini_path_;
};

// The camera from the mouse (ImGui's input state of this frame): left-drag orbits, Shift+left,
// right or middle drag pans, the wheel zooms. Nothing while ImGui wants the mouse.
void CameraFromMouse(ViewController* view, int viewport_height);

// --screenshot-at S:FILE: a screenshot S wall seconds after start.
struct TimedScreenshot {
  double at_s = -1;  // -1: none
  std::string path;
};
// "S:FILE" -> seconds and path ("screenshot.png" without a path). False for a bad S.
bool ParseScreenshotAt(const std::string& spec, TimedScreenshot* out);

// Where ImGui keeps the window layout: $XDG_CONFIG_HOME/tendril/imgui.ini, else
// ~/.config/tendril/imgui.ini (the folder is created). Empty when neither is known.
std::string LayoutIniPath();

}  // namespace tendril::app
