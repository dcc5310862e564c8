// The drive link under real device timing (docs/DEVICES.md, Timing): the emulated line is paced
// at the baud rate, nodes 2 and 3 answer through node 1's CAN gateway, and the robot file's
// 20 ms reply timeout applies. Late replies are counted and waited out, never taken for another
// request's answer, and never HOLD by themselves; a silent line does, within the fault table's
// 100 ms from the last good reply, and every drive ends at zero velocity. Threaded: emulator and
// link threads.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "devices/emulator/prototype_emulator.h"
#include "devices/epos4.h"
#include "devices/prototype_plant.h"
#include "tests/devices/rearm_wait.h"
#include "tests/devices/wall_clock.h"

namespace tendril {
namespace {

using devices::PrototypePlant;
using emulator::EmulatorFault;

// A drive-timeout's detail ends with the timeline since the stale drive's last good reply
// (docs/DEVICES.md, Timing: the timeline): steps "n2 R 3.1", waits "settle 20.0", gaps over
// 1 ms "gap 4.0", each in ms. Together they account for the age the detail names, less the
// unlisted gaps under 1 ms and the check after the last step; here the replies are lost, so the
// last step waited for one that never came.
void ExpectTimelineAccountsForTheAge(const std::string& detail) {
  double age_ms = -1;
  const size_t at = detail.find("no fresh state for ");
  ASSERT_NE(at, std::string::npos) << detail;
  age_ms = std::stod(detail.substr(at + 19));
  const std::string key = "since its last good reply [ms]: ";
  const size_t tl = detail.find(key);
  ASSERT_NE(tl, std::string::npos) << detail;
  const std::string timeline = detail.substr(tl + key.size());
  double sum_ms = 0;
  int steps = 0, items = 0;
  size_t pos = 0;
  while (pos < timeline.size()) {
    size_t end = timeline.find(", ", pos);
    if (end == std::string::npos) end = timeline.size();
    const std::string item = timeline.substr(pos, end - pos);
    // The number is the last token but an outcome ("no reply", "malformed", "failed").
    size_t num_end = item.find(" no reply");
    if (num_end == std::string::npos) num_end = item.size();
    const size_t num_start = item.rfind(' ', num_end - 1);
    ASSERT_NE(num_start, std::string::npos) << item;
    sum_ms += std::stod(item.substr(num_start + 1, num_end - num_start - 1));
    if (item[0] == 'n') ++steps;
    ++items;
    pos = end + 2;
  }
  EXPECT_GT(steps, 0) << timeline;
  EXPECT_NE(timeline.find("no reply"), std::string::npos) << timeline;
  // The age is printed to the millisecond and each item to a tenth: their rounding (0.5 ms, and
  // 0.05 ms an item) is the slack; a period with the position-limit writes has more items.
  EXPECT_LE(sum_ms, age_ms + 0.5 + 0.05 * items) << detail;
  EXPECT_GE(sum_ms, age_ms - 3.0 - 1.0 * steps) << detail;
}

class TimedRig {
 public:
  // reply_timeout > 0 replaces the robot file's (the in-process emulators' floor is 50 ms).
  explicit TimedRig(emulator::PrototypeEmulatorOptions eo = {}, double reply_timeout = 0)
      : model_(LoadRobotModel("prototype")), eo_(eo) {
    if (reply_timeout > 0) model_.drives.reply_timeout = reply_timeout;
  }
  bool Start(std::string* error) {
    emu_ = std::make_unique<emulator::PrototypeEmulator>(model_, eo_);
    if (!emu_->Start(error)) return false;
    devices::PrototypePlantOptions o;
    o.tracker_path = emu_->tracker_path();
    o.motors_path = emu_->motors_path();
    plant_ = std::make_unique<PrototypePlant>(model_, o);
    return plant_->Start(error);
  }
  VecQ Qdot(double a, double b, double c) const {
    VecQ q = VecQ::Zero(model_.dof());
    q[TendonIndex(0, 0)] = a;
    q[TendonIndex(0, 1)] = b;
    q[TendonIndex(0, 2)] = c;
    return q;
  }
  // A 1 kHz loop; the tendons swing back and forth (0.5 s each way) so no limit is reached.
  void Swing(double seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto until = t0 + std::chrono::duration<double>(seconds);
    PlantReading r;
    while (std::chrono::steady_clock::now() < until) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double s = static_cast<long long>(t / 0.5) % 2 == 0 ? 1.0 : -1.0;
      plant_->Read(&r);
      plant_->Command(Qdot(0.006 * s, -0.003 * s, -0.003 * s), 0.001);
      std::this_thread::sleep_for(std::chrono::microseconds(1000));
    }
  }
  std::string Why() const {
    std::string out;
    for (const auto& e : plant_->events())
      out += std::string(PlantFaultName(e.fault)) + ": " + e.detail + "; ";
    return out;
  }
  // Commands zero for `seconds` (the arm comes to rest).
  void Rest(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    PlantReading r;
    while (std::chrono::steady_clock::now() < until) {
      plant_->Read(&r);
      plant_->Command(Qdot(0, 0, 0), 0.001);
      std::this_thread::sleep_for(std::chrono::microseconds(1000));
    }
  }
  PrototypePlant& plant() { return *plant_; }
  emulator::PrototypeEmulator& emu() { return *emu_; }
  const RobotModel& model() const { return model_; }

