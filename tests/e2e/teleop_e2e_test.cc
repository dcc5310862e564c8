// Teleoperation end to end under Xvfb (docs/TELEOP.md): the real binary with libspnav pointed at
// the project's fake spacenavd (SPNAV_SOCKET), which plays the cap's motion and buttons. Checks
// that the target moves in the view frame by the expected amount, that the clutch holds it, that
// the deadman stops it when the events stop, and that a vanished daemon shows "SpaceMouse
// disconnected" with the target stopped.
#include "devices/emulator/fake_spacenavd.h"
#include "tests/e2e/gui_e2e_fixture.h"

namespace tendril::app {
namespace {

using namespace e2e;
using namespace std::chrono_literals;

// The cap held at `raw` (x right, y up, z away from the user, raw units) for `how_long`, with an
// event every 16 ms as a real device streams them; returns the wall time it was held [s].
double HoldCap(emulator::FakeSpacenavd* daemon, const std::array<int, 3>& raw,
               std::chrono::milliseconds how_long) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < how_long) {
    daemon->Motion(raw, {0, 0, 0}, 16);
    std::this_thread::sleep_for(16ms);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Vec3 Target(const YAML::Node& s) { return V3(s["target"]["position"]); }

TEST_F(GuiE2eTest, SpaceMouseMovesTheTargetInTheViewFrameWithClutchDeadmanAndDisconnect) {
  const std::string state = dir_ + "/state.json";
  const std::string sock = dir_ + "/spnav.sock";
  emulator::FakeSpacenavd daemon;
  std::string error;
  ASSERT_TRUE(daemon.Start(sock, &error)) << error;
  app_ = Spawn({TENDRIL_BINARY, "gui", "--scenario", "a1-moving-obstacles", "--dump-state", state,
                "--size", "1280x800"},
               {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "SPNAV_SOCKET=" + sock,
                "ASAN_OPTIONS=detect_leaks=0"},
               dir_ + "/app.log");
  YAML::Node s;
  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && s["teleop"] && s["teleop"]["spacemouse"]["connected"].as<bool>(false);
      },
      30s))
      << "the app did not connect to the fake spacenavd; log in " << dir_;
  EXPECT_EQ(s["teleop"]["spacemouse"]["device"].as<std::string>(),
            "3Dconnexion SpaceMouse Compact (Tendril fake)");
  const std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty());
  Xdo("mousemove 640 780");
  Xdo("windowfocus --sync " + win);
  Xdo("key 1");  // front view
  std::this_thread::sleep_for(1200ms);
  s = ReadState(state);
  const ViewProjection vp = ViewOf(s);
  const Vec3 right = vp.view.block<1, 3>(0, 0).transpose();  // the view's x in the world
  const Vec3 up = vp.view.block<1, 3>(1, 0).transpose();
  const Vec3 toward = vp.view.block<1, 3>(2, 0).transpose();  // toward the viewer
  const Vec3 t0 = Target(s);

  // Cap to the right at 0.55 of full scale (350): past the 0.1 deadband, 0.5 of full deflection,
  // at scale 0.5 and 20 mm/s: 5 mm/s to the view's right.
  const double held = HoldCap(&daemon, {193, 0, 0}, 2000ms);
  daemon.Motion({0, 0, 0}, {0, 0, 0});
  std::this_thread::sleep_for(800ms);
  s = ReadState(state);
  const Vec3 d = Target(s) - t0;
  const double expected = 0.5 * 0.02 * ((193.0 / 350 - 0.1) / 0.9) * held;
  EXPECT_NEAR(d.dot(right), expected, 0.35 * expected)
      << "moved " << d.transpose() << " in " << held << " s; log in " << dir_;
  EXPECT_LT(std::abs(d.dot(up)), 0.1 * expected);
  EXPECT_LT(std::abs(d.dot(toward)), 0.1 * expected);

  // Pushing the cap away from the user (daemon +z) moves the target away from the viewer.
  const Vec3 t1 = Target(s);
  HoldCap(&daemon, {0, 0, 193}, 1000ms);
  daemon.Motion({0, 0, 0}, {0, 0, 0});
  std::this_thread::sleep_for(800ms);
  s = ReadState(state);
  EXPECT_LT((Target(s) - t1).dot(toward), -0.3 * 0.5 * 0.02 * 0.5);

  // Button 0: clutch open. The cap's motion is ignored and the target stays.
  daemon.Button(0, true);
  daemon.Button(0, false);
  std::this_thread::sleep_for(400ms);
  const Vec3 t2 = Target(ReadState(state));
  HoldCap(&daemon, {193, 0, 0}, 1000ms);
  std::this_thread::sleep_for(600ms);
  s = ReadState(state);
  EXPECT_FALSE(s["teleop"]["spacemouse"]["engaged"].as<bool>(true));
  EXPECT_LT((Target(s) - t2).norm(), 1e-4) << "the target moved with the clutch open";

  // Button 0 again: engaged, and it continues from where the target is (no jump).
  daemon.Button(0, true);
  daemon.Button(0, false);
  HoldCap(&daemon, {193, 0, 0}, 600ms);
  // The events stop with the cap still deflected: the deadman stops the target.
  std::this_thread::sleep_for(700ms);
  s = ReadState(state);
  const Vec3 t3 = Target(s);
  EXPECT_GT((t3 - t2).dot(right), 0.5e-3) << "did not move after re-engaging";
  EXPECT_LT((t3 - t2).norm(), 6e-3) << "jumped on re-engaging";
  EXPECT_EQ(s["teleop"]["spacemouse"]["state"].as<std::string>(), "stopped: device silent");
  std::this_thread::sleep_for(1000ms);
  EXPECT_LT((Target(ReadState(state)) - t3).norm(), 1e-5) << "moved after the deadman stop";

  // The daemon goes away mid-motion: the panel says so and the target stops.
  HoldCap(&daemon, {193, 0, 0}, 300ms);
  daemon.Stop();
  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && !s["teleop"]["spacemouse"]["connected"].as<bool>(true);
      },
      5s));
  EXPECT_EQ(
      s["teleop"]["spacemouse"]["status"].as<std::string>().rfind("SpaceMouse disconnected", 0), 0u)
      << s["teleop"]["spacemouse"]["status"].as<std::string>();
  std::this_thread::sleep_for(600ms);
  const Vec3 t4 = Target(ReadState(state));
  std::this_thread::sleep_for(1000ms);
  EXPECT_LT((Target(ReadState(state)) - t4).norm(), 1e-5) << "moved after the daemon vanished";

  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 20s), 0) << "log in " << dir_;
  app_ = -1;
}

}  // namespace
}  // namespace tendril::app
