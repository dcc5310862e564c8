#include "app/gui/gui_context.h"

#include <imgui.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>

namespace tendril::app {

bool GuiContext::Open(const WindowOptions& options, int msaa, std::string* error) {
  window_ = GlfwWindow::Create(options, error);
  if (!window_) return false;
  renderer_ = std::make_unique<render::Renderer>();
  render::RenderOptions ro;
  // llvmpipe and friends pay dearly for multisampling at 1280x800; the default skips it there.
  const std::string gl = window_->Description();
  const bool software = gl.find("llvmpipe") != std::string::npos ||
                        gl.find("softpipe") != std::string::npos ||
                        gl.find("swrast") != std::string::npos;
  ro.samples = msaa >= 0 ? msaa : software ? 0 : 4;
  if (!renderer_->Init(ro, error)) {
    *error = "renderer: " + *error;
    return false;
  }
  imgui_ = std::make_unique<ImGuiLayer>();
  if (!imgui_->Init(error)) return false;
  if (!window_->InitImGuiBackend()) {
    *error = "ImGui GLFW backend failed";
    return false;
  }
  // Layout persists in the user's config folder.
  ini_path_ = LayoutIniPath();
  ImGui::GetIO().IniFilename = ini_path_.empty() ? nullptr : ini_path_.c_str();
  return true;
}

void GuiContext::Close() {
  if (window_) window_->ShutdownImGuiBackend();
  imgui_.reset();
  renderer_.reset();
  window_.reset();
}

void CameraFromMouse(ViewController* view, int viewport_height) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse) return;
  const Vec2 d(io.MouseDelta.x, io.MouseDelta.y);
  if (std::isfinite(d.x()) && std::isfinite(d.y()) && d.norm() > 0) {
    if (io.MouseDown[ImGuiMouseButton_Left] && !io.KeyShift) view->OrbitPixels(d.x(), d.y());
    if ((io.MouseDown[ImGuiMouseButton_Left] && io.KeyShift) ||
        io.MouseDown[ImGuiMouseButton_Right] || io.MouseDown[ImGuiMouseButton_Middle]) {
      view->PanPixels(d.x(), d.y(), viewport_height);
    }
  }
  if (io.MouseWheel != 0) view->ZoomSteps(io.MouseWheel);
}

bool ParseScreenshotAt(const std::string& spec, TimedScreenshot* out) {
  const size_t colon = spec.find(':');
  const std::string s = spec.substr(0, colon);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || v < 0) return false;
  out->at_s = v;
  out->path = colon == std::string::npos || colon + 1 == spec.size() ? "screenshot.png"
                                                                     : spec.substr(colon + 1);
  return true;
}

std::string LayoutIniPath() {
  std::string base;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) {
    base = x;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    base = std::string(home) + "/.config";
  } else {
    return "";
  }
  mkdir(base.c_str(), 0755);
  const std::string dir = base + "/tendril";
  mkdir(dir.c_str(), 0755);
  return dir + "/imgui.ini";
}

}  // namespace tendril::app
