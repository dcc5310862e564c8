// Faults the device emulators can be told to produce (docs/DEVICES.md, Fault table).
#pragma once

#include <string>

namespace tendril::emulator {

enum class EmulatorFault {
  kTrackerUnplug,        // tracker goes silent: input dropped, no replies
  kCrcErrors,            // every BX reply carries a wrong body CRC
  kStaleFrames,          // frame counter and pose stop changing
  kTrackerErrorReply,    // BX answered with ERROR0C; the tracker leaves tracking mode
  kObstacleCoilMissing,  // obstacle coil reported MISSING
  kMotorTimeout,         // drives act on requests but their replies are lost
  kDriveFault,           // drive 2 latches a fault (following error 0x8611) and stops
  kReplyJitter,          // both devices: some replies 20-40 ms late (docs/DEVICES.md, Timing)
  kMotorSilence,         // the drive line goes dead both ways: requests unheard, no replies
  kCount,
};

const char* EmulatorFaultName(EmulatorFault f);
// Parses a name as printed by EmulatorFaultName; false if unknown.
bool ParseEmulatorFault(const std::string& name, EmulatorFault* f);

}  // namespace tendril::emulator
