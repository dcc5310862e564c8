#include "devices/input/spacemouse.h"

#include <poll.h>
#include <spnav.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace tendril::input {
namespace {

// Whether something accepts connections at `path`. libspnav allocates on every spnav_open and
// does not free it when the connection fails, so it is asked only when a daemon is there.
bool DaemonListening(const std::string& path) {
  const int s = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s < 0) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  const bool ok = connect(s, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  close(s);
  return ok;
}

}  // namespace

double SteadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string SpaceMouse::SocketPath() {
  const char* env = std::getenv("SPNAV_SOCKET");
  return env && *env ? env : "/var/run/spnav.sock";
}

std::array<double, 3> ViewAxesFromTranslation(const std::array<int, 3>& t, double full_scale) {
  const double s = full_scale > 0 ? 1.0 / full_scale : 0.0;
  auto axis = [&](int v) { return std::clamp(v * s, -1.0, 1.0); };
  return {axis(t[0]), axis(t[1]), -axis(t[2])};
}

SpaceMouse::SpaceMouse() { state_.status = "not started"; }

SpaceMouse::~SpaceMouse() { Stop(); }

void SpaceMouse::Start(const std::string& client_name) {
  if (thread_.joinable()) return;
  client_name_ = client_name;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
}

void SpaceMouse::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

SpaceMouseState SpaceMouse::State() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

std::vector<ButtonEvent> SpaceMouse::TakeButtons() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ButtonEvent> out;
  out.swap(buttons_);
  return out;
}

void SpaceMouse::Run() {
  while (!stop_) {
    if (!open_) {
      if (!Connect()) {
        // Once a second, in short sleeps so that Stop() is prompt.
        for (int i = 0; i < 20 && !stop_; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      }
      continue;
    }
    pollfd p{spnav_fd(), POLLIN, 0};
    const int r = poll(&p, 1, 50);
    if (r < 0) continue;  // EINTR
    if (r == 0) continue;
    if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) || !ReadEvents()) {
      Disconnect("SpaceMouse disconnected: spacenavd went away; reconnecting");
    }
  }
  if (open_) Disconnect("stopped");
}

bool SpaceMouse::Connect() {
  const std::string path = SocketPath();
  if (!DaemonListening(path) || spnav_open() == -1) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_.connected || state_.connects == 0) {
      state_.status = "no spacenavd at " + path;
    }
    state_.connected = false;
    return false;
  }
  open_ = true;
  spnav_client_name(client_name_.c_str());
  char name[128] = "";
  if (spnav_dev_name(name, sizeof(name)) < 0) name[0] = 0;
  const int axes = spnav_dev_axes();
  const int buttons = spnav_dev_buttons();
  std::lock_guard<std::mutex> lock(mutex_);
  state_.connected = true;
  state_.device = name;
  state_.axes = axes;
  state_.buttons = buttons;
  state_.status = spnav_protocol() >= 1 ? "connected" : "connected (old daemon protocol)";
  state_.translation = {0, 0, 0};
  state_.rotation = {0, 0, 0};
  ++state_.connects;
  return true;
}

void SpaceMouse::Disconnect(const std::string& why) {
  spnav_close();
  open_ = false;
  std::lock_guard<std::mutex> lock(mutex_);
  state_.connected = false;
  state_.status = why;
  state_.translation = {0, 0, 0};
  state_.rotation = {0, 0, 0};
}

bool SpaceMouse::ReadEvents() {
  // spnav_poll_event cannot tell "no event" from "the daemon closed": peek first.
  char c;
  const ssize_t peek = recv(spnav_fd(), &c, 1, MSG_PEEK | MSG_DONTWAIT);
  if (peek == 0) return false;
  spnav_event ev;
  while (spnav_poll_event(&ev) != 0) {
    const double t = SteadyNow();
    SpaceMouseState copy;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (ev.type == SPNAV_EVENT_MOTION) {
        state_.translation = {ev.motion.x, ev.motion.y, ev.motion.z};
        state_.rotation = {ev.motion.rx, ev.motion.ry, ev.motion.rz};
        state_.motion_t = t;
        ++state_.motion_events;
        if (on_motion_) copy = state_;
      } else if (ev.type == SPNAV_EVENT_BUTTON) {
        if (buttons_.size() < 256) buttons_.push_back({ev.button.bnum, ev.button.press != 0, t});
      }
    }
    if (ev.type == SPNAV_EVENT_MOTION && on_motion_) on_motion_(copy);
  }
  return true;
}

}  // namespace tendril::input
