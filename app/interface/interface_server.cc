#include "app/interface/interface_server.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "app/interface/curve_keys.h"
#include "app/interface/state_json.h"
#include "core/base/config_error.h"
#include "core/world/scenario.h"
#include "devices/realtime.h"

namespace tendril::app {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double WallSeconds() {
  static const Clock::time_point start = Clock::now();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Endpoint(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  return "tcp://" + (v6 ? "[" + host + "]" : host) + ":" + (port == 0 ? "*" : std::to_string(port));
}

int BoundPort(zmq::socket_t& s) {
  const std::string ep = s.get(zmq::sockopt::last_endpoint);
  return std::atoi(ep.substr(ep.rfind(':') + 1).c_str());
}

std::string Reply(bool ok, uint64_t seq, const std::string& id, const std::string& error,
                  const json& extra = json()) {
  json j = {{"ok", ok}, {"seq", seq}};
  if (!ok) j["error"] = error;
  if (!id.empty()) j["id"] = json::parse(id, nullptr, false);
  if (extra.is_object()) j.update(extra);
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

// The obstacle a request names, in `set`; -1 with *error when there is none.
int Resolve(const ObstacleRef& ref, const std::vector<WorldObstacle>& set, std::string* error) {
  const int n = static_cast<int>(set.size());
  if (ref.id >= 0) {
    for (int i = 0; i < n; ++i) {
      if (set[i].id == ref.id) return i;
    }
    *error = "no obstacle with 'obstacle_id' " + std::to_string(ref.id);
    return -1;
  }
  std::string names;
  for (int i = 0; i < n; ++i) {
    const std::string name = ObstacleDisplayName(set[i], i);
    if (name == ref.name) return i;
    // A named obstacle answers to its kind and id as well.
    if (set[i].id >= 0 && ref.name == std::string(ObstacleKindName(set[i].kind())) + "-" +
                                          std::to_string(set[i].id)) {
      return i;
    }
    names += (names.empty() ? "" : ", ") + name;
  }
  *error = "no obstacle named '" + ref.name + "' (names: " + (names.empty() ? "none" : names) + ")";
  return -1;
}

// False with *error when an obstacle of `set` has the name of `added` (names are unique).
bool NameFree(const WorldObstacle& added, const std::vector<WorldObstacle>& set,
              std::string* error) {
  if (added.name.empty()) return true;
  for (const WorldObstacle& o : set) {
    if (o.name == added.name) {
      *error = "'obstacle.name': an obstacle named '" + added.name + "' exists";
      return false;
    }
  }
  return true;
}

// Whether a thread of this process may run at SCHED_FIFO `priority` (tried on a thread of its
// own, which ends at once).
bool RealtimePermitted(int priority) {
  bool ok = false;
  std::thread([&] { ok = devices::RaiseThreadPriority(priority); }).join();
  return ok;
}

// The server's context: its I/O thread (which moves every message between the sockets and the
// kernel) at the interface thread's priority where permitted, so that neither waits behind
// normal threads. libzmq aborts when it cannot apply a scheduling option, so it is only set
// after a thread of ours was granted the same.
zmq::context_t MakeContext() {
  zmq::context_t ctx(1);
  if (RealtimePermitted(devices::kInterfaceThreadPriority)) {
    ctx.set(zmq::ctxopt::thread_sched_policy, SCHED_FIFO);
    ctx.set(zmq::ctxopt::thread_priority, devices::kInterfaceThreadPriority);
  }
  return ctx;
}

}  // namespace

struct InterfaceServer::Sockets {
  zmq::context_t context = MakeContext();
  zmq::socket_t pub{context, zmq::socket_type::pub};
  zmq::socket_t router{context, zmq::socket_type::router};
  zmq::socket_t zap{context, zmq::socket_type::rep};
  bool curve = false;
  std::vector<std::string> allowed;  // client public keys, Z85
};

bool ParseListenAddress(const std::string& text, std::string* host, int* port, std::string* error) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    *error = "'" + text + "': expected HOST:PORT (e.g. 127.0.0.1:5560)";
    return false;
  }
  std::string h = text.substr(0, colon);
  if (h.size() > 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  const std::string p = text.substr(colon + 1);
  char* end = nullptr;
  const long v = std::strtol(p.c_str(), &end, 10);
  if (end != p.c_str() + p.size() || v < 0 || v > 65534) {
    *error = "'" + text + "': the port must be 0..65534 (commands use PORT + 1; 0: any free)";
    return false;
  }
  *host = h;
  *port = static_cast<int>(v);
  return true;
}

bool IsLoopbackHost(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

InterfaceServer::InterfaceServer(PlannerWorker* worker, InterfaceOptions options)
    : worker_(worker), options_(std::move(options)) {}

InterfaceServer::~InterfaceServer() { Stop(); }

bool InterfaceServer::Start(std::string* error) {
  if (thread_.joinable()) return true;
  if (!(options_.state_rate_hz >= 1 && options_.state_rate_hz <= 1000)) {
    *error = "state rate must be in 1..1000 Hz";
    return false;
  }
  const bool remote = !IsLoopbackHost(options_.host);
  if (remote && !options_.allow_remote) {
    *error = "'" + options_.host +
             "' is not loopback: a remote bind needs --allow-remote and "
             "CurveZMQ keys (docs/INTERFACE.md, Security)";
    return false;
  }
  auto s = std::make_unique<Sockets>();
  if (options_.allow_remote) {
    if (options_.server_key_file.empty() || options_.client_keys_file.empty()) {
      *error =
          "--allow-remote needs --server-key FILE and --client-keys FILE (CurveZMQ; "
          "docs/INTERFACE.md, Security); refusing to start without them";
      return false;
    }
    CurveKeyPair server;
    if (!LoadServerKey(options_.server_key_file, &server, error) ||
        !LoadClientKeys(options_.client_keys_file, &s->allowed, error)) {
      return false;
    }
    s->curve = true;
    // The ZAP handler (the allowlist) answers in this thread's poll loop.
    s->zap.bind("inproc://zeromq.zap.01");
    for (zmq::socket_t* sock : {&s->pub, &s->router}) {
      sock->set(zmq::sockopt::curve_server, 1);
      sock->set(zmq::sockopt::curve_secretkey, server.secret_key);
      sock->set(zmq::sockopt::zap_domain, "tendril");
    }
  }
  for (zmq::socket_t* sock : {&s->pub, &s->router}) sock->set(zmq::sockopt::linger, 0);
  s->pub.set(zmq::sockopt::sndhwm, 1000);  // a slow subscriber loses states, never blocks us
  s->router.set(zmq::sockopt::maxmsgsize, int64_t{1} << 20);
  s->router.set(zmq::sockopt::sndhwm, 1000);
  // PUB on port, ROUTER on port + 1; with port 0, kernel-picked pairs until one fits.
  for (int attempt = 0;; ++attempt) {
    try {
      s->pub.bind(Endpoint(options_.host, options_.port));
      state_port_ = BoundPort(s->pub);
      try {
        s->router.bind(Endpoint(options_.host, state_port_ + 1));
        command_port_ = state_port_ + 1;
        break;
      } catch (const zmq::error_t&) {
        s->pub.unbind(s->pub.get(zmq::sockopt::last_endpoint));
        if (options_.port != 0 || attempt >= 50) throw;
      }
    } catch (const zmq::error_t& e) {
      *error = "cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
               " (states) and PORT + 1 (commands): " + e.what();
      return false;
    }
  }
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.address = Endpoint(options_.host, state_port_) +
                      " (state), :" + std::to_string(command_port_) + " (commands)";
    status_.curve = s->curve;
  }
  sockets_ = std::move(s);
  tokens_ = options_.max_commands_per_s * 0.1;
  tokens_at_ = WallSeconds();
  stop_.store(false);
  thread_ = std::thread([this] { Run(); });
  return true;
}

void InterfaceServer::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  sockets_.reset();
}

