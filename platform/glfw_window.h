// The one file that talks to GLFW (docs/ARCHITECTURE.md, Code conventions: the platform at the
// edge): a window with a current GL 3.3 core context and glad loaded, the ImGui GLFW backend, keys,
// the joystick and the clock. Everything above it sees "a GL context of size W x H" and the small
// enums below.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "platform/gl_context.h"

struct GLFWwindow;

namespace tendril::app {

struct WindowOptions {
  std::string title = "Tendril";
  int width = 1280;
  int height = 800;
  bool vsync = true;
};

// Keys the GUI reacts to (mapped to GLFW key codes inside glfw_window.cc only).
enum class Key {
  kSpace,
  kQ,
  kLeft,
  kRight,
  kUp,
  kDown,
  kPageUp,
  kPageDown,
  kHome,
  kDelete,
  kEscape,
  kR,
  kP,
  kS,
  kN,
  kF,
  kW,
  kA,
  kD,
  kE,
  kX,
  kY,
  kZ,
  k1,
  k2,
  k3,
  k4,
  kEqual,
  kMinus,
  kF12,
  kEnd,
  kI,
  kJ,
  kK,
  kL,
  kU,
  kO,
  kCount
};

// The first connected gamepad: sticks in [-1, 1] (y up positive), trigger-like axes raw.
struct JoystickState {
  std::string name;
  std::array<float, 6> axes{};  // left x, left y, right x, right y, and two more if present
  int num_axes = 0;
};

// The first gamepad that GLFW knows in the standard layout (glfwGetGamepadState): axes left x,
// left y, right x, right y (y down-positive, as GLFW gives them), left and right trigger (-1
// released); the 15 buttons A, B, X, Y, bumpers, Back, Start, Guide, thumbs, d-pad.
struct GamepadState {
  std::string name;
  std::array<float, 6> axes{};
  std::array<bool, 15> buttons{};
};

class GlfwWindow : public GlContext {
 public:
  // Opens the window, makes its context current, loads glad. Null with *error on failure.
  static std::unique_ptr<GlfwWindow> Create(const WindowOptions& options, std::string* error);
  ~GlfwWindow() override;
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  // ImGui's GLFW platform backend on this window (after ImGui::CreateContext).
  bool InitImGuiBackend();
  void ShutdownImGuiBackend();
  void ImGuiNewFrame();  // before ImGui::NewFrame

  void PollEvents();
  void SwapBuffers();
  bool ShouldClose() const;
  void RequestClose();
  bool MakeCurrent() override;
  // Framebuffer size [px].
  int width() const override;
  int height() const override;
  // Seconds on GLFW's monotonic clock.
  double Time() const;

  bool KeyDown(Key key) const;
  // True once per press (edge since the last PollEvents).
  bool KeyPressed(Key key) const { return pressed_[static_cast<int>(key)]; }
  bool CtrlDown() const;
  bool ShiftDown() const;
  bool AltDown() const;
  std::optional<JoystickState> Joystick() const;
  std::optional<GamepadState> Gamepad() const;
  // "GL_RENDERER, GL_VERSION".
  std::string Description() const override;

 private:
  GlfwWindow() = default;
  GLFWwindow* window_ = nullptr;
  bool imgui_backend_ = false;
  std::array<bool, static_cast<int>(Key::kCount)> down_{};
  std::array<bool, static_cast<int>(Key::kCount)> pressed_{};
};

}  // namespace tendril::app
