// The whole emulated prototype: the physical arm, an Aurora and three EPOS4 behind two
// pseudo-terminals, and the fault switches. Used by `tendril emulate prototype`, by
// `--plant emulator` and by the tests.
#pragma once

#include <memory>
#include <string>

#include "devices/emulator/aurora_emulator.h"
#include "devices/emulator/emulator_fault.h"
#include "devices/emulator/epos4_emulator.h"
#include "devices/emulator/physical_arm.h"

namespace tendril::emulator {

struct PrototypeEmulatorOptions {
  AuroraOptions aurora;
  Epos4Options epos;
  Vec3 obstacle = Vec3(0.04, 0.0, 0.10);  // obstacle coil, world [m]
  Vec3 initial_tendons = Vec3::Zero();    // tendon lengths at power-on [m]; zero: straight
};

class PrototypeEmulator {
 public:
  // Tendons start at options.initial_tendons (default: straight), encoders at zero.
  explicit PrototypeEmulator(const RobotModel& model, PrototypeEmulatorOptions options = {});
  ~PrototypeEmulator();
  bool Start(std::string* error);
  void Stop();

  const std::string& tracker_path() const { return aurora_->path(); }
  const std::string& motors_path() const { return epos_->path(); }
  PhysicalArm& arm() { return *arm_; }
  AuroraEmulator& aurora() { return *aurora_; }
  Epos4Emulator& epos() { return *epos_; }

  // Switches a fault on or off (drive-fault latches in the drive until a fault reset).
  void SetFault(EmulatorFault fault, bool on);

 private:
  std::unique_ptr<PhysicalArm> arm_;
  std::unique_ptr<AuroraEmulator> aurora_;
  std::unique_ptr<Epos4Emulator> epos_;
};

}  // namespace tendril::emulator
