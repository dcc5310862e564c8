#include "core/loop/plant.h"

namespace tendril {

// Every plant fault is the hold cause of the same value (ToHoldCause).
static_assert(ToHoldCause(PlantFault::kNone) == HoldCause::kNone);
static_assert(ToHoldCause(PlantFault::kTrackerLost) == HoldCause::kTrackerLost);
static_assert(ToHoldCause(PlantFault::kTrackerInvalid) == HoldCause::kTrackerInvalid);
static_assert(ToHoldCause(PlantFault::kTrackerStale) == HoldCause::kTrackerStale);
static_assert(ToHoldCause(PlantFault::kDriveTimeout) == HoldCause::kDriveTimeout);
static_assert(ToHoldCause(PlantFault::kDriveFault) == HoldCause::kDriveFault);
static_assert(ToHoldCause(PlantFault::kBadCommand) == HoldCause::kBadCommand);
static_assert(ToHoldCause(PlantFault::kLimit) == HoldCause::kLimit);

}  // namespace tendril
