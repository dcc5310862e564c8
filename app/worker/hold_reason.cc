// Why the system holds and how to leave it (docs/DEVICES.md, Fault table), for the Plant panel.
#include <cstdio>
#include <cstring>

#include "app/worker/worker_types.h"

namespace tendril::app {

void HoldReason::Set(const FaultEvent& e) {
  std::snprintf(fault, sizeof fault, "%s", e.name.c_str());
  std::snprintf(detail, sizeof detail, "%s", e.detail.c_str());
  detected_s = e.time_s;
}

void HoldReason::Clear() {
  fault[0] = detail[0] = 0;
  detected_s = -1;
}

const char* RearmHint(const char* fault) {
  struct Row {
    const char* fault;
    const char* hint;
  };
  static constexpr Row kRows[] = {
      {"tracker-lost",
       "Check the Aurora's cable and power; the link reconnects by itself. Once frames arrive, "
       "press RE-ARM (space)."},
      {"tracker-invalid",
       "Check that the tip and obstacle coils are plugged in and inside the field volume. Once "
       "the frames are valid, press RE-ARM (space)."},
      {"tracker-stale",
       "The tracker's frame counter stopped: restart tracking or the Aurora. With fresh frames, "
       "press RE-ARM (space)."},
      {"drive-timeout",
       "The drives were quick-stopped: check the EPOS4 line (cable, power, node 1's CAN "
       "gateway). RE-ARM (space) fault-resets and re-enables them."},
      {"drive-fault",
       "Clear the cause of the drive's error code (above). RE-ARM (space) fault-resets the "
       "drives."},
      {"limit", "A tendon went past its limit: check the homing and the arm, then RE-ARM (space)."},
      {"bad-command",
       "The planner's command was refused: check the parameters, then RE-ARM (space)."},
      {"planner-nan",
       "The planner gave a non-finite velocity: check the parameters, then RE-ARM "
       "(space)."},
      {"operator-hold", "Press RE-ARM (space) to move again."},
      {"overrun",
       "The planner loop woke too late (--overrun-hold-ms): lighten the machine's load, "
       "then RE-ARM (space)."},
      {"plant-switch", "The new plant starts held: press RE-ARM (space) to move."},
      {"", "Held after a start: press RE-ARM (space) to move."},
      {"plant-start", "The plant did not start: fix the devices or pick another plant below."},
  };
  for (const Row& r : kRows) {
    if (std::strcmp(r.fault, fault) == 0) return r.hint;
  }
  return "Press RE-ARM (space); the devices refuse it while the fault persists (the reason is "
         "logged below).";
}

}  // namespace tendril::app
