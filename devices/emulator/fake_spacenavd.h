// A stand-in for the spacenavd daemon, for tests and demos without a SpaceMouse (docs/TELEOP.md,
// The fake daemon). It serves spacenavd's AF_UNIX client protocol at a path (point libspnav at it
// with SPNAV_SOCKET): the protocol-change handshake, the device queries that Debian's libspnav 1.0
// sends (name, axes, buttons, in its 24-byte string chunks), the client name, and motion and button
// events that a test or a script plays. Written from the protocol's description, apart from
// libspnav, so that each checks the other.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace tendril::emulator {

struct FakeSpacenavdOptions {
  std::string device_name = "3Dconnexion SpaceMouse Compact (Tendril fake)";
  int axes = 6;
  int buttons = 2;
  int protocol = 1;  // what it answers the protocol-change request with (0: never answers)
};

class FakeSpacenavd {
 public:
  explicit FakeSpacenavd(const FakeSpacenavdOptions& options = FakeSpacenavdOptions());
  ~FakeSpacenavd();
  FakeSpacenavd(const FakeSpacenavd&) = delete;
  FakeSpacenavd& operator=(const FakeSpacenavd&) = delete;

  // Binds and listens at `socket_path` (an old file there is replaced) and starts serving.
  bool Start(const std::string& socket_path, std::string* error);
  // Closes every client and the socket and removes the file: to a client, the daemon went away.
  void Stop();

  // Sends to every connected client that finished its handshake.
  void Motion(const std::array<int, 3>& translation, const std::array<int, 3>& rotation,
              int period_ms = 16);
  void Button(int button, bool pressed);

  int clients() const;  // connected now
  int handshakes() const { return handshakes_; }
  std::vector<std::string> client_names() const;

 private:
  struct Client {
    int fd = -1;
    int proto = -1;  // -1: before the handshake
    std::vector<uint8_t> in;
  };
  void Run();
  void Serve(Client* c);  // handles what the client sent
  void Answer(Client* c, const int32_t* req);
  void SendString(Client* c, int32_t type, const std::string& s);
  void Broadcast(const int32_t (&packet)[8]);

  FakeSpacenavdOptions options_;
  std::string path_;
  int listen_fd_ = -1;
  int wake_[2] = {-1, -1};
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> handshakes_{0};
  mutable std::mutex mutex_;
  std::vector<Client> clients_;
  std::vector<std::string> names_;
};

// Plays a script against a fake daemon: one event per line, "T motion X Y Z RX RY RZ",
// "T button B press|release", "T stop" (close the socket, as a killed daemon), "T start" (serve
// again), "T end"; T in seconds from the start, in order; '#' starts a comment. Returns false with
// "line N: what" in `error` on a bad script, before playing anything.
struct ScriptEvent {
  double t = 0;
  enum Kind { kMotion, kButton, kStop, kStart, kEnd } kind = kEnd;
  std::array<int, 6> motion{};
  int button = 0;
  bool pressed = false;
};
bool ParseSpacenavdScript(const std::string& text, std::vector<ScriptEvent>* events,
                          std::string* error);

}  // namespace tendril::emulator
