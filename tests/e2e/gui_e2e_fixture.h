// The GUI end-to-end suites' shared parts (tests/e2e): processes, Xvfb on a free display,
// xdotool, and the app's state dump (--dump-state) read as YAML.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/gui/picking.h"
#include "core/record/recording.h"
#include "platform/png_io.h"

namespace tendril::app::e2e {

using namespace std::chrono_literals;

inline bool Have(const std::string& tool) {
  return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

inline bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

// fork + exec with extra environment; returns the child's pid.
inline pid_t Spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                   const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    if (!log.empty()) {
      // One open file for both, so that neither overwrites the other's lines.
      if (freopen(log.c_str(), "w", stdout)) dup2(fileno(stdout), 2);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Waits for `pid` up to `timeout`; returns its exit code, or -1 (killed) on timeout.
inline int WaitExit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    std::this_thread::sleep_for(20ms);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

inline bool WaitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return pred();
}

inline YAML::Node ReadState(const std::string& path) {
  try {
    return YAML::LoadFile(path);  // JSON is YAML
  } catch (const std::exception&) {
    return YAML::Node();
  }
}

inline Vec3 V3(const YAML::Node& n) {
  return Vec3(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
}

inline ViewProjection ViewOf(const YAML::Node& state) {
  ViewProjection vp;
  const YAML::Node v = state["view"];
  vp.width = v["width"].as<int>();
  vp.height = v["height"].as<int>();
  for (int i = 0; i < 16; ++i) {
    vp.view(i / 4, i % 4) = v["view"][i].as<double>();
    vp.projection(i / 4, i % 4) = v["projection"][i].as<double>();
  }
  return vp;
}

// A free display number (":N"): no socket and no lock file; from TENDRIL_E2E_DISPLAY if set (to
// keep parallel runs of several checkouts apart). Empty when none of 70 is free.
inline std::string FreeDisplay() {
  const char* first = std::getenv("TENDRIL_E2E_DISPLAY");
  const int from = first ? std::atoi(first) : 91;
  for (int n = from; n < from + 70; ++n) {
    if (!Exists("/tmp/.X11-unix/X" + std::to_string(n)) &&
        !Exists("/tmp/.X" + std::to_string(n) + "-lock")) {
      return ":" + std::to_string(n);
    }
  }
  return "";
}

// Scene colours in a screenshot: an obstacle's red (kSceneObstacleColor, shaded) and the
// selection's amber (gui_scene.cc kSelected, shaded), anywhere within 3 px of `at`.
inline bool Near(const render::Image& img, const Vec2& at,
                 const std::function<bool(const uint8_t*)>& is) {
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const int x = static_cast<int>(std::lround(at.x())) + dx;
      const int y = static_cast<int>(std::lround(at.y())) + dy;
      if (x >= 0 && y >= 0 && x < img.width && y < img.height && is(img.At(x, y))) return true;
    }
  }
  return false;
}
inline bool ObstacleRed(const uint8_t* p) {
  return p[0] > 60 && p[0] > 3 * p[1] && p[0] > 3 * p[2];
}
inline bool SelectedAmber(const uint8_t* p) {
  return p[0] > 100 && p[1] > 0.65 * p[0] && p[2] < 0.4 * p[1];
}

class GuiE2eTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!Have("Xvfb")) GTEST_SKIP() << "Xvfb is not installed (Debian package xvfb)";
    if (!Have("xdotool")) GTEST_SKIP() << "xdotool is not installed (Debian package xdotool)";
    char tmpl[] = "/tmp/tendril-e2e-XXXXXX";
    dir_ = mkdtemp(tmpl);
    display_ = FreeDisplay();
    ASSERT_FALSE(display_.empty());
    socket_ = "/tmp/.X11-unix/X" + display_.substr(1);
    xvfb_ = Spawn({"Xvfb", display_, "-screen", "0", "1280x800x24", "-nolisten", "tcp"}, {},
                  dir_ + "/xvfb.log");
    ASSERT_TRUE(WaitUntil([&] { return Exists(socket_); }, 10s)) << "Xvfb did not start";
  }
  void TearDown() override {
    if (app_ > 0) WaitExit(app_, 100ms);
    if (emu_ > 0) {
      kill(emu_, SIGINT);  // Ctrl+C: the emulators stop and close their ptys
      WaitExit(emu_, 5s);
    }
    if (xvfb_ > 0) {
      kill(xvfb_, SIGTERM);
      WaitExit(xvfb_, 5s);
    }
    // Keep the logs and the state dump of a failure (or of every test with TENDRIL_E2E_KEEP set,
    // to look at its screenshots); tidy up after a pass.
    if (!dir_.empty() && !HasFailure() && !std::getenv("TENDRIL_E2E_KEEP")) {
      std::system(("rm -rf " + dir_).c_str());
    }
  }
  // Runs xdotool on the test's display.
  int Xdo(const std::string& args) {
    return std::system(
        ("export DISPLAY=" + display_ + "; xdotool " + args + " >/dev/null 2>&1").c_str());
  }
  // Focuses window `win`, switches to the front view (key 1), moves the pointer off the scene
  // (nothing hovered in the picture) and takes the session's first screenshot (F12): the state
  // dump that shows it, or nothing after 10 s.
  std::optional<YAML::Node> FrontViewShot(const std::string& win, const std::string& state) {
    Xdo("mousemove 640 780");
    Xdo("windowfocus --sync " + win);
    Xdo("key 1");
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    Xdo("mousemove 3 3");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    Xdo("key F12");
    YAML::Node s0;
    const bool shot = WaitUntil(
        [&] {
          s0 = ReadState(state);
          return s0 && s0["screenshots"] && s0["screenshots"].size() == 1;
        },
        std::chrono::seconds(10));
    if (!shot) return std::nullopt;
    return s0;
  }
  // Moves the pointer to pixel `p` of window `win`.
  void MoveTo(const std::string& win, const Vec2& p) {
    Xdo("mousemove --window " + win + " " + std::to_string(std::lround(p.x())) + " " +
        std::to_string(std::lround(p.y())));
  }
  // A real mouse drag with X events: to `press`, button down, eight steps to `drop`, a pause of
  // `before_release` (for the last move to be drawn and taken), button up.
  void Drag(const std::string& win, const Vec2& press, const Vec2& drop,
            std::chrono::milliseconds before_release = std::chrono::milliseconds(300)) {
    MoveTo(win, press);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Xdo("mousedown 1");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (int i = 1; i <= 8; ++i) {
      MoveTo(win, press + (drop - press) * (i / 8.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(80));
    }
    std::this_thread::sleep_for(before_release);
    Xdo("mouseup 1");
  }
  // Runs `tendril ARGS` on the test's display (its config in the test's folder, output in
  // `log`), waits for its state dump `state` and its window, and focuses it: the window's id,
  // "" when it did not come up.
  std::string StartApp(const std::vector<std::string>& args, const std::string& state,
                       const std::string& log) {
    std::vector<std::string> argv = {TENDRIL_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    app_ = Spawn(argv,
                 {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
                 log);
    if (!WaitUntil([&] { return Exists(state); }, std::chrono::seconds(30))) return "";
    const std::string win = XdoOut("search --sync --name Tendril");
    if (win.empty()) return "";
    Xdo("mousemove 640 780");  // over the window (keyboard focus follows the pointer)
    Xdo("windowfocus --sync " + win);
    return win;
  }
  // The middle of a widget a state dump names, if it is on screen.
  static std::optional<Vec2> WidgetCenter(const YAML::Node& s, const std::string& name) {
    if (!s || !s["widgets"]) return std::nullopt;
    const YAML::Node r = s["widgets"][name];
    if (!r || r.size() != 4) return std::nullopt;
    const Vec2 lo(r[0].as<double>(), r[1].as<double>()), hi(r[2].as<double>(), r[3].as<double>());
    if (lo.y() < 0 || hi.y() > 795 || hi.x() <= lo.x()) return std::nullopt;
    return 0.5 * (lo + hi);
  }
  // A left click at pixel `p` of window `win`, with the pauses a frame needs to see it.
  void Click(const std::string& win, const Vec2& p) {
    MoveTo(win, p);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    Xdo("mousedown 1");
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    Xdo("mouseup 1");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  // The first output line of xdotool (e.g. a window id).
  std::string XdoOut(const std::string& args) {
    FILE* p =
        popen(("export DISPLAY=" + display_ + "; xdotool " + args + " 2>/dev/null").c_str(), "r");
    if (!p) return "";
    char buf[128] = "";
    if (!fgets(buf, sizeof buf, p)) buf[0] = 0;
    pclose(p);
    std::string out = buf;
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  }

  std::string dir_, display_, socket_;
  pid_t xvfb_ = -1, app_ = -1, emu_ = -1;
};

}  // namespace tendril::app::e2e
