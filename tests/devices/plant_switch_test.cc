// Switching plants mid-session (docs/ARCHITECTURE.md, Threads): simulated -> emulated prototype
// over its serial links -> simulated, only from rest, with the new plant's state read back and
// motion resumed only after re-arming. Threaded (emulator and link threads): the suite name says
// so.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/loop/simulated_plant.h"
#include "core/loop/simulation.h"
#include "devices/emulator/prototype_emulator.h"
#include "devices/prototype_plant.h"

namespace tendril {
namespace {

// Runs `seconds` of cycles paced at dt (device plants run in real time).
void RunFor(Simulation* sim, double seconds) {
  const double dt = sim->scenario().sim.dt;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    sim->Step();
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(dt));
    std::this_thread::sleep_until(next);
  }
}

// HOLD and wait until the ramp has brought every velocity to zero.
void HoldUntilAtRest(Simulation* sim) {
  sim->Hold(HoldCause::kOperatorHold, "stop before switching plants");
  for (int i = 0; i < 2000 && sim->commanded_qdot().cwiseAbs().maxCoeff() > 0; ++i) sim->Step();
  ASSERT_EQ(sim->commanded_qdot().cwiseAbs().maxCoeff(), 0.0);
}

TEST(PlantSwitchThreaded, SimToEmulatorAndBackOnlyFromRest) {
  Scenario sc = LoadScenario("e-prototype-line");
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  for (int i = 0; i < 1000; ++i) sim.Step();
  ASSERT_GT(sim.commanded_qdot().norm(), 0);

  emulator::PrototypeEmulator emu(sc.robot);
  ASSERT_TRUE(emu.Start(&error)) << error;
  auto make_prototype = [&] {
    devices::PrototypePlantOptions o;
    o.tracker_path = emu.tracker_path();
    o.motors_path = emu.motors_path();
    // In-process emulators on shared cores (docs/DEVICES.md, Decisions: Reply timeout).
    o.reply_timeout_floor = 0.05;
    return std::make_unique<devices::PrototypePlant>(sim.robot(), o);
  };

  // Refused while the arm moves; the simulated plant keeps running.
  EXPECT_FALSE(sim.SwitchPlant(make_prototype(), &error));
  EXPECT_NE(error.find("moving"), std::string::npos) << error;
  EXPECT_STREQ(sim.plant().Name(), "sim");

  HoldUntilAtRest(&sim);
  ASSERT_TRUE(sim.SwitchPlant(make_prototype(), &error)) << error;
  EXPECT_STRNE(sim.plant().Name(), "sim");
  EXPECT_TRUE(sim.holding());  // stopped until the operator re-arms
  // The state now comes from the devices: the emulated arm starts straight (neutral tendons).
  const double L = sc.robot.segments[0].normal_length;
  EXPECT_NEAR(sim.reading().q[TendonIndex(0, 0)], L, 2e-4);

  // Nothing moves before re-arming...
  const Vec3 before = emu.arm().Sample().tendons;
  RunFor(&sim, 0.3);
  EXPECT_LT((emu.arm().Sample().tendons - before).norm(), 1e-6);
  // ...and after it the planner drives the real links.
  sim.Rearm();
  RunFor(&sim, 1.0);
  EXPECT_GT((emu.arm().Sample().tendons - before).norm(), 1e-4) << "no motion after re-arm";

  // Back to the simulator, from rest, which starts from where the devices were.
  HoldUntilAtRest(&sim);
  const VecQ device_q = sim.reading().q;
  ASSERT_TRUE(sim.SwitchPlant(std::make_unique<SimulatedPlant>(sim.robot(), device_q), &error))
      << error;
  EXPECT_STREQ(sim.plant().Name(), "sim");
  EXPECT_EQ(sim.plant_switches(), 2);
  emu.Stop();
}

}  // namespace
}  // namespace tendril