InterfaceStatus InterfaceServer::Status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  InterfaceStatus s = status_;
  s.last_command_age_s = last_command_wall_ < 0 ? -1 : WallSeconds() - last_command_wall_;
  return s;
}

void InterfaceServer::Run() {
  // Best effort: 1 us timer slack and SCHED_FIFO below the planner (devices/realtime.h); where
  // refused, a normal thread.
  devices::TightenTimerSlack();
  devices::RaiseThreadPriority(devices::kInterfaceThreadPriority);
  Sockets& s = *sockets_;
  const double period = 1.0 / options_.state_rate_hz;
  double next_pub = WallSeconds();
  std::vector<zmq::pollitem_t> items = {{s.router.handle(), 0, ZMQ_POLLIN, 0}};
  if (s.curve) items.push_back({s.zap.handle(), 0, ZMQ_POLLIN, 0});
  while (!stop_.load()) {
    const double remaining = next_pub - WallSeconds();
    // Poll in whole milliseconds; the last one is slept precisely below.
    const long wait_ms = remaining > 0.001 ? static_cast<long>((remaining - 0.001) * 1000) : 0;
    zmq::poll(items, std::chrono::milliseconds(std::min(wait_ms, 20L)));
    // Every request waiting now, then the ZAP requests.
    for (int k = 0; k < 256; ++k) {
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(s.router, std::back_inserter(frames), zmq::recv_flags::dontwait)) {
        break;
      }
      // A REQ client's envelope: [routing id][empty][request].
      if (frames.size() != 3 || frames[1].size() != 0) continue;
      std::string reply;
      HandleRequest(frames[0].to_string(), frames[2].to_string(), &reply);
      std::array<zmq::const_buffer, 3> out = {zmq::buffer(frames[0].data(), frames[0].size()),
                                              zmq::const_buffer(), zmq::buffer(reply)};
      zmq::send_multipart(s.router, out, zmq::send_flags::dontwait);
    }
    if (s.curve) {
      std::vector<zmq::message_t> zap;
      while (zmq::recv_multipart(s.zap, std::back_inserter(zap), zmq::recv_flags::dontwait)) {
        // ZAP (RFC 27): version, request id, domain, address, identity, mechanism, key.
        bool ok = zap.size() >= 7 && zap[5].to_string() == "CURVE" && zap[6].size() == 32;
        if (ok) {
          char z85[41] = {};
          zmq_z85_encode(z85, static_cast<const uint8_t*>(zap[6].data()), 32);
          ok = std::find(s.allowed.begin(), s.allowed.end(), std::string(z85)) != s.allowed.end();
          if (!ok) PublishEvent("interface", "client-refused", z85, zap[3].to_string());
        }
        const std::string request_id = zap.size() > 1 ? zap[1].to_string() : "";
        std::array<zmq::const_buffer, 6> out = {
            zmq::str_buffer("1.0"),
            zmq::buffer(request_id),
            ok ? zmq::str_buffer("200") : zmq::str_buffer("400"),
            ok ? zmq::str_buffer("OK") : zmq::str_buffer("key not in the allowlist"),
            zmq::const_buffer(),
            zmq::const_buffer()};
        zmq::send_multipart(s.zap, out);
        zap.clear();
      }
    }
    Watchdog();
    double now = WallSeconds();
    if (now < next_pub && next_pub - now <= 0.0012) {
      std::this_thread::sleep_for(std::chrono::duration<double>(next_pub - now));
      now = WallSeconds();
    }
    if (now >= next_pub) {
      PublishState();
      next_pub += period;
      if (next_pub < now) next_pub = now + period;  // missed publications are not caught up
    }
  }
}

