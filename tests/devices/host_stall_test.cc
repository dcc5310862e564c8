// Host-stall counting (docs/DEVICES.md, Timing): a stall is counted only when the link's own
// thread was not scheduled, i.e. a wait returned later than it asked to, never for a wait the
// link meant to make or skip. A pseudo-terminal with nobody answering stands in for a silent
// drive line; single-threaded, no emulator.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "devices/emulator/pty.h"
#include "devices/epos4.h"
#include "devices/tracker_link.h"

namespace tendril {
namespace {

using Clock = std::chrono::steady_clock;

// After a quick stop or a HOLD the freshness budget has long run out: settling the outstanding
// request against that deadline does not wait at all, so it is no late wake either. It was
// counted as one (the time since the deadline, 100 ms here) on every motor-timeout fault.
TEST(DevicesHostStall, ADeadlineAlreadyPassedIsNoLateWake) {
  emulator::Pty pty;
  std::string error;
  ASSERT_TRUE(pty.Open(&error)) << error;
  devices::Epos4Bus bus(0.005);
  ASSERT_TRUE(bus.Open(pty.slave_path(), 115200, &error)) << error;
  uint32_t value = 0;
  ASSERT_FALSE(bus.Read(1, devices::kStatusword, 0, &value, &error));  // nobody answers
  ASSERT_EQ(bus.failure(), devices::Epos4Bus::Failure::kTimeout);
  ASSERT_TRUE(bus.outstanding());
  bus.TakeWaitOvershoot();  // the reply wait itself was a real wait
  EXPECT_FALSE(bus.SettleOutstanding(Clock::now() - std::chrono::milliseconds(100)));
  EXPECT_TRUE(bus.outstanding());
  EXPECT_EQ(bus.TakeWaitOvershoot(), 0.0);
}

// The wait limit (the drive link's freshness budget) ends a reply wait before the reply
// timeout: the request fails as a timeout at the limit and stays outstanding.
TEST(DevicesHostStall, AReplyIsNotAwaitedPastTheWaitLimit) {
  emulator::Pty pty;
  std::string error;
  ASSERT_TRUE(pty.Open(&error)) << error;
  devices::Epos4Bus bus(10.0);  // a reply timeout the test would notice
  ASSERT_TRUE(bus.Open(pty.slave_path(), 115200, &error)) << error;
  bus.SetWaitLimit(Clock::now() + std::chrono::milliseconds(20));
  uint32_t value = 0;
  const auto start = Clock::now();
  EXPECT_FALSE(bus.Read(1, devices::kStatusword, 0, &value, &error));
  EXPECT_EQ(bus.failure(), devices::Epos4Bus::Failure::kTimeout);
  EXPECT_TRUE(bus.outstanding());
  EXPECT_NE(error.find("freshness budget"), std::string::npos) << error;
  // Well before the 10 s reply timeout, however slow the machine.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0);
}

// A tracker absence names a host stall of the link's thread that came after the last accepted
// frame (the device may have answered; the host did not read it), and not an older one.
TEST(DevicesHostStall, ATrackerAbsenceNamesAStallSinceTheLastFrame) {
  devices::TrackerLink::Snapshot t;
  t.pose_at_s = 7.0;
  t.connected = true;
  t.frame = 42;
  char buf[224];
  t.last_stall_at_s = 7.14;
  t.last_stall_ms = 146;
  devices::DescribeTrackerAbsence(t, 7.15, /*stale=*/false, buf, sizeof buf);
  EXPECT_STREQ(buf, "tracker: no reply for 150 ms; the host's link thread stalled 146 ms");
  devices::DescribeTrackerAbsence(t, 7.15, /*stale=*/true, buf, sizeof buf);
  EXPECT_STREQ(buf,
               "tracker: no new valid frame for 150 ms (frame counter stuck at 42); the host's "
               "link thread stalled 146 ms");
  t.last_stall_at_s = 6.5;  // before the last frame: not this absence's cause
  t.connected = false;
  devices::DescribeTrackerAbsence(t, 7.15, /*stale=*/false, buf, sizeof buf);
  EXPECT_STREQ(buf, "tracker: no reply for 150 ms (link down, reconnecting)");
}

}  // namespace
}  // namespace tendril
