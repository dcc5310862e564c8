// The GUI's Interface panel under Xvfb (docs/INTERFACE.md, The GUI): `tendril gui --listen` on a
// port pair the kernel picks, a ZeroMQ client on 127.0.0.1 that moves the target, sends a bad
// request and lets a twist run out; the state dump shows the panel's figures, the window's target
// follows the outside command, and the screenshot shows the panel inside the window with the
// newest error drawn in the error colour.
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <zmq.hpp>

#include "tests/e2e/gui_e2e_fixture.h"

namespace tendril::app {
namespace {

using namespace e2e;
using namespace std::chrono_literals;
using nlohmann::json;

// The command port announced on the app's stdout ("state tcp://H:P commands tcp://H:P+1"); 0
// when the line is not there.
int AnnouncedCommandPort(const std::string& log) {
  std::ifstream f(log);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(R"(commands tcp://127\.0\.0\.1:(\d+))"))) return 0;
  return std::stoi(m[1]);
}

// The panel's error colour (1.0, 0.55, 0.4), anti-aliased text over the window's background.
bool ErrorColour(const uint8_t* p) {
  return p[0] > 170 && p[1] > 80 && p[1] < 170 && p[2] > 40 && p[2] < 130 && p[0] - p[1] > 60;
}

TEST_F(GuiE2eTest, InterfacePanelShowsOutsideCommandsErrorsAndTheWatchdog) {
  const std::string state = dir_ + "/state.json";
  const std::string log = dir_ + "/app.log";
  app_ =
      Spawn({TENDRIL_BINARY, "gui", "--scenario", "a1-moving-obstacles", "--listen", "127.0.0.1:0",
             "--dump-state", state, "--screenshot-dir", dir_, "--size", "1280x800"},
            {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"}, log);
  int port = 0;
  ASSERT_TRUE(WaitUntil([&] { return (port = AnnouncedCommandPort(log)) > 0; }, 30s))
      << "no interface address announced; log in " << dir_;
  YAML::Node s;
  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && s["interface"] && s["panels"]["interface"];
      },
      30s))
      << "no interface figures in the state dump; log in " << dir_;
  EXPECT_EQ(s["interface"]["clients_seen"].as<int>(), 0);
  EXPECT_LT(s["interface"]["last_command_age_s"].as<double>(), 0);

  zmq::context_t ctx;
  zmq::socket_t req(ctx, zmq::socket_type::req);
  req.set(zmq::sockopt::linger, 0);
  req.connect("tcp://127.0.0.1:" + std::to_string(port));
  auto request = [&](const json& j) -> json {
    req.send(zmq::buffer(j.dump()));
    zmq::pollitem_t item{req.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, 5000ms) == 0) return {{"timeout", true}};
    zmq::message_t m;
    (void)req.recv(m);
    return json::parse(m.to_string());
  };

  // The target from outside: the window's world follows it (last writer wins).
  const Vec3 t0 = V3(s["target"]["position"]);
  const Vec3 goal = t0 + Vec3(0.004, -0.003, 0.002);
  json r = request({{"cmd", "set_target"}, {"position", {goal.x(), goal.y(), goal.z()}}});
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  // A misspelt key: answered with an error that names it, and the GUI lists it.
  r = request({{"cmd", "set_target"}, {"positon", {goal.x(), goal.y(), goal.z()}}});
  EXPECT_FALSE(r.value("ok", true)) << r.dump();
  EXPECT_NE(r.value("error", "").find("positon"), std::string::npos) << r.dump();
  // A short twist that the watchdog stops when it runs out.
  r = request({{"cmd", "twist"}, {"linear", {0.002, 0, 0}}, {"ttl", 0.1}});
  ASSERT_TRUE(r.value("ok", false)) << r.dump();

  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && s["interface"] && s["interface"]["watchdog_stops"].as<int>(0) >= 1 &&
               s["interface"]["errors"].as<int>(0) >= 1;
      },
      10s))
      << "the panel's figures did not follow; log in " << dir_;
  const YAML::Node in = s["interface"];
  EXPECT_EQ(in["clients_seen"].as<int>(), 1);
  EXPECT_EQ(in["commands"].as<int>(), 2);
  EXPECT_EQ(in["errors"].as<int>(), 1);
  EXPECT_FALSE(in["twist_active"].as<bool>());
  EXPECT_GE(in["last_command_age_s"].as<double>(), 0);
  EXPECT_GT(in["publications"].as<int>(), 0);
  ASSERT_EQ(in["last_errors"].size(), 1u);
  EXPECT_NE(in["last_errors"][0].as<std::string>().find("positon"), std::string::npos);
  EXPECT_NE(in["address"].as<std::string>().find("127.0.0.1"), std::string::npos);
  // Where the twist left the target: the goal, moved along x by at most 2 mm/s for its ttl (and
  // the cycle that the watchdog needs to see it run out).
  const Vec3 t1 = V3(s["target"]["position"]);
  EXPECT_LT((t1 - goal).norm(), 0.5e-3) << "target " << t1.transpose();

  // The screenshot: the panel whole inside the window, its newest error drawn.
  const std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty());
  const auto shot = FrontViewShot(win, state);
  ASSERT_TRUE(shot) << "no screenshot; log in " << dir_;
  s = ReadState(state);
  render::Image img;
  std::string error;
  ASSERT_TRUE(ReadPng(s["screenshots"][0].as<std::string>(), &img, &error)) << error;
  ASSERT_EQ(img.width, 1280);
  const YAML::Node panel = s["panels"]["interface"]["rect"];
  EXPECT_GE(panel[0].as<double>(), 0);
  EXPECT_GE(panel[1].as<double>(), 0);
  EXPECT_LE(panel[2].as<double>(), 1280);
  EXPECT_LE(panel[3].as<double>(), 800);
  // It hides none of the other panels' controls.
  for (const char* other : {"controls", "metrics", "runbar"}) {
    ASSERT_TRUE(s["panels"][other]) << other;
    const YAML::Node o = s["panels"][other]["rect"];
    const bool apart = panel[2].as<double>() <= o[0].as<double>() ||
                       o[2].as<double>() <= panel[0].as<double>() ||
                       panel[3].as<double>() <= o[1].as<double>() ||
                       o[3].as<double>() <= panel[1].as<double>();
    EXPECT_TRUE(apart) << "the Interface window covers the " << other << " panel";
  }
  ASSERT_TRUE(s["widgets"]["interface-last-error"]) << "no error line drawn";
  const YAML::Node e = s["widgets"]["interface-last-error"];
  int coloured = 0;
  for (int y = std::max(0, e[1].as<int>()); y < std::min(img.height, e[3].as<int>()); ++y) {
    for (int x = std::max(0, e[0].as<int>()); x < std::min(img.width, e[2].as<int>()); ++x) {
      coloured += ErrorColour(img.At(x, y));
    }
  }
  EXPECT_GT(coloured, 30) << "the error line is not drawn in the error colour";
  int outside = 0;  // and not elsewhere in the panel's counts line (a control for the colour)
  const YAML::Node c = s["widgets"]["interface-counts"];
  for (int y = std::max(0, c[1].as<int>()); y < std::min(img.height, c[3].as<int>()); ++y) {
    for (int x = std::max(0, c[0].as<int>()); x < std::min(img.width, c[2].as<int>()); ++x) {
      outside += ErrorColour(img.At(x, y));
    }
  }
  EXPECT_LT(outside, coloured / 10);

  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 20s), 0) << "log in " << dir_;
  app_ = -1;
}

}  // namespace
}  // namespace tendril::app