void InterfaceServer::HandleRequest(const std::string& client, const std::string& text,
                                    std::string* reply) {
  const double now = WallSeconds();
  if (std::find(clients_.begin(), clients_.end(), client) == clients_.end()) {
    clients_.push_back(client);
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.clients_seen = static_cast<int>(clients_.size());
  }
  recent_.push_back(now);
  while (!recent_.empty() && recent_.front() < now - 1) recent_.pop_front();
  // Token bucket: max_commands_per_s sustained, a tenth of a second's worth in a burst.
  const double burst = std::max(1.0, options_.max_commands_per_s * 0.1);
  tokens_ = std::min(burst, tokens_ + (now - tokens_at_) * options_.max_commands_per_s);
  tokens_at_ = now;
  ParsedCommand c;
  std::string error;
  uint64_t seq = 0;
  std::string extra;
  if (tokens_ < 1) {
    error = "busy";
  } else {
    tokens_ -= 1;
    if (ParseCommand(text, &c, &error)) extra = Execute(c, &seq);
    if (!extra.empty() && extra[0] != '{') error.swap(extra);  // Execute's error text
  }
  const bool ok = error.empty();
  *reply = ok ? Reply(true, seq, c.id, "", extra.empty() ? json() : json::parse(extra))
              : Reply(false, 0, c.id, error);
  if (!ok) {
    NoteError(error);
    if (error != "busy") PublishEvent("interface", "command-error", error, options_.source);
  }
  std::lock_guard<std::mutex> lock(status_mutex_);
  (ok ? status_.commands : status_.errors) += 1;
  status_.commands_per_s = static_cast<double>(recent_.size());
  last_command_wall_ = now;
}

