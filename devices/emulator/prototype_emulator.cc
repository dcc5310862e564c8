#include "devices/emulator/prototype_emulator.h"

namespace tendril::emulator {

PrototypeEmulator::PrototypeEmulator(const RobotModel& model, PrototypeEmulatorOptions options) {
  const double L = model.segments.at(0).normal_length;
  const Vec3 initial =
      options.initial_tendons.isZero(0.0) ? Vec3(L, L, L) : options.initial_tendons;
  arm_ = std::make_unique<PhysicalArm>(model, initial);
  arm_->SetObstacle(options.obstacle);
  options.epos.node_ids = model.drives.node_ids;
  aurora_ = std::make_unique<AuroraEmulator>(arm_.get(), options.aurora);
  epos_ = std::make_unique<Epos4Emulator>(arm_.get(), options.epos);
}

PrototypeEmulator::~PrototypeEmulator() { Stop(); }

bool PrototypeEmulator::Start(std::string* error) {
  return aurora_->Start(error) && epos_->Start(error);
}

void PrototypeEmulator::Stop() {
  aurora_->Stop();
  epos_->Stop();
}

void PrototypeEmulator::SetFault(EmulatorFault fault, bool on) {
  switch (fault) {
    case EmulatorFault::kTrackerUnplug:
      aurora_->SetUnplugged(on);
      break;
    case EmulatorFault::kCrcErrors:
      aurora_->SetCrcErrors(on);
      break;
    case EmulatorFault::kStaleFrames:
      aurora_->SetStaleFrames(on);
      break;
    case EmulatorFault::kTrackerErrorReply:
      aurora_->SetErrorReply(on);
      break;
    case EmulatorFault::kObstacleCoilMissing:
      aurora_->SetObstacleMissing(on);
      break;
    case EmulatorFault::kMotorTimeout:
      epos_->SetSilent(on);
      break;
    case EmulatorFault::kDriveFault:
      if (on) epos_->InjectFault(1, 0x8611);
      break;
    case EmulatorFault::kReplyJitter:
      aurora_->SetJitter(on);
      epos_->SetJitter(on);
      break;
    case EmulatorFault::kMotorSilence:
      epos_->SetLineSilent(on);
      break;
    case EmulatorFault::kCount:
      break;
  }
}

}  // namespace tendril::emulator
