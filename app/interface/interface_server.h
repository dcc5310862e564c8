// The network interface's thread (docs/INTERFACE.md): a ZeroMQ PUB socket on PORT publishing
// the planner worker's snapshots as `state` (at a fixed rate) and its events as `event`, and a
// ROUTER socket on PORT + 1 answering REQ clients' commands. Commands are validated
// (command_parser.h), rate limited, and handed to the worker through Submit() exactly as the
// GUI does; the planner's cycle never waits for the network. The twist watchdog stops the
// target when velocity commands stop coming.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/interface/command_parser.h"
#include "app/worker/planner_worker.h"

namespace tendril::app {

struct InterfaceOptions {
  std::string host = "127.0.0.1";
  int port = 5560;                   // states on port, commands on port + 1; 0: the kernel picks
  double state_rate_hz = 250;        // 1..1000
  double max_commands_per_s = 2000;  // beyond it (over a 0.1 s burst): "busy"
  // Remote binds (docs/INTERFACE.md, Security): a host other than loopback needs allow_remote
  // and CurveZMQ keys: the server's key file and the allowlist of client public keys.
  bool allow_remote = false;
  std::string server_key_file;
  std::string client_keys_file;
  std::string source = "network";  // how its commands are named in events
};

// What the GUI's Interface panel shows (copied under a mutex).
struct InterfaceStatus {
  std::string address;  // "tcp://127.0.0.1:5560 (state), :5561 (commands)"
  bool curve = false;
  int clients_seen = 0;                  // distinct command connections since start
  long long commands = 0;                // requests answered ok
  long long errors = 0;                  // requests answered with an error (busy included)
  long long publications = 0;            // states sent
  double commands_per_s = 0;             // over the last second
  double last_command_age_s = -1;        // wall seconds since the last request (-1: none yet)
  bool twist_active = false;             // a twist is in effect and its ttl has not run out
  long long watchdog_stops = 0;          // twists stopped by the watchdog
  std::vector<std::string> last_errors;  // newest last, at most 8
};

// "HOST:PORT" into parts; false with *error naming what is wrong. PORT 0: the kernel picks.
bool ParseListenAddress(const std::string& text, std::string* host, int* port, std::string* error);
// Loopback: 127.0.0.0/8, ::1 or "localhost".
bool IsLoopbackHost(const std::string& host);

class InterfaceServer {
 public:
  InterfaceServer(PlannerWorker* worker, InterfaceOptions options);
  ~InterfaceServer();  // stops the thread
  InterfaceServer(const InterfaceServer&) = delete;
  InterfaceServer& operator=(const InterfaceServer&) = delete;

  // Checks the options, loads keys, binds both sockets and starts the thread; false with
  // *error (nothing bound) when the address, the keys or a bind fails.
  bool Start(std::string* error);
  void Stop();  // safe to call twice

  int state_port() const { return state_port_; }
  int command_port() const { return command_port_; }
  InterfaceStatus Status() const;

 private:
  struct Sockets;
  void Run();
  void HandleRequest(const std::string& client, const std::string& text, std::string* reply);
  std::string Execute(const ParsedCommand& c, uint64_t* seq);
  void PublishState();
  void PublishWorkerEvents(const Snapshot& s);
  void PublishEvent(const std::string& kind, const std::string& name, const std::string& detail,
                    const std::string& source);
  void Watchdog();
  // worker_->Submit with the command's source set (recorded with its events).
  uint64_t Submit(const std::function<void(WorkerCommand*)>& edit);
  void NoteError(const std::string& error);

  PlannerWorker* worker_;
  InterfaceOptions options_;
  std::unique_ptr<Sockets> sockets_;
  int state_port_ = 0, command_port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;

  // Interface thread only.
  uint64_t state_seq_ = 0, event_seq_ = 0;
  uint64_t last_event_seq_seen_ = 0;  // the snapshot's events_seq last published
  double last_event_time_ = -1;       // newest worker event published (time, name)
  std::string last_event_name_;
  double tokens_ = 0;                 // rate limiter
  double tokens_at_ = 0;              // wall [s]
  double twist_deadline_ = -1;        // wall [s]; < 0: no twist in effect
  std::deque<double> recent_;         // wall times of the last second's requests
  std::vector<std::string> clients_;  // routing ids seen

  mutable std::mutex status_mutex_;
  InterfaceStatus status_;
  double last_command_wall_ = -1;
};

}  // namespace tendril::app
