// Why the loop holds and what happened in a run, as types (docs/ARCHITECTURE.md, Causes and
// events). `HoldCause` is what latched a HOLD: a plant fault, a planner fault, the operator, the
// worker's loop, a plant that did not start, or a plant switch. `EventKind` is what a run logs
// and a recording keeps: faults, the operator's actions, the guide's plans. Each has one table
// (events.cc) with the name written to files, JSON and the UI, so a new cause or event is one
// enumerator and one row; names are matched only where text comes in (ParseHoldCause,
// ParseEventKind).
#pragma once

#include <cstdint>
#include <string>

namespace tendril {

enum class HoldCause : uint8_t {
  kNone = 0,
  // The plant's faults, in PlantFault's order (core/loop/plant.h).
  kTrackerLost,
  kTrackerInvalid,
  kTrackerStale,
  kDriveTimeout,
  kDriveFault,
  kBadCommand,
  kLimit,
  // The loop's own.
  kPlannerNan,     // the planner gave a non-finite velocity
  kModelMismatch,  // the estimator's latched tracker/model disagreement
  kOperatorHold,   // HOLD / e-stop pressed
  kOverrun,        // the worker's cycle woke later than --overrun-hold-ms
  kPlantStart,     // the plant did not start
  kPlantSwitch,    // a new plant starts held (not a fault: the switch is an EventKind::kPlant)
  kCount
};

struct HoldCauseRow {
  HoldCause cause;
  const char* name;  // in files, JSON and the UI ("tracker-lost")
  const char* hint;  // what the operator does to leave the HOLD (docs/DEVICES.md, Fault table)
  bool fault;        // logged in Simulation::faults() (false: an operator's or a switch's HOLD)
};

// Every cause once, row i for the cause with value i.
const HoldCauseRow (&HoldCauseTable())[static_cast<int>(HoldCause::kCount)];
const char* HoldCauseName(HoldCause cause);
// The hint for a HOLD with no cause (held after a start) is the kNone row's.
const char* RearmHint(HoldCause cause);
bool ParseHoldCause(const std::string& name, HoldCause* cause);

enum class EventKind : uint8_t {
  kFault = 0,  // a HOLD's cause (detail "name: what")
  kDrag,
  kParam,
  kPlant,  // a plant switch, or why it was refused
  kRearm,
  kLoad,
  kReset,
  kObstacles,
  kTarget,
  kPause,
  kResume,
  kGuide,  // the worker's guide thread: a result or why there is none
  kRealtime,
  kRealtimeUnavailable,
  kGuidePlan,  // the Simulation's own guide (GuideEvent)
  kGuideNoPath,
  kGuideStale,
  kRecording,  // the recording failed: where, why, and which cycles the file holds
  kUnknown,    // read from a file written by a later build
  kCount
};

struct EventKindRow {
  EventKind kind;
  const char* name;  // in recordings and the UI ("param")
};

const EventKindRow (&EventKindTable())[static_cast<int>(EventKind::kCount)];
const char* EventKindName(EventKind kind);
// A guide event's name without its "guide-" prefix, as the run's JSON lists them ("plan").
const char* GuideEventName(EventKind kind);
// False (and kUnknown) for a name this build does not know.
bool ParseEventKind(const std::string& name, EventKind* kind);

// An entry of a run's log: a fault (kind kFault, with its cause) or another event.
struct LoggedEvent {
  EventKind kind = EventKind::kFault;
  HoldCause cause = HoldCause::kNone;  // kind kFault only
  std::string detail;
  double time_s = 0;
  // The cause's name for a fault, else the kind's: what the UI and the JSON show.
  const char* name() const;
};

}  // namespace tendril
