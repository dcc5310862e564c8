#include "core/loop/plant.h"

namespace tendril {

const char* PlantFaultName(PlantFault f) {
  switch (f) {
    case PlantFault::kNone:
      return "none";
    case PlantFault::kTrackerLost:
      return "tracker-lost";
    case PlantFault::kTrackerInvalid:
      return "tracker-invalid";
    case PlantFault::kTrackerStale:
      return "tracker-stale";
    case PlantFault::kDriveTimeout:
      return "drive-timeout";
    case PlantFault::kDriveFault:
      return "drive-fault";
    case PlantFault::kBadCommand:
      return "bad-command";
    case PlantFault::kLimit:
      return "limit";
  }
  return "unknown";
}

}  // namespace tendril
