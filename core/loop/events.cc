#include "core/loop/events.h"

#include <cstddef>

#include "core/base/enum_table.h"

namespace tendril {
namespace {

constexpr int kCauses = static_cast<int>(HoldCause::kCount);
constexpr int kKinds = static_cast<int>(EventKind::kCount);

constexpr HoldCauseRow kCauseRows[kCauses] = {
    {HoldCause::kNone, "", "Held after a start: press RE-ARM (space) to move.", false},
    {HoldCause::kTrackerLost, "tracker-lost",
     "Check the Aurora's cable and power; the link reconnects by itself. Once frames arrive, "
     "press RE-ARM (space).",
     true},
    {HoldCause::kTrackerInvalid, "tracker-invalid",
     "Check that the tip and obstacle coils are plugged in and inside the field volume. Once "
     "the frames are valid, press RE-ARM (space).",
     true},
    {HoldCause::kTrackerStale, "tracker-stale",
     "The tracker's frame counter stopped: restart tracking or the Aurora. With fresh frames, "
     "press RE-ARM (space).",
     true},
    {HoldCause::kDriveTimeout, "drive-timeout",
     "The drives were quick-stopped: check the EPOS4 line (cable, power, node 1's CAN "
     "gateway). RE-ARM (space) fault-resets and re-enables them.",
     true},
    {HoldCause::kDriveFault, "drive-fault",
     "Clear the cause of the drive's error code (above). RE-ARM (space) fault-resets the "
     "drives.",
     true},
    {HoldCause::kBadCommand, "bad-command",
     "The planner's command was refused: check the parameters, then RE-ARM (space).", true},
    {HoldCause::kLimit, "limit",
     "A tendon went past its limit: check the homing and the arm, then RE-ARM (space).", true},
    {HoldCause::kPlannerNan, "planner-nan",
     "The planner gave a non-finite velocity: check the parameters, then RE-ARM (space).", true},
    {HoldCause::kModelMismatch, "model-mismatch",
     "The tracked tip and the model disagree (the estimator's limit): check the tracker's "
     "registration and the arm, then RE-ARM (space); re-arming resets the estimate.",
     true},
    {HoldCause::kOperatorHold, "operator-hold", "Press RE-ARM (space) to move again.", true},
    {HoldCause::kOverrun, "overrun",
     "The planner loop woke too late (--overrun-hold-ms): lighten the machine's load, then "
     "RE-ARM (space).",
     true},
    {HoldCause::kPlantStart, "plant-start",
     "The plant did not start: fix the devices or pick another plant below.", true},
    {HoldCause::kPlantSwitch, "plant-switch",
     "The new plant starts held: press RE-ARM (space) to move.", false},
};

constexpr EventKindRow kKindRows[kKinds] = {
    {EventKind::kFault, "fault"},
    {EventKind::kDrag, "drag"},
    {EventKind::kParam, "param"},
    {EventKind::kPlant, "plant"},
    {EventKind::kRearm, "rearm"},
    {EventKind::kLoad, "load"},
    {EventKind::kReset, "reset"},
    {EventKind::kObstacles, "obstacles"},
    {EventKind::kTarget, "target"},
    {EventKind::kPause, "pause"},
    {EventKind::kResume, "resume"},
    {EventKind::kGuide, "guide"},
    {EventKind::kRealtime, "realtime"},
    {EventKind::kRealtimeUnavailable, "realtime-unavailable"},
    {EventKind::kGuidePlan, "guide-plan"},
    {EventKind::kGuideNoPath, "guide-no-path"},
    {EventKind::kGuideStale, "guide-stale"},
    {EventKind::kRecording, "recording"},
    {EventKind::kUnknown, "unknown"},
};

// Row i is the enumerator with value i, so the tables are indexed.
static_assert(RowsInEnumOrder(kCauseRows, &HoldCauseRow::cause),
              "kCauseRows: one row per HoldCause, in enum order");
static_assert(RowsInEnumOrder(kKindRows, &EventKindRow::kind),
              "kKindRows: one row per EventKind, in enum order");

}  // namespace

const HoldCauseRow (&HoldCauseTable())[kCauses] { return kCauseRows; }

const char* HoldCauseName(HoldCause cause) {
  const int i = static_cast<int>(cause);
  return i >= 0 && i < kCauses ? kCauseRows[i].name : "unknown";
}

const char* RearmHint(HoldCause cause) {
  const int i = static_cast<int>(cause);
  return kCauseRows[i >= 0 && i < kCauses ? i : 0].hint;
}

bool ParseHoldCause(const std::string& name, HoldCause* cause) {
  for (const HoldCauseRow& r : kCauseRows) {
    if (r.cause != HoldCause::kNone && name == r.name) {
      *cause = r.cause;
      return true;
    }
  }
  return false;
}

const EventKindRow (&EventKindTable())[kKinds] { return kKindRows; }

const char* EventKindName(EventKind kind) {
  const int i = static_cast<int>(kind);
  return kKindRows[i >= 0 && i < kKinds ? i : static_cast<int>(EventKind::kUnknown)].name;
}

const char* GuideEventName(EventKind kind) {
  const char* name = EventKindName(kind);
  constexpr char kPrefix[] = "guide-";
  for (size_t i = 0; i + 1 < sizeof kPrefix; ++i) {
    if (name[i] != kPrefix[i]) return name;
  }
  return name + sizeof kPrefix - 1;
}

bool ParseEventKind(const std::string& name, EventKind* kind) {
  for (const EventKindRow& r : kKindRows) {
    if (r.kind != EventKind::kUnknown && name == r.name) {
      *kind = r.kind;
      return true;
    }
  }
  *kind = EventKind::kUnknown;
  return false;
}

const char* LoggedEvent::name() const {
  return kind == EventKind::kFault ? HoldCauseName(cause) : EventKindName(kind);
}

}  // namespace tendril
