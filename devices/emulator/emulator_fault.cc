#include "devices/emulator/emulator_fault.h"

namespace tendril::emulator {

const char* EmulatorFaultName(EmulatorFault f) {
  switch (f) {
    case EmulatorFault::kTrackerUnplug:
      return "tracker-unplug";
    case EmulatorFault::kCrcErrors:
      return "crc-errors";
    case EmulatorFault::kStaleFrames:
      return "stale-frames";
    case EmulatorFault::kTrackerErrorReply:
      return "tracker-error-reply";
    case EmulatorFault::kObstacleCoilMissing:
      return "obstacle-coil-missing";
    case EmulatorFault::kMotorTimeout:
      return "motor-timeout";
    case EmulatorFault::kDriveFault:
      return "drive-fault";
    case EmulatorFault::kReplyJitter:
      return "reply-jitter";
    case EmulatorFault::kMotorSilence:
      return "motor-silence";
    case EmulatorFault::kCount:
      break;
  }
  return "unknown";
}

bool ParseEmulatorFault(const std::string& name, EmulatorFault* f) {
  for (int i = 0; i < static_cast<int>(EmulatorFault::kCount); ++i) {
    const auto e = static_cast<EmulatorFault>(i);
    if (name == EmulatorFaultName(e)) {
      *f = e;
      return true;
    }
  }
  return false;
}

}  // namespace tendril::emulator
