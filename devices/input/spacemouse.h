// A 3Dconnexion SpaceMouse through libspnav and the spacenavd daemon it talks to over an AF_UNIX
// socket (docs/TELEOP.md, SpaceMouse). A thread of its own connects (SPNAV_SOCKET, else the
// daemon's default path), reads motion and button events, reconnects when the daemon restarts,
// and keeps the latest state for the UI thread to read. Without a daemon it keeps trying once a
// second and says so; nothing else changes.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace tendril::input {

// One button edge, in the order the daemon sent it.
struct ButtonEvent {
  int button = 0;
  bool pressed = false;
  double t = 0;  // steady-clock seconds when it was read
};

struct SpaceMouseState {
  bool connected = false;
  std::string device;         // the device's name as the daemon reports it ("" if unknown)
  std::string status;         // "connected", "no spacenavd at PATH", "spacenavd went away", ...
  int axes = 0, buttons = 0;  // as the daemon reports them
  // The last motion event: translation and rotation in the daemon's axes (x right, y up, z away
  // from the user), raw units, and when it came (steady-clock seconds; < 0: none yet).
  std::array<int, 3> translation{};
  std::array<int, 3> rotation{};
  double motion_t = -1;
  uint64_t motion_events = 0;
  uint64_t connects = 0;  // successful connections since start (a restart of the daemon adds one)
};

class SpaceMouse {
 public:
  SpaceMouse();
  ~SpaceMouse();
  SpaceMouse(const SpaceMouse&) = delete;
  SpaceMouse& operator=(const SpaceMouse&) = delete;

  // Called on the SpaceMouse's thread after every motion event, outside its lock, with the state
  // as it is then: for a caller that must act on an event without waiting for its own loop (the
  // GUI's teleop sends the target on at once). Set before Start().
  using MotionCallback = std::function<void(const SpaceMouseState&)>;
  void SetMotionCallback(MotionCallback callback) { on_motion_ = std::move(callback); }

  // Starts the thread (idempotent). `client_name` is sent to the daemon.
  void Start(const std::string& client_name = "tendril");
  void Stop();

  // The latest state, and the button edges since the last call (the UI thread drains them).
  SpaceMouseState State() const;
  std::vector<ButtonEvent> TakeButtons();

  // Where the daemon is looked for: $SPNAV_SOCKET, else /var/run/spnav.sock.
  static std::string SocketPath();

 private:
  void Run();
  bool Connect();  // on the thread
  void Disconnect(const std::string& why);
  bool ReadEvents();  // false when the daemon went away

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::string client_name_;
  mutable std::mutex mutex_;
  SpaceMouseState state_;
  std::vector<ButtonEvent> buttons_;
  bool open_ = false;  // libspnav's connection is open (thread only)
  MotionCallback on_motion_;
};

// The clock of every time stamp here: steady-clock seconds.
double SteadyNow();

// A motion event's translation as deflections in [-1, 1] in the view frame's convention (x right,
// y up, z toward the viewer): the daemon's z points away from the user, so it is negated.
// `full_scale` is the raw value of a full deflection (about 350 for current devices).
std::array<double, 3> ViewAxesFromTranslation(const std::array<int, 3>& t, double full_scale);

}  // namespace tendril::input
