// `tendril serve` over real sockets (docs/INTERFACE.md): a ZeroMQ client on 127.0.0.1 against
// the binary, on a port pair the kernel picks (--listen 127.0.0.1:0), so parallel runs never
// collide. Every wait is bounded; the server quits by itself after --quit-after.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "tests/e2e/tendril_process.h"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string TempDir() { return tendril::cli_testing::MakeTempDir("serve"); }

// A running `tendril serve` with its announced ports.
class Served {
 public:
  explicit Served(const std::string& args) {
    int out[2];
    EXPECT_EQ(pipe(out), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      close(out[0]);
      const std::string cmd =
          std::string(TENDRIL_BINARY) + " serve --listen 127.0.0.1:0 --quit-after 60 " + args;
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), nullptr);
      _exit(127);
    }
    close(out[1]);
    out_ = out[0];
    const std::string line = ReadLine(10);
    std::smatch m;
    if (std::regex_search(
            line, m,
            std::regex(R"(state tcp://127\.0\.0\.1:(\d+) commands tcp://127\.0\.0\.1:(\d+))"))) {
      port_ = std::stoi(m[1]);
      EXPECT_EQ(std::stoi(m[2]), port_ + 1);
    }
  }
  ~Served() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(out_);
  }
  int port() const { return port_; }
  // SIGINT, then the exit code (-1 when it did not exit within 10 s) and the rest of stdout.
  int Interrupt(std::string* rest) {
    kill(pid_, SIGINT);
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    int status = 0;
    while (Clock::now() < deadline) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        *rest = ReadLine(1);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  std::string ReadLine(double timeout_s) {
    std::string line;
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    fcntl(out_, F_SETFL, O_NONBLOCK);
    while (Clock::now() < deadline) {
      char c;
      const ssize_t n = read(out_, &c, 1);
      if (n == 1) {
        if (c == '\n') return line;
        line += c;
      } else if (n == 0) {
        return line;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    return line;
  }
  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = 0;
  bool reaped_ = false;
};

class Client {
 public:
  explicit Client(int port) : sub_(ctx_, zmq::socket_type::sub), req_(ctx_, zmq::socket_type::req) {
    sub_.set(zmq::sockopt::subscribe, "state");
    sub_.set(zmq::sockopt::linger, 0);
    req_.set(zmq::sockopt::linger, 0);
    sub_.connect("tcp://127.0.0.1:" + std::to_string(port));
    req_.connect("tcp://127.0.0.1:" + std::to_string(port + 1));
  }
  // The reply to `text`; {"timeout": true} after 3 s.
  json Request(const std::string& text) {
    req_.send(zmq::buffer(text));
    zmq::pollitem_t item{req_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(3000)) == 0) return {{"timeout", true}};
    zmq::message_t m;
    (void)req_.recv(m);
    return json::parse(m.to_string());
  }
  json State(int timeout_ms = 2000) {
    zmq::pollitem_t item{sub_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) == 0) return nullptr;
    std::vector<zmq::message_t> frames;
    (void)zmq::recv_multipart(sub_, std::back_inserter(frames));
    return frames.size() == 2 ? json::parse(frames[1].to_string()) : json(nullptr);
  }
  // The newest state: what queued is skipped; waits for one when none did.
  json Latest() {
    json newest = nullptr;
    for (json s = State(0); s.is_object(); s = State(0)) newest = s;
    return newest.is_object() ? newest : State();
  }
  // The first state that reflects command number `seq`.
  json Applied(uint64_t seq) {
    const auto deadline = Clock::now() + std::chrono::seconds(3);
    while (Clock::now() < deadline) {
      json s = State();
      if (s.is_object() && s["applied_command"].get<uint64_t>() >= seq) return s;
    }
    return nullptr;
  }

 private:
  zmq::context_t ctx_;
  zmq::socket_t sub_, req_;
};

double Dist(const json& a, const std::vector<double>& b) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(a[i].get<double>() - b[i], 2);
  return std::sqrt(d2);
}