void InterfaceServer::NoteError(const std::string& error) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.last_errors.push_back(error.substr(0, 200));
  if (status_.last_errors.size() > 8) status_.last_errors.erase(status_.last_errors.begin());
}

// Hands a checked command to the worker. Returns "" or a JSON object to merge into the reply,
// or an error's text (not starting with '{').
std::string InterfaceServer::Execute(const ParsedCommand& c, uint64_t* seq) {
  const std::shared_ptr<const Snapshot> snap = worker_->Latest();
  std::string error;
  switch (c.kind) {
    case CommandKind::kSetTarget: {
      TargetMotion m;
      m.mode = TargetMode::kStatic;
      m.position = c.position;
      twist_deadline_ = -1;
      *seq = Submit([&](WorkerCommand* w) { w->target = m; });
      return "";
    }
    case CommandKind::kTwist: {
      // A velocity from where the target is now (a NaN start, planner_worker.cc); a step of a
      // gesture, so the recording marks its start and its stop, not each twist.
      TargetMotion m;
      m.mode = TargetMode::kVelocity;
      m.position = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
      m.velocity = c.linear;
      // The worker stops it after ttl of run time by itself, should this thread's watchdog be
      // late (a loaded machine); the watchdog then fixes the target where it stopped.
      m.duration = c.ttl;
      twist_deadline_ = WallSeconds() + c.ttl;
      *seq = Submit([&](WorkerCommand* w) {
        w->target = m;
        w->drag = true;
      });
      std::lock_guard<std::mutex> lock(status_mutex_);
      status_.twist_active = true;
      return "";
    }
    case CommandKind::kMoveObstacle:
    case CommandKind::kAddObstacle:
    case CommandKind::kRemoveObstacle: {
      // The whole set as the worker's command carries it: a pending edit's, else the latest
      // snapshot's (the GUI's way; docs/INTERFACE.md, Obstacles).
      if (c.kind != CommandKind::kAddObstacle && Resolve(c.obstacle, snap->obstacles, &error) < 0) {
        return error;
      }
      if (c.kind == CommandKind::kAddObstacle && !NameFree(c.added, snap->obstacles, &error)) {
        return error;
      }
      *seq = Submit([&](WorkerCommand* w) {
        if (!w->obstacles) w->obstacles = snap->obstacles;
        std::vector<WorldObstacle>& set = *w->obstacles;
        if (c.kind == CommandKind::kAddObstacle) {
          if (!NameFree(c.added, set, &error)) return;
          set.push_back(c.added);
          w->drag = false;
          return;
        }
        const int i = Resolve(c.obstacle, set, &error);
        if (i < 0) return;
        if (c.kind == CommandKind::kRemoveObstacle) {
          set.erase(set.begin() + i);
          w->drag = false;
          return;
        }
        if (c.has_center) set[i].center = c.center;
        if (c.has_velocity) set[i].velocity = c.velocity;
        // A pose without a velocity holds it there (a tracker's sample); with one, it moves on.
        set[i].dragged = !c.has_velocity;
        w->drag = !c.has_velocity;
      });
      return error;
    }
    case CommandKind::kHold:
      *seq = Submit([](WorkerCommand* w) { w->hold = true; });
      return "";
    case CommandKind::kRearm:
      *seq = Submit([](WorkerCommand* w) { w->rearm = true; });
      return "";
    case CommandKind::kPause:
    case CommandKind::kResume: {
      const bool paused = c.kind == CommandKind::kPause;
      *seq = Submit([&](WorkerCommand* w) { w->paused = paused; });
      return "";
    }
    case CommandKind::kStep:
      *seq = Submit([&](WorkerCommand* w) { w->steps += c.steps; });
      return "";
    case CommandKind::kSetParams:
      *seq = Submit([&](WorkerCommand* w) {
        if (!w->params) w->params = snap->params;
        ApplyParamEdits(c.params, &*w->params);
      });
      return "";
    case CommandKind::kLoadScenario: {
      std::shared_ptr<const Scenario> sc;
      try {
        sc = std::make_shared<const Scenario>(LoadScenario(c.scenario));
      } catch (const std::exception& e) {
        return std::string("load_scenario: ") + e.what();
      }
      twist_deadline_ = -1;
      *seq = Submit([&](WorkerCommand* w) { w->load = sc; });
      return "";
    }
    case CommandKind::kGetWorld:
      return "{\"world\":" + WorldJson(*snap) + "}";
    case CommandKind::kGetState:
      return "{\"state\":" + StateJson(*snap, state_seq_) + "}";
    case CommandKind::kPing:
      return "";
  }
  return "";
}

