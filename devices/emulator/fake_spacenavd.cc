#include "devices/emulator/fake_spacenavd.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>

namespace tendril::emulator {
namespace {

// spacenavd's client protocol (docs/TELEOP.md, The fake daemon): requests and replies are eight
// native-endian int32 (a type, then data[7], data[6] the status); events are eight int32 too.
constexpr int32_t kReqTag = 0x7faa0000;
constexpr int32_t kReqChangeProto = 0x5500;
constexpr int32_t kReqSetName = 0x1000, kReqSetSens = 0x1001, kReqGetSens = 0x1002;
constexpr int32_t kReqSetEvmask = 0x1003, kReqGetEvmask = 0x1004;
constexpr int32_t kReqDevName = 0x2000, kReqDevPath = 0x2001, kReqDevAxes = 0x2002;
constexpr int32_t kReqDevButtons = 0x2003, kReqDevUsbId = 0x2004, kReqDevType = 0x2005;
constexpr int32_t kEventMotion = 0, kEventPress = 1, kEventRelease = 2;
constexpr int kChunk = 24;               // string bytes per packet
constexpr int32_t kContinued = 0x10000;  // data[6] flag of a string's later packets
constexpr size_t kPacket = 8 * sizeof(int32_t);

bool WriteAll(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = send(fd, p, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;  // a client that does not read loses events, as with the daemon
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

FakeSpacenavd::FakeSpacenavd(const FakeSpacenavdOptions& options) : options_(options) {}

FakeSpacenavd::~FakeSpacenavd() { Stop(); }

bool FakeSpacenavd::Start(const std::string& socket_path, std::string* error) {
  if (thread_.joinable()) return true;
  sockaddr_un addr{};
  if (socket_path.empty() || socket_path.size() >= sizeof(addr.sun_path)) {
    *error = "socket path '" + socket_path + "' is empty or too long";
    return false;
  }
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) {
    *error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  unlink(socket_path.c_str());
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket_path.c_str(), sizeof(addr.sun_path) - 1);
  if (bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0 ||
      listen(listen_fd_, 8) != 0 || pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) {
    *error = socket_path + ": " + std::strerror(errno);
    close(listen_fd_);
    listen_fd_ = -1;
    return false;
  }
  path_ = socket_path;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
  return true;
}

void FakeSpacenavd::Stop() {
  if (!thread_.joinable()) return;
  stop_ = true;
  const char c = 0;
  (void)!write(wake_[1], &c, 1);
  thread_.join();
  // The listening socket goes first: a client that sees its connection close and reconnects at
  // once must find no daemon (a listening socket would queue the connection unanswered).
  close(listen_fd_);
  unlink(path_.c_str());
  std::lock_guard<std::mutex> lock(mutex_);
  for (Client& c : clients_) close(c.fd);
  clients_.clear();
  close(wake_[0]);
  close(wake_[1]);
  listen_fd_ = wake_[0] = wake_[1] = -1;
}

int FakeSpacenavd::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(clients_.size());
}

std::vector<std::string> FakeSpacenavd::client_names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return names_;
}

void FakeSpacenavd::Motion(const std::array<int, 3>& translation,
                           const std::array<int, 3>& rotation, int period_ms) {
  const int32_t packet[8] = {kEventMotion, translation[0], translation[1], translation[2],
                             rotation[0],  rotation[1],    rotation[2],    period_ms};
  Broadcast(packet);
}

void FakeSpacenavd::Button(int button, bool pressed) {
  const int32_t packet[8] = {pressed ? kEventPress : kEventRelease, button, 0, 0, 0, 0, 0, 0};
  Broadcast(packet);
}

void FakeSpacenavd::Broadcast(const int32_t (&packet)[8]) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Client& c : clients_) {
    if (c.proto >= 0) WriteAll(c.fd, packet, sizeof(packet));
  }
}