TEST(Serve, SetTargetAndTwistMoveTheTargetAndTheWatchdogStopsIt) {
  Served served("--scenario a1-moving-obstacles");
  ASSERT_GT(served.port(), 0);
  Client c(served.port());
  ASSERT_TRUE(c.State(5000).is_object());
  json r = c.Request(R"({"cmd": "set_target", "position": [0.03, 0.0119, 0.3587], "id": 7})");
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  EXPECT_EQ(r["id"], 7);
  json s = c.Applied(r["seq"].get<uint64_t>());
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(Dist(s["target"], {0.03, 0.0119, 0.3587}), 1e-12);
  // The worker runs (a loaded machine may start it late).
  for (int i = 0; i < 100 && c.Latest()["t"].get<double>() < 0.2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double z0 = c.Latest()["target"][2].get<double>();
  // Twists at 100 Hz for 0.3 s along +z at 1 cm/s, then silence.
  uint64_t last = 0;
  for (int i = 0; i < 30; ++i) {
    r = c.Request(R"({"cmd": "twist", "linear": [0, 0, 0.01], "ttl": 0.1})");
    ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
    last = r["seq"].get<uint64_t>();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto silence = Clock::now();
  s = c.Applied(last);
  ASSERT_TRUE(s.is_object());
  const double z_moving = s["target"][2].get<double>();
  EXPECT_EQ(s["target_mode"], "gamepad");
  EXPECT_GT(z_moving, z0 + 1e-4);  // moved (about 3 mm when the simulation keeps real time)
  // The watchdog: 150 ms after the last twist, the target no longer moves.
  std::this_thread::sleep_until(silence + std::chrono::milliseconds(150));
  const json a = c.Latest();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const json b = c.Latest();
  ASSERT_TRUE(a.is_object() && b.is_object());
  EXPECT_EQ(a["target_mode"], "static");
  EXPECT_EQ(a["target"], b["target"]);
  EXPECT_LT(a["target"][2].get<double>() - z_moving, 0.01 * 0.15 + 1e-4);
  EXPECT_FALSE(b["holding"].get<bool>());  // stopped, not held
}

TEST(Serve, BadMessagesAreAnsweredWithErrorsWhileTheRunGoesOn) {
  Served served("--scenario a1-moving-obstacles");
  ASSERT_GT(served.port(), 0);
  Client c(served.port());
  ASSERT_TRUE(c.State(5000).is_object());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const json before = c.Latest();
  ASSERT_TRUE(before.is_object());
  const std::pair<std::string, std::string> cases[] = {
      {"{\"cmd\": ", "malformed JSON"},
      {std::string(70 * 1024, ' '), "over the limit of 65536"},
      {R"({"cmd": "twist", "linear": [0, 0, 1e400]})", "not a finite number"},
      {R"({"cmd": "twist", "linear": [0, 0, 0.1], "ttl": 0.1, "extra": 1})", "unknown key 'extra'"},
      {R"({"cmd": "twist", "linear": [0, 0, 5]})", "must be within +-1 m/s"},
      {R"({"cmd": "set_params", "params": {"rho0": 0}})", "rho0"},
      {R"({"cmd": "step", "n": 0})", "must be in 1..10000"},
  };
  for (const auto& [text, expected] : cases) {
    const json r = c.Request(text);
    ASSERT_FALSE(r.contains("timeout")) << text.substr(0, 60);
    EXPECT_FALSE(r["ok"].get<bool>()) << text.substr(0, 60);
    EXPECT_NE(r["error"].get<std::string>().find(expected), std::string::npos)
        << r["error"] << " for " << text.substr(0, 60);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const json after = c.Latest();
  ASSERT_TRUE(after.is_object());
  EXPECT_GT(after["t"].get<double>(), before["t"].get<double>());
  EXPECT_FALSE(after["holding"].get<bool>());
  EXPECT_TRUE(c.Request(R"({"cmd": "ping"})")["ok"].get<bool>());
}

TEST(Serve, BeyondTheRateLimitRepliesAreBusyNotLost) {
  Served served("--scenario a1-moving-obstacles --max-command-rate 100");
  ASSERT_GT(served.port(), 0);
  Client c(served.port());
  int busy = 0, ok = 0;
  for (int i = 0; i < 100; ++i) {
    const json r = c.Request(R"({"cmd": "ping"})");
    ASSERT_FALSE(r.contains("timeout"));
    (r["ok"].get<bool>() ? ok : busy) += 1;
    if (!r["ok"].get<bool>()) {
      EXPECT_EQ(r["error"], "busy");
    }
  }
  EXPECT_GT(busy, 0);
  EXPECT_GE(ok, 10);  // the burst of a tenth of a second
}

TEST(Serve, ARemoteBindWithoutKeysIsRefused) {
  // 192.0.2.1 (TEST-NET-1) is never this machine's: nothing can bind even if the check failed.
  const auto r = tendril::cli_testing::RunTendril("serve --listen 192.0.2.1:5560 --quit-after 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--allow-remote"), std::string::npos) << r.out;
  const auto k = tendril::cli_testing::RunTendril(
      "serve --listen 192.0.2.1:5560 --allow-remote --quit-after 1");
  EXPECT_EQ(k.code, 2) << k.out;
  EXPECT_NE(k.out.find("refusing to start"), std::string::npos) << k.out;
}

TEST(Serve, ObstaclesAreAddressedByTheirNames) {
  // A scenario with a named sphere and an unnamed box (docs/KEYS.md, Obstacles: name).
  const std::string scenario = TempDir() + "/named.yaml";
  {
    std::ofstream f(scenario);
    f << "name: named\nrobot: paper-sim\nsim: {dt: 0.001, duration: 60}\n"
         "target: {at_tip: true}\nobstacles:\n"
         "  - {name: ball, center: [-0.055, 0.0319, 0.3587], radius: 0.01}\n"
         "  - {box: {size: [0.01, 0.01, 0.01]}, pose: [0.06, 0.06, 0.3, 0, 0, 0]}\n";
  }
  Served served("--scenario " + scenario);
  ASSERT_GT(served.port(), 0);
  Client c(served.port());
  ASSERT_TRUE(c.State(5000).is_object());
  const json s = c.Latest();
  EXPECT_EQ(s["obstacle_names"], json::array({"ball", "box-1"}));
  // get_world: the name as the scenario's key.
  json r = c.Request(R"({"cmd": "get_world"})");
  ASSERT_TRUE(r["world"].is_object()) << r.dump();
  EXPECT_EQ(r["world"]["obstacles"][0]["name"], "ball");
  EXPECT_FALSE(r["world"]["obstacles"][1].contains("name"));
  // move_obstacle by its name, and by its kind and id as well.
  r = c.Request(R"({"cmd": "move_obstacle", "name": "ball", "center": [0.0, 0.05, 0.36]})");
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  json a = c.Applied(r["seq"].get<uint64_t>());
  ASSERT_TRUE(a.is_object());
  r = c.Request(R"({"cmd": "get_world"})");
  EXPECT_LT(Dist(r["world"]["obstacles"][0]["center"], {0.0, 0.05, 0.36}), 1e-6) << r.dump();
  r = c.Request(R"({"cmd": "move_obstacle", "name": "sphere-0", "velocity": [0, 0, 0]})");
  EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
  r = c.Request(R"({"cmd": "move_obstacle", "name": "door", "velocity": [0, 0, 0]})");
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_NE(r["error"].get<std::string>().find("names: ball, box-1"), std::string::npos) << r;
  // An added obstacle may bring a name, but not a taken or a reserved one.
  r = c.Request(
      R"({"cmd": "add_obstacle", "obstacle": {"name": "ball", "center": [0, 0.1, 0.3]}})");
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_NE(r["error"].get<std::string>().find("named 'ball' exists"), std::string::npos) << r;
  r = c.Request(
      R"({"cmd": "add_obstacle", "obstacle": {"name": "box-7", "center": [0, 0.1, 0.3]}})");
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_NE(r["error"].get<std::string>().find("<kind>-<n>"), std::string::npos) << r;
  r = c.Request(
      R"({"cmd": "add_obstacle", "obstacle": {"name": "late", "center": [0, 0.1, 0.3]}})");
  ASSERT_TRUE(r["ok"].get<bool>()) << r.dump();
  a = c.Applied(r["seq"].get<uint64_t>());
  ASSERT_TRUE(a.is_object());
  EXPECT_EQ(a["obstacle_names"], json::array({"ball", "box-1", "late"}));
  EXPECT_EQ(a["obstacle_ids"], json::array({0, 1, 2}));
}

TEST(Serve, TheNearestDirectionPointsToTheNearestSurfaceOfABox) {
  // A wall beside the straight arm (its face 30 mm from the backbone, its centre far above and
  // to the side): the feedback's direction is the wall's normal, not toward its centre.
  const std::string scenario = TempDir() + "/wall.yaml";
  {
    std::ofstream f(scenario);
    f << "name: wall\nrobot: paper-sim\nsim: {dt: 0.001, duration: 60}\n"
         "target: {at_tip: true}\nobstacles:\n"
         "  - {box: {size: [0.01, 0.3, 0.3]}, pose: [0.035, 0.12, 0.3, 0, 0, 0]}\n";
  }
  Served served("--scenario " + scenario);
  ASSERT_GT(served.port(), 0);
  Client c(served.port());
  json s;
  for (int k = 0; k < 200; ++k) {  // the clearance thread measures it within a few states
    s = c.State(5000);
    ASSERT_TRUE(s.is_object());
    if (s["nearest"].is_object()) break;
  }
  ASSERT_TRUE(s["nearest"].is_object()) << s.dump();
  const json& n = s["nearest"];
  EXPECT_EQ(n["name"], "box-0");
  EXPECT_NEAR(n["distance_m"].get<double>(), 0.03 - 0.0134, 2e-3) << n.dump();
  const std::vector<double> d = n["direction"].get<std::vector<double>>();
  ASSERT_EQ(d.size(), 3u);
  EXPECT_GT(d[0], 0.999) << n.dump();  // toward the centre it would be (0.28, 0.96, 0)
  EXPECT_NEAR(std::hypot(d[0], std::hypot(d[1], d[2])), 1.0, 1e-9);
}

TEST(Serve, SigintHoldsClosesTheRecordingAndItVerifies) {
  const std::string rec = TempDir() + "/session.trec";
  std::string rest;
  {
    Served served("--scenario a1-moving-obstacles --record " + rec);
    ASSERT_GT(served.port(), 0);
    Client c(served.port());
    ASSERT_TRUE(c.State(5000).is_object());
    EXPECT_TRUE(
        c.Request(R"({"cmd": "set_target", "position": [0.03, 0.015, 0.355]})")["ok"].get<bool>());
    EXPECT_TRUE(
        c.Request(
             R"({"cmd": "move_obstacle", "obstacle_id": 0, "center": [0.0, 0.035, 0.3587]})")["ok"]
            .get<bool>());
    for (int i = 0; i < 20; ++i) {
      c.Request(R"({"cmd": "twist", "linear": [0.005, 0, 0]})");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(served.Interrupt(&rest), 0);
  }
  EXPECT_NE(rest.find("stopped (held)"), std::string::npos) << rest;
  const auto v = tendril::cli_testing::RunTendril("replay " + rec + " --verify");
  EXPECT_EQ(v.code, 0) << v.out;
  // The commands from outside are in the recording with their source.
  const auto info = tendril::cli_testing::RunTendril("replay " + rec + " --info");
  EXPECT_NE(info.out.find("[network]\""), std::string::npos) << info.out.substr(0, 2000);
}

}  // namespace