uint64_t InterfaceServer::Submit(const std::function<void(WorkerCommand*)>& edit) {
  return worker_->Submit([&](WorkerCommand* w) {
    edit(w);
    w->source = options_.source;
  });
}

void InterfaceServer::Watchdog() {
  if (twist_deadline_ < 0 || WallSeconds() < twist_deadline_) return;
  // The twists stopped coming: the target stops where it is (not a HOLD).
  twist_deadline_ = -1;
  TargetMotion m;
  m.mode = TargetMode::kStatic;
  m.position = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Submit([&](WorkerCommand* w) { w->target = m; });
  PublishEvent("interface", "watchdog", "no twist within its ttl: the target stops",
               options_.source);
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.twist_active = false;
  status_.watchdog_stops += 1;
}

void InterfaceServer::PublishState() {
  const std::shared_ptr<const Snapshot> snap = worker_->Latest();
  const std::string text = StateJson(*snap, ++state_seq_);
  std::array<zmq::const_buffer, 2> out = {zmq::str_buffer("state"), zmq::buffer(text)};
  zmq::send_multipart(sockets_->pub, out, zmq::send_flags::dontwait);
  PublishWorkerEvents(*snap);
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.publications = static_cast<long long>(state_seq_);
}

void InterfaceServer::PublishWorkerEvents(const Snapshot& s) {
  if (s.events_seq == last_event_seq_seen_) return;
  last_event_seq_seen_ = s.events_seq;
  // The events after the last one published (the snapshot keeps the most recent few).
  size_t first = 0;
  for (size_t i = s.events.size(); i-- > 0;) {
    if (s.events[i].time_s == last_event_time_ && s.events[i].name() == last_event_name_) {
      first = i + 1;
      break;
    }
  }
  for (size_t i = first; i < s.events.size(); ++i) {
    const LoggedEvent& e = s.events[i];
    PublishEvent("worker", e.name(), e.detail, "worker");
    last_event_time_ = e.time_s;
    last_event_name_ = e.name();
  }
}

void InterfaceServer::PublishEvent(const std::string& kind, const std::string& name,
                                   const std::string& detail, const std::string& source) {
  const double t = worker_->Latest()->time_s;
  const std::string text = EventJson(++event_seq_, t, kind, name, detail, source);
  std::array<zmq::const_buffer, 2> out = {zmq::str_buffer("event"), zmq::buffer(text)};
  zmq::send_multipart(sockets_->pub, out, zmq::send_flags::dontwait);
}

}  // namespace tendril::app
