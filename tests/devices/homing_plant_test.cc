// Homing from the tracker on the prototype plant over the emulators' ptys (docs/DEVICES.md,
// Decisions: Homing): the emulated arm powers up somewhere the scenario does not say, encoders at
// 0; Start fits the tendons to the tracked tip pose, a pose the model cannot reach is refused
// with the reason, at_tip targets start at the measured tip, and Rearm homes again. Threaded
// (emulator and link threads): the suite name says so.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/loop/simulation.h"
#include "core/world/scenario.h"
#include "devices/emulator/prototype_emulator.h"
#include "devices/prototype_plant.h"
#include "tests/devices/rearm_wait.h"

namespace tendril {
namespace {

struct Rig {
  Rig(const RobotModel& emulated, const RobotModel& believed, const Vec3& arm_at,
      const Vec3& home) {
    emulator::PrototypeEmulatorOptions eo;
    eo.initial_tendons = arm_at;
    emu = std::make_unique<emulator::PrototypeEmulator>(emulated, eo);
    std::string error;
    EXPECT_TRUE(emu->Start(&error)) << error;
    devices::PrototypePlantOptions o;
    o.tracker_path = emu->tracker_path();
    o.motors_path = emu->motors_path();
    o.reply_timeout_floor = 0.05;  // docs/DEVICES.md, Decisions: Reply timeout
    o.drives.home_lengths = home;
    plant = std::make_unique<devices::PrototypePlant>(believed, o);
  }
  Vec3 Tendons() {
    PlantReading r;
    plant->Read(&r);
    return r.q.segment<3>(TendonIndex(0, 0));
  }
  std::unique_ptr<emulator::PrototypeEmulator> emu;
  std::unique_ptr<devices::PrototypePlant> plant;
};

Vec3 FileTendons(const Scenario& sc) { return sc.initial_q.segment<3>(TendonIndex(0, 0)); }

TEST(HomingPlantThreaded, MisHomedStartsAreHomedFromTheTrackedTip) {
  const Scenario sc = LoadScenario("e-prototype-line");
  const RobotModel& m = sc.robot;
  const double L = m.segments[0].normal_length;
  const Vec3 straight(L, L, L), bent = FileTendons(sc);
  ASSERT_GT((bent - straight).norm(), 0.002);
  struct Case {
    const char* name;
    Vec3 arm, home;
  };
  for (const Case& c : {Case{"arm straight, file bent", straight, bent},
                        Case{"arm bent, file straight", bent, straight}}) {
    SCOPED_TRACE(c.name);
    Rig rig(m, m, c.arm, c.home);
    std::string error;
    ASSERT_TRUE(rig.plant->Start(&error)) << error;
    const HomingResult h = rig.plant->last_homing();
    ASSERT_TRUE(h.ok) << h.reason;
    EXPECT_GT(h.prior_tip_error, 0.02);  // the file's belief was centimetres off
    // Homed: the tendons are the arm's, and the model's tip is the true tip within 2 mm.
    PlantReading r;
    rig.plant->Read(&r);
    const Vec3 true_tip = rig.emu->arm().Sample().tip;
    EXPECT_LT((TipPosition(m, r.q) - true_tip).norm(), 0.002);
    EXPECT_LT((r.q.segment<3>(TendonIndex(0, 0)) - c.arm).cwiseAbs().maxCoeff(), 2e-4);
    std::printf(
        "[ homing   ] %-24s: prior tip %.1f mm off, homed tip %.3f mm off, tendons %.4f "
        "mm\n",
        c.name, h.prior_tip_error * 1e3, (TipPosition(m, r.q) - true_tip).norm() * 1e3,
        (r.q.segment<3>(TendonIndex(0, 0)) - c.arm).cwiseAbs().maxCoeff() * 1e3);
    rig.plant->Stop();
  }
}

TEST(HomingPlantThreaded, AnEmulatedArmThatIsNotTheModelIsHomedOnItsTrueTip) {
  // The emulated arm moves like the realistic plant (prototype-realistic: stretch, slack, play,
  // sag); the plant's robot file is the same arm, so homing fits constant curvature to a sagging
  // tip: accepted, and the model's tip lands on the true one.
  const Scenario sc = LoadScenario("e-prototype-line");
  const RobotModel real = LoadRobotModel("prototype-realistic");
  const double L = real.segments[0].normal_length;
  const Vec3 bent = FileTendons(sc);
  Rig rig(real, real, bent, Vec3(L, L, L));
  const emulator::ArmTruth truth = rig.emu->arm().Sample();
  VecQ motor_q = real.NeutralQ();
  motor_q.segment<3>(TendonIndex(0, 0)) = truth.tendons;
  const double sag = (TipPosition(real, motor_q) - truth.tip).norm();
  EXPECT_GT(sag, 0.0005) << "the emulated arm is constant-curvature";
  std::string error;
  ASSERT_TRUE(rig.plant->Start(&error)) << error;
  PlantReading r;
  rig.plant->Read(&r);
  const double homed = (TipPosition(real, r.q) - rig.emu->arm().Sample().tip).norm();
  EXPECT_LT(homed, 0.002);
  std::printf(
      "[ homing   ] realistic emulated arm: CC tip of its motors %.2f mm off, homed %.3f "
      "mm off\n",
      sag * 1e3, homed * 1e3);
}

TEST(HomingPlantThreaded, APoseTheModelCannotReachIsRefusedWithTheReason) {
  const RobotModel m = LoadRobotModel("prototype");
  // The plant believes the tracker 3 cm off where it is (a wrong registration): the tracked
  // tip, seen 3 cm sideways with the arm's axis, is no pose of the arm.
  RobotModel wrong = m;
  wrong.tracker.tracker_to_base.translation() += Vec3(0.03, 0, 0);
  const double L = m.segments[0].normal_length;
  Rig rig(m, wrong, Vec3(L, L, L), Vec3(L, L, L));
  std::string error;
  EXPECT_FALSE(rig.plant->Start(&error));
  EXPECT_NE(error.find("homing from the tracker at start refused"), std::string::npos) << error;
  EXPECT_NE(error.find("mm"), std::string::npos) << error;
  EXPECT_FALSE(rig.plant->last_homing().ok);
  std::printf("[ refused  ] %s\n", error.c_str());
}

TEST(HomingPlantThreaded, AtTipTargetsUseTheMeasuredTipAndRearmHomesAgain) {
  const Scenario sc = LoadScenario("e-prototype-line");
  const double L = sc.robot.segments[0].normal_length;
  Rig rig(sc.robot, sc.robot, Vec3(L, L, L), FileTendons(sc));
  Simulation sim(sc, std::move(rig.plant));
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  const Vec3 true_tip = rig.emu->arm().Sample().tip;
  ASSERT_GT((sc.target.position - true_tip).norm(), 0.02);
  EXPECT_LT((sim.target() - true_tip).norm(), 0.001);

  // A re-arm after a HOLD homes again from the tracker: the model's tip is still the true tip.
  auto& plant = static_cast<devices::PrototypePlant&>(sim.plant());
  plant.EStop();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  bool rearmed = false;
  for (int i = 0; i < 40 && !rearmed; ++i) {
    rearmed = RearmAndWait(plant, &error);
    if (!rearmed) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(rearmed) << error;
  PlantReading r;
  plant.Read(&r);
  EXPECT_LT((TipPosition(sc.robot, r.q) - rig.emu->arm().Sample().tip).norm(), 0.002);
  sim.Stop();
}

}  // namespace
}  // namespace tendril
