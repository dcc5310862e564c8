#include "platform/glfw_window.h"

// glad before GLFW, so that GLFW does not pull in a system GL header.
#include "render/gl.h"
// clang-format off
#include <GLFW/glfw3.h>
// clang-format on
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include <cmath>

namespace tendril::app {
namespace {

constexpr std::array<int, static_cast<int>(Key::kCount)> kGlfwKeys = {
    GLFW_KEY_SPACE,  GLFW_KEY_Q,       GLFW_KEY_LEFT,      GLFW_KEY_RIGHT, GLFW_KEY_UP,
    GLFW_KEY_DOWN,   GLFW_KEY_PAGE_UP, GLFW_KEY_PAGE_DOWN, GLFW_KEY_HOME,  GLFW_KEY_DELETE,
    GLFW_KEY_ESCAPE, GLFW_KEY_R,       GLFW_KEY_P,         GLFW_KEY_S,     GLFW_KEY_N,
    GLFW_KEY_F,      GLFW_KEY_W,       GLFW_KEY_A,         GLFW_KEY_D,     GLFW_KEY_E,
    GLFW_KEY_X,      GLFW_KEY_Y,       GLFW_KEY_Z,         GLFW_KEY_1,     GLFW_KEY_2,
    GLFW_KEY_3,      GLFW_KEY_4,       GLFW_KEY_EQUAL,     GLFW_KEY_MINUS, GLFW_KEY_F12,
    GLFW_KEY_END,    GLFW_KEY_I,       GLFW_KEY_J,         GLFW_KEY_K,     GLFW_KEY_L,
    GLFW_KEY_U,      GLFW_KEY_O};

int g_windows = 0;  // glfwInit / glfwTerminate pairing

}  // namespace

std::unique_ptr<GlfwWindow> GlfwWindow::Create(const WindowOptions& options, std::string* error) {
  if (g_windows == 0 && !glfwInit()) {
    const char* msg = nullptr;
    glfwGetError(&msg);
    *error = std::string("GLFW: cannot initialise (") + (msg ? msg : "no display?") + ")";
    return nullptr;
  }
  ++g_windows;
  std::unique_ptr<GlfwWindow> w(new GlfwWindow());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  w->window_ =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!w->window_) {
    const char* msg = nullptr;
    glfwGetError(&msg);
    *error = std::string("GLFW: cannot open a GL 3.3 core window (") + (msg ? msg : "?") + ")";
    return nullptr;
  }
  glfwMakeContextCurrent(w->window_);
  // Sticky keys: a press shorter than a frame still reads as pressed once (KeyPressed).
  glfwSetInputMode(w->window_, GLFW_STICKY_KEYS, GLFW_TRUE);
  glfwSwapInterval(options.vsync ? 1 : 0);
  if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress))) {
    *error = "glad: cannot load GL 3.3 core through glfwGetProcAddress";
    return nullptr;
  }
  return w;
}

GlfwWindow::~GlfwWindow() {
  ShutdownImGuiBackend();
  if (window_) glfwDestroyWindow(window_);
  if (--g_windows == 0) glfwTerminate();
}

bool GlfwWindow::InitImGuiBackend() {
  imgui_backend_ = ImGui_ImplGlfw_InitForOpenGL(window_, true);
  return imgui_backend_;
}

void GlfwWindow::ShutdownImGuiBackend() {
  if (imgui_backend_) ImGui_ImplGlfw_Shutdown();
  imgui_backend_ = false;
}

void GlfwWindow::ImGuiNewFrame() { ImGui_ImplGlfw_NewFrame(); }

void GlfwWindow::PollEvents() {
  glfwPollEvents();
  for (int k = 0; k < static_cast<int>(Key::kCount); ++k) {
    const bool down = glfwGetKey(window_, kGlfwKeys[k]) == GLFW_PRESS;
    pressed_[k] = down && !down_[k];
    down_[k] = down;
  }
}

void GlfwWindow::SwapBuffers() { glfwSwapBuffers(window_); }
bool GlfwWindow::ShouldClose() const { return glfwWindowShouldClose(window_); }
void GlfwWindow::RequestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

bool GlfwWindow::MakeCurrent() {
  if (!window_) return false;
  glfwMakeContextCurrent(window_);
  return true;
}

int GlfwWindow::width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int GlfwWindow::height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

double GlfwWindow::Time() const { return glfwGetTime(); }

bool GlfwWindow::KeyDown(Key key) const { return down_[static_cast<int>(key)]; }

bool GlfwWindow::CtrlDown() const {
  return glfwGetKey(window_, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
         glfwGetKey(window_, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
}

bool GlfwWindow::ShiftDown() const {
  return glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
         glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
}

bool GlfwWindow::AltDown() const {
  return glfwGetKey(window_, GLFW_KEY_LEFT_ALT) == GLFW_PRESS ||
         glfwGetKey(window_, GLFW_KEY_RIGHT_ALT) == GLFW_PRESS;
}

std::optional<JoystickState> GlfwWindow::Joystick() const {
  for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
    if (!glfwJoystickPresent(jid)) continue;
    JoystickState js;
    const char* name = glfwGetJoystickName(jid);
    js.name = name ? name : "joystick";
    int count = 0;
    const float* axes = glfwGetJoystickAxes(jid, &count);
    js.num_axes = std::min(count, static_cast<int>(js.axes.size()));
    for (int i = 0; i < js.num_axes; ++i) js.axes[i] = axes[i];
    // GLFW reports stick y down-positive; flip so that up is positive.
    if (js.num_axes > 1) js.axes[1] = -js.axes[1];
    if (js.num_axes > 3) js.axes[3] = -js.axes[3];
    return js;
  }
  return std::nullopt;
}

std::optional<GamepadState> GlfwWindow::Gamepad() const {
  for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
    GLFWgamepadstate st;
    if (!glfwJoystickIsGamepad(jid) || !glfwGetGamepadState(jid, &st)) continue;
    GamepadState g;
    const char* name = glfwGetGamepadName(jid);
    g.name = name ? name : "gamepad";
    for (int i = 0; i < 6; ++i) g.axes[i] = st.axes[i];
    for (int i = 0; i < 15; ++i) g.buttons[i] = st.buttons[i] == GLFW_PRESS;
    return g;
  }
  return std::nullopt;
}

std::string GlfwWindow::Description() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", " + (v ? v : "?");
}

}  // namespace tendril::app
