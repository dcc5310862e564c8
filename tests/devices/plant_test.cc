// PrototypePlant against the emulated prototype, fault by fault (docs/DEVICES.md, Fault table):
// detection within 100 ms, HOLD reached, no motion after HOLD even though the planner keeps
// commanding, no resume when the fault clears, recovery only after Rearm(). The measured times
// are printed. Threaded: emulator and plant threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "devices/emulator/prototype_emulator.h"
#include "devices/prototype_plant.h"
#include "tests/devices/rearm_wait.h"
#include "tests/devices/wall_clock.h"

namespace tendril {
namespace {

using devices::PlantEvent;
using devices::PrototypePlant;
using emulator::EmulatorFault;

// The emulators share two CI cores with everything else: allow 50 ms drive replies (a real
// EPOS4 answers in about 1 ms; the robot file's 20 ms is meant for it).
RobotModel TestModel(RobotModel m) {
  m.drives.reply_timeout = 0.05;
  return m;
}

class Rig {
 public:
  explicit Rig(RobotModel model) : model_(TestModel(std::move(model))) {}
  void Start() {
    emu_ = std::make_unique<emulator::PrototypeEmulator>(model_);
    std::string error;
    ASSERT_TRUE(emu_->Start(&error)) << error;
    devices::PrototypePlantOptions o;
    o.tracker_path = emu_->tracker_path();
    o.motors_path = emu_->motors_path();
    plant_ = std::make_unique<PrototypePlant>(model_, o);
    ASSERT_TRUE(plant_->Start(&error)) << error;
  }
  // Tendon velocities as a full qdot.
  VecQ Qdot(double a, double b, double c) const {
    VecQ q = VecQ::Zero(model_.dof());
    q[TendonIndex(0, 0)] = a;
    q[TendonIndex(0, 1)] = b;
    q[TendonIndex(0, 2)] = c;
    return q;
  }
  VecQ Motion() const { return Qdot(0.006, -0.003, -0.003); }
  // A naive 1 kHz loop that keeps commanding `qdot` whatever the plant says.
  // Returns the seconds it took (at least `seconds`; more when the machine is loaded).
  double Loop(double seconds, const VecQ& qdot) {
    const auto start = std::chrono::steady_clock::now();
    const auto until = start + std::chrono::duration<double>(seconds);
    PlantReading r;
    while (std::chrono::steady_clock::now() < until) {
      plant_->Read(&r);
      plant_->Command(qdot, 0.001);
      std::this_thread::sleep_for(std::chrono::microseconds(1000));
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  Vec3 Tendons() { return emu_->arm().Sample().tendons; }
  // Commands Motion() for 150 ms, then on until tendon 1 has travelled more than `travel` [m]
  // (at 6 mm/s well within the 150 ms; up to a second, for the drives' enable and profile ramp on
  // a loaded machine) or the plant holds; returns the travel [m].
  double MoveBy(double travel) {
    const double l0 = Tendons()[0];
    const auto by = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    Loop(0.15, Motion());
    while (Tendons()[0] - l0 <= travel && std::chrono::steady_clock::now() < by &&
           !plant_->held()) {
      Loop(0.05, Motion());
    }
    return Tendons()[0] - l0;
  }
  const PlantEvent* HoldEvent() {
    events_ = plant_->events();
    for (const auto& e : events_) {
      if (e.caused_hold) return &e;
    }
    return nullptr;
  }
  PrototypePlant& plant() { return *plant_; }
  // What held the plant, for failure messages.
  std::string Why() {
    std::string out;
    for (const auto& e : plant_->events())
      out += std::string(PlantFaultName(e.fault)) + ": " + e.detail + "; ";
    return out;
  }
  emulator::PrototypeEmulator& emu() { return *emu_; }
  const RobotModel& model() const { return model_; }

 private:
  RobotModel model_;
  std::unique_ptr<emulator::PrototypeEmulator> emu_;
  std::unique_ptr<PrototypePlant> plant_;
  std::vector<PlantEvent> events_;
};

struct FaultCase {
  EmulatorFault fault;
  PlantFault expected;
};

class DevicesPlantThreaded : public ::testing::TestWithParam<FaultCase> {};

TEST_P(DevicesPlantThreaded, FaultHoldsAndOnlyRearmResumes) {
  const FaultCase fc = GetParam();
  Rig rig(LoadRobotModel("prototype"));
  rig.Start();
  if (HasFatalFailure()) return;
  // Moving normally.
  const double moved = rig.MoveBy(0.0003);
  ASSERT_FALSE(rig.plant().held()) << rig.plant().events().front().detail;
  ASSERT_GT(moved, 0.0003);

  // Inject while the planner keeps commanding motion.
  const double injected = rig.plant().Now();
  rig.emu().SetFault(fc.fault, true);
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (!rig.plant().held() && std::chrono::steady_clock::now() < until)
    rig.Loop(0.002, rig.Motion());
  ASSERT_TRUE(rig.plant().held()) << "no HOLD for " << EmulatorFaultName(fc.fault);
  rig.Loop(0.12, rig.Motion());  // the HOLD ramp (10 mm/s at 0.2 m/s^2 = 50 ms)
  const PlantEvent* e = rig.HoldEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->fault, fc.expected) << e->detail;
  // The budget runs from the last good input: a frame already on the line when the fault was
  // set arrives good, and the link's silence starts after it.
  const double reference = std::max(injected, e->last_good_s);
  EXPECT_LE(reference - injected, 0.05) << "the last good frame came long after the injection";
  const double detect_ms = (e->detected_at_s - reference) * 1000;
  const double hold_ms = (e->hold_at_s - e->detected_at_s) * 1000;
  EXPECT_BUDGET(EXPECT_LE(detect_ms, 100.0) << e->detail);
  EXPECT_GE(e->hold_at_s, 0.0);
  // Zero velocity acknowledged by every drive soon after the HOLD: it sends zero to all three
  // at once and the drives' profile deceleration ramps (docs/DEVICES.md, Fault table), about
  // 10 ms of bus writes; the setpoint ramp on the host it replaced took 16-52 ms. Detection and
  // this together stay inside the fault table's 100 ms (printed; the margin is a few ms for the
  // stale frames, too little to assert on a shared machine).
  std::printf("[ timing   ] %s: detected %.1f ms, zero velocity at every drive %.1f ms after it\n",
              EmulatorFaultName(fc.fault), detect_ms, hold_ms);
  EXPECT_BUDGET(EXPECT_LE(hold_ms, 35.0) << e->detail);

  // No motion after HOLD, though the planner still asks for it. Also when the drives stopped
  // answering: their quick stops go out at once (each reply awaited 5 ms, not a full timeout),
  // so none coasts while the host waits for the others.
  const double allowed = 2e-5;
  const Vec3 held_at = rig.Tendons();
  rig.Loop(0.15, rig.Motion());
  const double after_hold = (rig.Tendons() - held_at).norm();
  EXPECT_LT(after_hold, allowed);

  // The fault goes away: still no motion until the operator re-arms.
  rig.emu().SetFault(fc.fault, false);
  rig.Loop(0.15, rig.Motion());
  EXPECT_TRUE(rig.plant().held()) << rig.Why();
  EXPECT_LT((rig.Tendons() - held_at).norm(), allowed + 2e-5);

  std::string error;
  bool rearmed = false;
  for (int i = 0; i < 40 && !rearmed; ++i) {
    rearmed = RearmAndWait(rig.plant(), &error);
    if (!rearmed) rig.Loop(0.05, rig.Qdot(0, 0, 0));
  }
  ASSERT_TRUE(rearmed) << error;
  const double moved_again = rig.MoveBy(0.0003);
  EXPECT_FALSE(rig.plant().held()) << rig.Why();
  EXPECT_GT(moved_again, 0.0003);
  std::printf(
      "[ fault    ] %-22s -> %-15s detected %5.1f ms after injection, HOLD %5.1f ms "
      "later, motion after HOLD %.1e m: %s\n",
      EmulatorFaultName(fc.fault), PlantFaultName(e->fault), detect_ms, hold_ms, after_hold,
      e->detail.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    Faults, DevicesPlantThreaded,
    ::testing::Values(FaultCase{EmulatorFault::kTrackerUnplug, PlantFault::kTrackerLost},
                      FaultCase{EmulatorFault::kCrcErrors, PlantFault::kTrackerInvalid},
                      FaultCase{EmulatorFault::kStaleFrames, PlantFault::kTrackerStale},
                      FaultCase{EmulatorFault::kTrackerErrorReply, PlantFault::kTrackerInvalid},
                      FaultCase{EmulatorFault::kObstacleCoilMissing, PlantFault::kTrackerInvalid},
                      FaultCase{EmulatorFault::kMotorTimeout, PlantFault::kDriveTimeout},
                      FaultCase{EmulatorFault::kDriveFault, PlantFault::kDriveFault}),
    [](const ::testing::TestParamInfo<FaultCase>& i) {
      std::string n = EmulatorFaultName(i.param.fault);
      for (char& c : n) c = c == '-' ? '_' : c;
      return n;
    });

// The link's latency, as the Plant panel shows it: every drive period exchanges setpoints,
// encoders and statuswords of the three drives, and the newest tracker pose is recent.
TEST(DevicesPlantLatencyThreaded, ReportsDriveExchangeAndPoseAge) {
  Rig rig(LoadRobotModel("prototype"));
  rig.Start();
  rig.Loop(0.5, rig.Motion());
  const LinkStats s = rig.plant().stats();
  EXPECT_GT(s.motor_commands, 0u);
  EXPECT_GT(s.drive_exchange_ms, 0.0);
  // Nine transactions, each within the reply timeout.
  EXPECT_LT(s.drive_exchange_ms, 9 * rig.model().drives.reply_timeout * 1e3);
  EXPECT_GE(s.drive_exchange_max_ms, s.drive_exchange_ms);
  ASSERT_GE(s.tracker_age_ms, 0.0) << "no tracker pose after 0.5 s";
  // Within a few tracker periods (40 Hz) even on a loaded machine.
  EXPECT_LT(s.tracker_age_ms, 250.0);
  std::printf("drive exchange %.2f ms (max %.2f), tracker pose age %.1f ms\n", s.drive_exchange_ms,
              s.drive_exchange_max_ms, s.tracker_age_ms);
}

TEST(DevicesPlantSafetyThreaded, NonFiniteCommandNeverReachesADrive) {
  Rig rig(LoadRobotModel("prototype"));
  rig.Start();
  if (HasFatalFailure()) return;
  const Vec3 l0 = rig.Tendons();
  const PlantStatus s = rig.plant().Command(rig.Qdot(std::nan(""), 0, 0), 0.001);
  EXPECT_EQ(s.fault, PlantFault::kBadCommand);
  rig.Loop(0.1, rig.Qdot(0.005, std::numeric_limits<double>::infinity(), 0));
  EXPECT_LT((rig.Tendons() - l0).norm(), 1e-6);
  EXPECT_TRUE(rig.plant().held()) << rig.Why();
}

TEST(DevicesPlantSafetyThreaded, TenfoldVelocityIsClampedAndSlewLimited) {
  Rig rig(LoadRobotModel("prototype"));
  rig.Start();
  if (HasFatalFailure()) return;
  // The position-limit window's cap (docs/DEVICES.md, Decisions), below limits.tendon_speed.
  const double vmax = devices::WindowSpeedCap(rig.model(), {});
  EXPECT_LT(vmax, rig.model().limits.tendon_speed);
  const Vec3 l0 = rig.Tendons();
  const double t1 = rig.Loop(0.02, rig.Qdot(10 * vmax, 0, 0));
  // After 20 ms the slew limit (0.2 m/s^2) allows at most 4 mm/s: 0.04 mm (twice, for margin).
  const Vec3 l1 = rig.Tendons();
  const double t2 = rig.Loop(0.3, rig.Qdot(10 * vmax, 0, 0));
  const Vec3 l2 = rig.Tendons();
  EXPECT_LT(l1[0] - l0[0], 0.2 * t1 * t1);
  EXPECT_LE((l2[0] - l1[0]) / t2, vmax * 1.05);
  EXPECT_GT((l2[0] - l1[0]) / t2, vmax * 0.6);
  EXPECT_FALSE(rig.plant().held()) << rig.Why();
}

TEST(DevicesPlantSafetyThreaded, TendonLimitBlocksMotionIntoItAllowsAway) {
  RobotModel m = LoadRobotModel("prototype");
  m.segments[0].max_strain = 0.02;  // limit 2.4 mm from the straight arm
  Rig rig(m);
  rig.Start();
  if (HasFatalFailure()) return;
  const double lmin = m.segments[0].MinLength();
  // At the window's speed cap (about 3.4 mm/s) the limit is 0.7 s away.
  rig.Loop(1.2, rig.Qdot(-0.01, 0.005, 0.005));
  const double stopped = rig.Tendons()[0];
  EXPECT_GT(stopped, lmin - 0.0005) << rig.Why();
  EXPECT_LT(stopped, lmin + 0.0005);
  rig.Loop(0.2, rig.Qdot(-0.01, 0.0, 0.0));
  EXPECT_NEAR(rig.Tendons()[0], stopped, 1e-4);  // still blocked
  rig.Loop(0.4, rig.Qdot(0.01, 0.0, 0.0));
  EXPECT_GT(rig.Tendons()[0], stopped + 0.0008);  // away from the limit is allowed
  EXPECT_FALSE(rig.plant().held()) << rig.Why();
}

TEST(DevicesPlantSafetyThreaded, PlannerStallRampsToZero) {
  Rig rig(LoadRobotModel("prototype"));
  rig.Start();
  if (HasFatalFailure()) return;
  rig.Loop(0.15, rig.Motion());
  const double stall_start = rig.plant().Now();
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // planner silent
  const auto events = rig.plant().events();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].fault, PlantFault::kBadCommand) << events[0].detail;
  // 100 ms without a command, found at the end of the drive period then running: a paced line
  // takes about 31 ms for three moving drives, each with its position-limit window write
  // (docs/DEVICES.md, Timing).
  EXPECT_BUDGET(EXPECT_LE(events[0].detected_at_s - stall_start, 0.145));
  const Vec3 l = rig.Tendons();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_LT((rig.Tendons() - l).norm(), 2e-5);
  std::printf("[ fault    ] planner-stall          -> detected %5.1f ms after the last command\n",
              (events[0].detected_at_s - stall_start) * 1000);
}

TEST(DevicesPlantSafetyThreaded, EStopQuickStopsAndLatches) {
  Rig rig(LoadRobotModel("prototype"));
  rig.Start();
  if (HasFatalFailure()) return;
  rig.Loop(0.15, rig.Motion());
  rig.plant().EStop();
  rig.Loop(0.1, rig.Motion());
  const Vec3 l = rig.Tendons();
  rig.Loop(0.15, rig.Motion());
  EXPECT_LT((rig.Tendons() - l).norm(), 2e-5);
  EXPECT_TRUE(rig.plant().held()) << rig.Why();
  std::string error;
  ASSERT_TRUE(RearmAndWait(rig.plant(), &error)) << error;
  EXPECT_GT(rig.MoveBy(0.0003), 0.0003);
}

}  // namespace
}  // namespace tendril