 private:
  RobotModel model_;
  emulator::PrototypeEmulatorOptions eo_;
  std::unique_ptr<emulator::PrototypeEmulator> emu_;
  std::unique_ptr<PrototypePlant> plant_;
};

// Jitter alone never holds: `seconds` of dense jitter, one drive reply in five delayed 20-40 ms
// (never two within 100 ms), a late reply about every 0.14 s, against about 9 in 60 s at the
// rate seen on a USB-serial line (3 of 11,604 replies); the tracker line gets one in twenty,
// which its frame-age budget just holds. A late reply stalls the line by at most 45 ms, so a
// drive's state stays under 70 ms old (docs/DEVICES.md, Timing). What can still hold is the host
// itself: on a loaded machine (or under a sanitizer) the link threads may not run for 100 ms,
// which the drive link sees as an answered request slower than the reply timeout (a host
// stall) and names in the fault; a HOLD without one fails.
void ReplyJitterAloneNeverHolds(double seconds) {
  emulator::PrototypeEmulatorOptions eo;
  eo.epos.jitter_probability = 0.2;
  eo.aurora.jitter_probability = 0.05;
  TimedRig rig(eo);
  std::string error;
  ASSERT_TRUE(rig.Start(&error)) << error;
  rig.emu().SetFault(EmulatorFault::kReplyJitter, true);
  rig.Swing(seconds);
  const LinkStats s = rig.plant().stats();
  const bool held = rig.plant().held();
  if (held) {
    // Under ThreadSanitizer every exchange runs several times slower without any one wait
    // returning late, so the dense jitter can add up past the stale limit with no host stall to
    // name: there the HOLD is only printed (tests/devices/wall_clock.h).
    EXPECT_BUDGET(EXPECT_GT(s.drive_host_stalls, 0u) << "held without a host stall: " << rig.Why());
    EXPECT_BUDGET(EXPECT_GT(s.drive_host_stall_max_ms, rig.model().drives.reply_timeout * 1e3)
                  << rig.Why());
    for (const devices::PlantEvent& e : rig.plant().events()) {
      if (e.fault != PlantFault::kDriveTimeout) continue;
      EXPECT_BUDGET(EXPECT_NE(e.detail.find("host's link thread stalled"), std::string::npos)
                    << e.detail);
    }
    std::printf("[ timing   ] held after a host stall of %.0f ms: %s\n", s.drive_host_stall_max_ms,
                rig.Why().c_str());
    return;  // the counts below need the whole run
  }
  // The oldest drive state stayed under the limit: late replies were waited out, in budget.
  EXPECT_LT(s.drive_max_state_age_ms, rig.model().drives.stale_limit * 1e3);
  EXPECT_GE(rig.emu().epos().delayed_replies(), static_cast<uint64_t>(2 * seconds));
  // Delays beyond the 20 ms reply timeout were seen as late (or lost), waited out and the step
  // sent again, not held on.
  EXPECT_GE(s.drive_late_replies + s.drive_lost_replies, static_cast<uint64_t>(seconds));
  EXPECT_GT(s.drive_retried_exchanges + s.drive_missed_exchanges, 0u);
  // No reply was taken for another request's: at rest, the measured tendons are the
  // emulator's (a status word or a write's reply read as a position would be metres off).
  rig.emu().SetFault(EmulatorFault::kReplyJitter, false);
  rig.Rest(0.3);
  PlantReading r;
  rig.plant().Read(&r);
  const Vec3 truth = rig.emu().arm().Sample().tendons;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.q[TendonIndex(0, j)], truth[j], 1e-4) << j;
  std::printf(
      "[ timing   ] reply-jitter %.0f s: %llu delayed by the emulator, %llu late and %llu lost "
      "drive replies, %llu steps retried, %llu exchanges skipped, oldest drive state %.1f ms "
      "(stale_limit %.0f ms), %llu host stalls (longest %.0f ms), %llu late tracker replies\n",
      seconds, static_cast<unsigned long long>(rig.emu().epos().delayed_replies()),
      static_cast<unsigned long long>(s.drive_late_replies),
      static_cast<unsigned long long>(s.drive_lost_replies),
      static_cast<unsigned long long>(s.drive_retried_exchanges),
      static_cast<unsigned long long>(s.drive_missed_exchanges), s.drive_max_state_age_ms,
      rig.model().drives.stale_limit * 1e3, static_cast<unsigned long long>(s.drive_host_stalls),
      s.drive_host_stall_max_ms, static_cast<unsigned long long>(s.tracker_late_replies));
}

