// The SpaceMouse client (libspnav, as Debian ships it) against the project's fake spacenavd over a
// real AF_UNIX socket (docs/TELEOP.md): the handshake, the device queries, motion and button
// events with their values, the daemon going away and coming back. Threaded: the client and the
// fake each run a thread, so the suite also runs under ThreadSanitizer.
#include "devices/input/spacemouse.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>

#include "devices/emulator/fake_spacenavd.h"

namespace tendril {
namespace {

using namespace std::chrono_literals;

bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

class SpaceMouseThreaded : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/spnav.XXXXXX";
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    socket_ = dir_ + "/spnav.sock";
    setenv("SPNAV_SOCKET", socket_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("SPNAV_SOCKET");
    unlink(socket_.c_str());
    rmdir(dir_.c_str());
  }
  std::string dir_, socket_;
};

TEST_F(SpaceMouseThreaded, WithoutADaemonItSaysSoAndConnectsWhenOneStarts) {
  input::SpaceMouse mouse;
  mouse.Start("tendril-test");
  ASSERT_TRUE(WaitFor(
      [&] { return !mouse.State().status.empty() && mouse.State().status != "not started"; }, 2s));
  EXPECT_FALSE(mouse.State().connected);
  EXPECT_EQ(mouse.State().status, "no spacenavd at " + socket_);

  emulator::FakeSpacenavd daemon;
  std::string error;
  ASSERT_TRUE(daemon.Start(socket_, &error)) << error;
  ASSERT_TRUE(WaitFor([&] { return mouse.State().connected; }, 3s)) << mouse.State().status;
  const input::SpaceMouseState s = mouse.State();
  EXPECT_EQ(s.device, "3Dconnexion SpaceMouse Compact (Tendril fake)");  // 45 bytes: 2 chunks
  EXPECT_EQ(s.axes, 6);
  EXPECT_EQ(s.buttons, 2);
  EXPECT_EQ(s.status, "connected");
  EXPECT_EQ(daemon.handshakes(), 1);
  ASSERT_TRUE(WaitFor([&] { return !daemon.client_names().empty(); }, 1s));
  EXPECT_EQ(daemon.client_names().back(), "tendril-test");
}

TEST_F(SpaceMouseThreaded, MotionAndButtonsArriveWithTheirValues) {
  emulator::FakeSpacenavd daemon;
  std::string error;
  ASSERT_TRUE(daemon.Start(socket_, &error)) << error;
  input::SpaceMouse mouse;
  mouse.Start();
  ASSERT_TRUE(WaitFor([&] { return mouse.State().connected && daemon.clients() == 1; }, 3s));

  daemon.Motion({120, -35, 350}, {1, 2, -3});
  ASSERT_TRUE(WaitFor([&] { return mouse.State().motion_events == 1; }, 1s));
  input::SpaceMouseState s = mouse.State();
  EXPECT_EQ(s.translation, (std::array<int, 3>{120, -35, 350}));
  EXPECT_EQ(s.rotation, (std::array<int, 3>{1, 2, -3}));
  EXPECT_GT(s.motion_t, 0);
  // The daemon's z points away from the user; the view frame's toward the viewer.
  const std::array<double, 3> v = input::ViewAxesFromTranslation(s.translation, 350);
  EXPECT_NEAR(v[0], 120.0 / 350, 1e-12);
  EXPECT_NEAR(v[1], -0.1, 1e-12);
  EXPECT_NEAR(v[2], -1.0, 1e-12);

  daemon.Button(0, true);
  daemon.Button(0, false);
  daemon.Button(1, true);
  std::vector<input::ButtonEvent> buttons;
  ASSERT_TRUE(WaitFor(
      [&] {
        for (const auto& b : mouse.TakeButtons()) buttons.push_back(b);
        return buttons.size() >= 3;
      },
      1s));
  ASSERT_EQ(buttons.size(), 3u);
  EXPECT_EQ(buttons[0].button, 0);
  EXPECT_TRUE(buttons[0].pressed);
  EXPECT_FALSE(buttons[1].pressed);
  EXPECT_EQ(buttons[2].button, 1);
  EXPECT_TRUE(buttons[2].pressed);
}

TEST_F(SpaceMouseThreaded, SurvivesTheDaemonRestarting) {
  auto daemon = std::make_unique<emulator::FakeSpacenavd>();
  std::string error;
  ASSERT_TRUE(daemon->Start(socket_, &error)) << error;
  input::SpaceMouse mouse;
  mouse.Start();
  ASSERT_TRUE(WaitFor([&] { return mouse.State().connected; }, 3s));
  daemon->Motion({200, 0, 0}, {0, 0, 0});
  ASSERT_TRUE(WaitFor([&] { return mouse.State().motion_events == 1; }, 1s));

  daemon.reset();  // the daemon dies
  ASSERT_TRUE(WaitFor([&] { return !mouse.State().connected; }, 2s));
  input::SpaceMouseState s = mouse.State();
  EXPECT_EQ(s.status, "SpaceMouse disconnected: spacenavd went away; reconnecting");
  EXPECT_EQ(s.translation, (std::array<int, 3>{0, 0, 0})) << "the last motion must not persist";

  daemon = std::make_unique<emulator::FakeSpacenavd>();
  ASSERT_TRUE(daemon->Start(socket_, &error)) << error;
  ASSERT_TRUE(WaitFor([&] { return mouse.State().connected; }, 4s)) << mouse.State().status;
  EXPECT_EQ(mouse.State().connects, 2u);
  daemon->Motion({0, 90, 0}, {0, 0, 0});
  ASSERT_TRUE(WaitFor([&] { return mouse.State().translation[1] == 90; }, 1s));
}

TEST(FakeSpacenavdScript, ParsesEventsAndNamesTheBadLine) {
  std::vector<emulator::ScriptEvent> events;
  std::string error;
  ASSERT_TRUE(emulator::ParseSpacenavdScript(
      "# a drag\n0.5 motion 100 0 0 0 0 0\n0.7 button 0 press\n1.0 stop\n1.5 start\n2 end\n",
      &events, &error))
      << error;
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0].kind, emulator::ScriptEvent::kMotion);
  EXPECT_EQ(events[0].motion[0], 100);
  EXPECT_TRUE(events[1].pressed);
  EXPECT_EQ(events[2].kind, emulator::ScriptEvent::kStop);
  EXPECT_FALSE(emulator::ParseSpacenavdScript("0 motion 1 2\n", &events, &error));
  EXPECT_EQ(error, "line 1: motion needs X Y Z RX RY RZ (integers)");
  EXPECT_FALSE(emulator::ParseSpacenavdScript("1 end\n0.5 end\n", &events, &error));
  EXPECT_NE(error.find("line 2"), std::string::npos);
  EXPECT_FALSE(emulator::ParseSpacenavdScript("0 jump\n", &events, &error));
  EXPECT_NE(error.find("unknown event 'jump'"), std::string::npos);
}

}  // namespace
}  // namespace tendril
