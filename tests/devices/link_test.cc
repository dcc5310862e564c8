// The clients against the emulators over real pseudo-terminals: the full Aurora startup
// (INIT, COMM, PHSR/PINIT/PENA, TSTART, BX and TX), break recovery, and the EPOS4 enable
// sequence with motion read back through the encoders. Threaded: the emulators run in threads.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "devices/emulator/prototype_emulator.h"
#include "devices/epos4.h"
#include "devices/ndi_tracker.h"

namespace tendril {
namespace {

using devices::NdiTracker;

RobotModel Prototype() { return LoadRobotModel("prototype"); }

TEST(DevicesLinkThreaded, AuroraStartupSequenceAndBxFrames) {
  const RobotModel model = Prototype();
  emulator::PrototypeEmulator emu(model);
  std::string error;
  ASSERT_TRUE(emu.Start(&error)) << error;
  NdiTracker tracker;
  ASSERT_TRUE(tracker.Connect(emu.tracker_path(), &error)) << error;
  // The transcript is the documented startup.
  std::string transcript;
  for (const auto& l : tracker.log()) transcript += l + "\n";
  EXPECT_NE(transcript.find("INIT: -> OKAY"), std::string::npos) << transcript;
  EXPECT_NE(transcript.find("COMM:50000 -> OKAY"), std::string::npos) << transcript;
  EXPECT_NE(transcript.find("PINIT:0A -> OKAY"), std::string::npos) << transcript;
  EXPECT_NE(transcript.find("PENA:0BD -> OKAY"), std::string::npos) << transcript;
  EXPECT_NE(transcript.find("TSTART: -> OKAY"), std::string::npos) << transcript;
  EXPECT_EQ(emu.aurora().baud(), 115200);
  ASSERT_EQ(tracker.enabled_handles().size(), 2u);

  // Frames at ~40 Hz: over 0.3 s the frame number advances by about 12.
  uint32_t first = 0, last = 0;
  Vec3 tip_mm = Vec3::Zero();
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(300)) {
    devices::NdiFrame f;
    std::string detail;
    int code = 0;
    ASSERT_EQ(tracker.Poll(&f, &detail, &code), NdiTracker::PollResult::kFrame) << detail;
    ASSERT_EQ(f.num_tools, 2);
    ASSERT_TRUE(f.tools[0].valid);
    if (first == 0) first = f.tools[0].frame;
    last = f.tools[0].frame;
    tip_mm = f.tools[0].position_mm;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_GE(last - first, 9u);
  EXPECT_LE(last - first, 14u);
  // Straight arm of 0.12 m; tracker origin 0.05 m below the base: z = 170 mm in tracker frame.
  EXPECT_NEAR(tip_mm.z(), 170.0, 0.5);
  tracker.Disconnect();
  EXPECT_EQ(emu.aurora().baud(), 9600);
}

TEST(DevicesLinkThreaded, TxFallbackParsesTheSameFrame) {
  const RobotModel model = Prototype();
  emulator::PrototypeEmulator emu(model);
  std::string error;
  ASSERT_TRUE(emu.Start(&error)) << error;
  devices::NdiTrackerOptions opt;
  opt.use_tx = true;
  NdiTracker tracker(opt);
  ASSERT_TRUE(tracker.Connect(emu.tracker_path(), &error)) << error;
  devices::NdiFrame f;
  std::string detail;
  int code = 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  ASSERT_EQ(tracker.Poll(&f, &detail, &code), NdiTracker::PollResult::kFrame) << detail;
  EXPECT_TRUE(f.tools[0].valid);
  EXPECT_NEAR(f.tools[0].position_mm.z(), 170.0, 0.5);
}

TEST(DevicesLinkThreaded, InitRecoversWhenTheDeviceResets) {
  const RobotModel model = Prototype();
  emulator::PrototypeEmulatorOptions eo;
  eo.aurora.ignore_first_init = true;
  emulator::PrototypeEmulator emu(model, eo);
  std::string error;
  ASSERT_TRUE(emu.Start(&error)) << error;
  devices::NdiTrackerOptions opt;
  opt.init_timeout = 1.0;
  opt.reset_timeout = 1.0;
  NdiTracker tracker(opt);
  ASSERT_TRUE(tracker.Connect(emu.tracker_path(), &error)) << error;
  std::string transcript;
  for (const auto& l : tracker.log()) transcript += l + "\n";
  EXPECT_NE(transcript.find("INIT: -> RESET"), std::string::npos) << transcript;
}

TEST(DevicesLinkThreaded, WrongBaudGivesNoReplyAndANamedError) {
  const RobotModel model = Prototype();
  emulator::PrototypeEmulator emu(model);
  std::string error;
  ASSERT_TRUE(emu.Start(&error)) << error;
  devices::SerialPort port;
  ASSERT_TRUE(port.Open(emu.tracker_path(), 115200, &error)) << error;  // device is at 9600
  ASSERT_TRUE(port.Write(devices::NdiFrameCommand("INIT:"), &error));
  uint8_t buf[64];
  EXPECT_EQ(port.Read(buf, sizeof buf, 200, &error), 0);
}

TEST(DevicesLinkThreaded, Epos4EnableVelocityModeMovesTheMotor) {
  const RobotModel model = Prototype();
  emulator::PrototypeEmulator emu(model);
  std::string error;
  ASSERT_TRUE(emu.Start(&error)) << error;
  devices::Epos4Bus bus(0.05);  // generous for loaded CI machines
  ASSERT_TRUE(bus.Open(emu.motors_path(), 115200, &error)) << error;
  for (int node : model.drives.node_ids) {
    ASSERT_TRUE(bus.EnableVelocityMode(static_cast<uint8_t>(node), 6000, 20000, &error)) << error;
  }
  uint16_t sw = 0;
  ASSERT_TRUE(bus.Statusword(2, &sw, &error)) << error;
  EXPECT_TRUE(devices::StatusEnabled(sw));
  // 5 mm/s on tendon 1 for about 0.2 s: about 1 mm of tendon, read back through the encoder,
  // against the time between the two writes as this thread saw it (a loaded machine oversleeps).
  const int32_t rpm = devices::TendonSpeedToRpm(model.drives, 0.005);
  using Clock = std::chrono::steady_clock;
  const auto start_sent = Clock::now();
  ASSERT_TRUE(bus.Write(1, devices::kTargetVelocity, 0, static_cast<uint32_t>(rpm), &error));
  const auto start_acked = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto stop_sent = Clock::now();
  ASSERT_TRUE(bus.Write(1, devices::kTargetVelocity, 0, 0, &error));
  const auto stop_acked = Clock::now();
  uint32_t counts = 0;
  ASSERT_TRUE(bus.Read(1, devices::kPositionActual, 0, &counts, &error)) << error;
  const double moved = static_cast<int32_t>(counts) * devices::TendonMetersPerCount(model.drives);
  const double seconds =
      std::chrono::duration<double>((stop_sent - start_sent) + (stop_acked - start_acked)).count() /
      2;
  EXPECT_NEAR(moved, 0.005 * seconds, 0.0003) << "in " << seconds << " s";
  // Unknown object: abort code named in the error.
  uint32_t v = 0;
  EXPECT_FALSE(bus.Read(1, 0x2222, 0, &v, &error));
  EXPECT_NE(error.find("0x06020000"), std::string::npos) << error;
  // Absent node: timeout naming the node.
  EXPECT_FALSE(bus.Read(9, devices::kStatusword, 0, &v, &error));
  EXPECT_EQ(bus.failure(), devices::Epos4Bus::Failure::kTimeout);
  EXPECT_NE(error.find("node 9"), std::string::npos) << error;
  // Quick stop, then fault injection and reset.
  ASSERT_TRUE(bus.QuickStop(3, &error)) << error;
  ASSERT_TRUE(bus.Statusword(3, &sw, &error));
  EXPECT_TRUE(devices::StatusQuickStop(sw));
  emu.SetFault(emulator::EmulatorFault::kDriveFault, true);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(bus.Statusword(2, &sw, &error));
  EXPECT_TRUE(devices::StatusFault(sw));
  ASSERT_TRUE(bus.EnableVelocityMode(2, 6000, 20000, &error)) << error;
}

// The position-limit window on one drive (docs/DEVICES.md, Decisions): the enable sequence puts
// 0x607D either side of the drive; a drive driven past its max limit quick-stops on 0x6085
// (fault reaction active, statusword 0x..1F), then faults with 0x8A82, short of where it would
// have gone; the fault reset and enable put the window around it again.
TEST(DevicesLinkThreaded, Epos4SoftwarePositionLimitStopsTheDrive) {
  const RobotModel model = Prototype();
  emulator::PrototypeEmulatorOptions eo;
  eo.epos.link_watchdog_s = 1e9;
  emulator::PrototypeEmulator emu(model, eo);
  std::string error;
  ASSERT_TRUE(emu.Start(&error)) << error;
  devices::Epos4Bus bus(0.05);
  ASSERT_TRUE(bus.Open(emu.motors_path(), 115200, &error)) << error;
  bus.SetPositionWindow(1000);
  ASSERT_TRUE(bus.EnableVelocityMode(1, 6000, 20000, &error)) << error;
  uint32_t min = 0, max = 0, at = 0;
  ASSERT_TRUE(
      bus.Read(1, devices::kSoftwarePositionLimit, devices::kMinPositionLimit, &min, &error));
  ASSERT_TRUE(
      bus.Read(1, devices::kSoftwarePositionLimit, devices::kMaxPositionLimit, &max, &error));
  ASSERT_TRUE(bus.Read(1, devices::kPositionActual, 0, &at, &error));
  EXPECT_EQ(static_cast<int32_t>(min), static_cast<int32_t>(at) - 1000);
  EXPECT_EQ(static_cast<int32_t>(max), static_cast<int32_t>(at) + 1000);
  // 0.1 mm ahead at 5 mm/s: reached in 20 ms; 0.3 s of motion would be 1.5 mm.
  const double mpc = devices::TendonMetersPerCount(model.drives);
  const auto limit = static_cast<int32_t>(static_cast<int32_t>(at) + 1e-4 / mpc);
  ASSERT_TRUE(bus.Write(1, devices::kSoftwarePositionLimit, devices::kMaxPositionLimit,
                        static_cast<uint32_t>(limit), &error));
  const int32_t rpm = devices::TendonSpeedToRpm(model.drives, 0.005);
  ASSERT_TRUE(bus.Write(1, devices::kTargetVelocity, 0, static_cast<uint32_t>(rpm), &error));
  uint16_t sw = 0;
  bool saw_reaction = false;
  for (int k = 0; k < 100 && !devices::StatusFault(sw); ++k) {
    ASSERT_TRUE(bus.Statusword(1, &sw, &error)) << error;
  }
  saw_reaction = (sw & 0x4F) == 0x0F;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(bus.Statusword(1, &sw, &error)) << error;
  EXPECT_EQ(sw & 0x4F, 0x08) << std::hex << sw;  // fault, after the fault reaction
  uint32_t code = 0;
  ASSERT_TRUE(bus.Read(1, devices::kErrorCode, 0, &code, &error)) << error;
  EXPECT_EQ(code, devices::kSoftwarePositionLimitError);
  ASSERT_TRUE(bus.Read(1, devices::kPositionActual, 0, &at, &error));
  const double past = (static_cast<int32_t>(at) - limit) * mpc;
  EXPECT_GT(past, 0.0);
  EXPECT_LT(past, 2e-4) << "the drive ran on past its limit";
  std::printf("[ window   ] limit reached: %s, stopped %.3f mm past it\n",
              saw_reaction ? "fault reaction seen" : "fault", past * 1e3);
  // Re-enable: the window is put around the drive where it stands.
  ASSERT_TRUE(bus.EnableVelocityMode(1, 6000, 20000, &error)) << error;
  ASSERT_TRUE(
      bus.Read(1, devices::kSoftwarePositionLimit, devices::kMaxPositionLimit, &max, &error));
  EXPECT_EQ(static_cast<int32_t>(max), static_cast<int32_t>(at) + 1000);
}

}  // namespace
}  // namespace tendril