TEST(DevicesTimingThreaded, ReplyJitterAloneNeverHolds) { ReplyJitterAloneNeverHolds(4.0); }

// The 60 s run of docs/DEVICES.md, Timing, as a measurement: --gtest_also_run_disabled_tests
// --gtest_filter='*ReplyJitterAloneNeverHoldsMinute'.
TEST(DevicesTimingThreaded, DISABLED_ReplyJitterAloneNeverHoldsMinute) {
  ReplyJitterAloneNeverHolds(60.0);
}

// 60 ms of a dead drive line: HOLD within 100 ms of the last good reply, and every drive at
// zero velocity once the line is back (the quick stops land then).
TEST(DevicesTimingThreaded, SilenceOf60msHoldsWithin100msAndStopsEveryDrive) {
  TimedRig rig;
  std::string error;
  ASSERT_TRUE(rig.Start(&error)) << error;
  rig.Swing(0.3);
  ASSERT_FALSE(rig.plant().held()) << rig.Why();
  rig.emu().SetFault(EmulatorFault::kMotorSilence, true);
  // Every good reply came before this (no reply crosses a dead line).
  const double last_good_bound = rig.plant().Now();
  rig.Swing(0.06);
  rig.emu().SetFault(EmulatorFault::kMotorSilence, false);
  rig.Swing(0.2);
  ASSERT_TRUE(rig.plant().held()) << "no HOLD after 60 ms of silence";
  const auto events = rig.plant().events();
  ASSERT_FALSE(events.empty());
  const devices::PlantEvent& e = events.front();
  EXPECT_EQ(e.fault, PlantFault::kDriveTimeout) << e.detail;
  ASSERT_GE(e.hold_at_s, 0.0) << e.detail;
  EXPECT_BUDGET(EXPECT_LE(e.hold_at_s - last_good_bound, 0.1) << e.detail);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.emu().epos().applied_rpm(i), 0.0) << "drive " << i;
  const Vec3 l = rig.emu().arm().Sample().tendons;
  rig.Swing(0.15);
  EXPECT_LT((rig.emu().arm().Sample().tendons - l).norm(), 2e-5);
  std::printf(
      "[ timing   ] motor-silence 60 ms -> %s detected %.1f ms, zero velocity commanded %.1f ms "
      "after the silence began: %s\n",
      PlantFaultName(e.fault), (e.detected_at_s - last_good_bound) * 1e3,
      (e.hold_at_s - last_good_bound) * 1e3, e.detail.c_str());
}