void FakeSpacenavd::Run() {
  std::vector<pollfd> fds;
  while (!stop_) {
    fds.clear();
    fds.push_back({wake_[0], POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const Client& c : clients_) fds.push_back({c.fd, POLLIN, 0});
    }
    if (poll(fds.data(), fds.size(), 200) <= 0) continue;
    if (fds[1].revents & POLLIN) {
      const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
      if (fd >= 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        clients_.push_back({fd, -1, {}});
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 2; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      auto it = std::find_if(clients_.begin(), clients_.end(),
                             [&](const Client& c) { return c.fd == fds[i].fd; });
      if (it == clients_.end()) continue;
      uint8_t buf[512];
      const ssize_t n = recv(it->fd, buf, sizeof(buf), MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        close(it->fd);
        clients_.erase(it);
        continue;
      }
      if (n < 0) continue;
      it->in.insert(it->in.end(), buf, buf + n);
      Serve(&*it);
    }
  }
}

void FakeSpacenavd::Serve(Client* c) {
  for (;;) {
    if (c->proto <= 0) {
      // Before and in protocol 0 a client sends 4-byte words: the protocol-change request, or a
      // float sensitivity (ignored).
      if (c->in.size() < 4) return;
      int32_t word;
      std::memcpy(&word, c->in.data(), 4);
      c->in.erase(c->in.begin(), c->in.begin() + 4);
      if ((word & 0xffffff00) == (kReqTag | kReqChangeProto)) {
        const int asked = word & 0xff;
        ++handshakes_;
        if (options_.protocol == 0) {
          c->proto = 0;  // an old daemon: no answer, the client times out and stays at v0
          continue;
        }
        c->proto = std::min(asked, options_.protocol);
        const int32_t reply = kReqTag | kReqChangeProto | c->proto;
        WriteAll(c->fd, &reply, sizeof(reply));
      } else if (c->proto < 0) {
        c->proto = 0;
      }
      continue;
    }
    if (c->in.size() < kPacket) return;
    int32_t req[8];
    std::memcpy(req, c->in.data(), kPacket);
    c->in.erase(c->in.begin(), c->in.begin() + kPacket);
    Answer(c, req);
  }
}

void FakeSpacenavd::Answer(Client* c, const int32_t* req) {
  int32_t rr[8];
  std::memcpy(rr, req, kPacket);
  auto reply = [&](int32_t status) {
    rr[7] = status;
    WriteAll(c->fd, rr, sizeof(rr));
  };
  switch (req[0] & 0xffff) {
    case kReqSetName: {
      // Chunks of 24 bytes; data[6] the bytes left (with kContinued after the first packet).
      const int32_t left = req[7] & 0xffff;
      const bool first = (req[7] & kContinued) == 0;
      if (first) names_.emplace_back();
      if (names_.empty()) names_.emplace_back();
      const char* bytes = reinterpret_cast<const char*>(req + 1);
      names_.back().append(bytes, static_cast<size_t>(std::min<int32_t>(left, kChunk)));
      return;  // no reply: the client does not wait for one
    }
    case kReqSetSens:
    case kReqSetEvmask:
      reply(0);
      return;
    case kReqGetSens: {
      const float one = 1.0f;
      std::memcpy(&rr[1], &one, sizeof(one));
      reply(0);
      return;
    }
    case kReqGetEvmask:
      rr[1] = 7;  // motion, buttons, device
      reply(0);
      return;
    case kReqDevName:
      SendString(c, req[0], options_.device_name);
      return;
    case kReqDevPath:
      SendString(c, req[0], "/dev/input/fake-spacemouse");
      return;
    case kReqDevAxes:
      rr[1] = options_.axes;
      reply(0);
      return;
    case kReqDevButtons:
      rr[1] = options_.buttons;
      reply(0);
      return;
    case kReqDevUsbId:
      rr[1] = 0x256f;  // 3Dconnexion
      rr[2] = 0xc635;  // SpaceMouse Compact
      reply(0);
      return;
    case kReqDevType:
      rr[1] = 0x216;  // SpaceMouse Compact in spacenavd's device list
      reply(0);
      return;
    default:
      reply(-1);
  }
}

void FakeSpacenavd::SendString(Client* c, int32_t type, const std::string& s) {
  int32_t left = static_cast<int32_t>(s.size());
  size_t at = 0;
  bool first = true;
  do {
    int32_t rr[8] = {type, 0, 0, 0, 0, 0, 0, 0};
    const size_t n = std::min<size_t>(static_cast<size_t>(std::max(left, 0)), kChunk);
    std::memcpy(&rr[1], s.data() + at, n);
    rr[7] = first ? left : (left | kContinued);
    WriteAll(c->fd, rr, sizeof(rr));
    at += kChunk;
    left -= kChunk;
    first = false;
  } while (left > 0);
}

bool ParseSpacenavdScript(const std::string& text, std::vector<ScriptEvent>* events,
                          std::string* error) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  double last_t = 0;
  events->clear();
  while (std::getline(in, line)) {
    ++n;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    ScriptEvent e;
    std::string kind;
    if (!(ls >> e.t)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      *error = "line " + std::to_string(n) + ": expected a time in seconds first";
      return false;
    }
    if (!(e.t >= last_t) || !(ls >> kind)) {
      *error = "line " + std::to_string(n) + ": times must not go back, and an event must follow";
      return false;
    }
    last_t = e.t;
    if (kind == "motion") {
      e.kind = ScriptEvent::kMotion;
      for (int& v : e.motion) {
        if (!(ls >> v)) {
          *error = "line " + std::to_string(n) + ": motion needs X Y Z RX RY RZ (integers)";
          return false;
        }
      }
    } else if (kind == "button") {
      e.kind = ScriptEvent::kButton;
      std::string state;
      if (!(ls >> e.button >> state) || (state != "press" && state != "release") || e.button < 0) {
        *error = "line " + std::to_string(n) + ": button needs B press|release";
        return false;
      }
      e.pressed = state == "press";
    } else if (kind == "stop") {
      e.kind = ScriptEvent::kStop;
    } else if (kind == "start") {
      e.kind = ScriptEvent::kStart;
    } else if (kind == "end") {
      e.kind = ScriptEvent::kEnd;
    } else {
      *error = "line " + std::to_string(n) + ": unknown event '" + kind +
               "' (motion, button, stop, start, end)";
      return false;
    }
    std::string extra;
    if (ls >> extra) {
      *error = "line " + std::to_string(n) + ": unexpected '" + extra + "'";
      return false;
    }
    events->push_back(e);
  }
  return true;
}

}  // namespace tendril::emulator