// Drive replies lost (motor-timeout) with the 50 ms reply timeout of the in-process emulators:
// the HOLD comes when the oldest drive state reaches stale_limit, not a reply timeout later (a
// retried step's wait ran 35 ms past it), and the waits after the quick stop are intended, not
// host stalls. Three injections, at whatever phase of the drive period they land.
TEST(DevicesTimingThreaded, LostRepliesHoldAtTheStaleLimitWithoutHostStalls) {
  TimedRig rig({}, 0.05);
  std::string error;
  ASSERT_TRUE(rig.Start(&error)) << error;
  const double limit = rig.model().drives.stale_limit;
  for (int i = 0; i < 3; ++i) {
    rig.Swing(0.2 + 0.013 * i);
    ASSERT_FALSE(rig.plant().held()) << rig.Why();
    // Every good reply came before this (the emulator drops all replies from here on).
    const double injected = rig.plant().Now();
    rig.emu().SetFault(EmulatorFault::kMotorTimeout, true);
    rig.Swing(0.3);
    rig.emu().SetFault(EmulatorFault::kMotorTimeout, false);
    ASSERT_TRUE(rig.plant().held()) << "no HOLD with every drive reply lost";
    devices::PlantEvent e;
    for (const devices::PlantEvent& ev : rig.plant().events()) {
      if (ev.caused_hold) e = ev;  // the latest HOLD's
    }
    EXPECT_EQ(e.fault, PlantFault::kDriveTimeout) << e.detail;
    ExpectTimelineAccountsForTheAge(e.detail);
    // From the link's own timestamps; 10 ms for the thread's wake-up.
    EXPECT_BUDGET(EXPECT_LE(e.detected_at_s - injected, limit + 0.01) << e.detail);
    const LinkStats s = rig.plant().stats();
    // Host stalls need a thread that was not scheduled: with SCHED_FIFO (granted to root) and
    // a normal build, none in this short run.
    if (s.realtime) EXPECT_BUDGET(EXPECT_EQ(s.drive_host_stalls, 0u) << s.drive_host_stall_max_ms);
    std::printf(
        "[ timing   ] motor-timeout %d: detected %.1f ms after injection (limit %.0f), "
        "%llu host stalls (longest %.0f ms): %s\n",
        i, (e.detected_at_s - injected) * 1e3, limit * 1e3,
        static_cast<unsigned long long>(s.drive_host_stalls), s.drive_host_stall_max_ms,
        e.detail.c_str());
    bool rearmed = false;
    for (int k = 0; k < 40 && !rearmed; ++k) {
      rearmed = RearmAndWait(rig.plant(), &error);
      if (!rearmed) rig.Rest(0.05);
    }
    ASSERT_TRUE(rearmed) << error;
  }
}

// A 30 ms burst is shorter than the budget: counted, not held.
TEST(DevicesTimingThreaded, SilenceOf30msIsCountedNotHeld) {
  TimedRig rig;
  std::string error;
  ASSERT_TRUE(rig.Start(&error)) << error;
  rig.Swing(0.3);
  rig.emu().SetFault(EmulatorFault::kMotorSilence, true);
  rig.Swing(0.03);
  rig.emu().SetFault(EmulatorFault::kMotorSilence, false);
  rig.Swing(0.3);
  EXPECT_BUDGET(EXPECT_FALSE(rig.plant().held()) << rig.Why());
  EXPECT_GT(rig.plant().stats().drive_lost_replies, 0u);
}

// A drive line pulled in the middle of a motion, for good (docs/DEVICES.md, Decisions: the
// position-limit window): the host's quick stops cannot reach the drives, and their 0x6007
// watchdog is switched off here, so only the software position limit the host moved ahead of
// each drive stops it. Every drive comes to rest within 0.5 mm of tendon travel after the last
// request it heard, in fault 0x8A82. At three phases of the drive period.
TEST(DevicesTimingThreaded, PulledLineStopsEveryDriveWithinHalfAMillimetre) {
  for (int i = 0; i < 3; ++i) {
    emulator::PrototypeEmulatorOptions eo;
    eo.epos.link_watchdog_s = 1e9;
    TimedRig rig(eo);
    std::string error;
    ASSERT_TRUE(rig.Start(&error)) << error;
    rig.Swing(0.3 + 0.011 * i);
    ASSERT_FALSE(rig.plant().held()) << rig.Why();
    std::array<double, 3> rpm{};
    for (int j = 0; j < 3; ++j) rpm[j] = rig.emu().epos().applied_rpm(j);
    rig.emu().SetFault(EmulatorFault::kMotorSilence, true);
    rig.Swing(0.5);
    const Vec3 heard = rig.emu().epos().tendons_at_last_request();
    const Vec3 after = rig.emu().arm().Sample().tendons;
    rig.Swing(0.1);
    const Vec3 later = rig.emu().arm().Sample().tendons;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NE(rpm[j], 0.0) << "drive " << j << " was not moving when the line was pulled";
      EXPECT_LE(std::abs(after[j] - heard[j]), 5e-4) << "drive " << j;
      EXPECT_NEAR(later[j], after[j], 1e-6) << "drive " << j << " still moving";
      EXPECT_EQ(rig.emu().epos().error_code(j), devices::kSoftwarePositionLimitError) << j;
    }
    std::printf(
        "[ timing   ] pulled line %d: setpoints %.0f %.0f %.0f rpm, travel after the last request "
        "%.3f %.3f %.3f mm\n",
        i, rpm[0], rpm[1], rpm[2], std::abs(after[0] - heard[0]) * 1e3,
        std::abs(after[1] - heard[1]) * 1e3, std::abs(after[2] - heard[2]) * 1e3);
  }
}

}  // namespace
}  // namespace tendril
