// Why the system holds (docs/DEVICES.md, Fault table), for the Plant panel; the hints are the
// cause table's (core/loop/events.h).
#include <cstdio>

#include "app/worker/worker_types.h"

namespace tendril::app {

void HoldReason::Set(const LoggedEvent& e) {
  cause = e.cause;
  std::snprintf(detail, sizeof detail, "%s", e.detail.c_str());
  detected_s = e.time_s;
}

void HoldReason::Clear() {
  cause = HoldCause::kNone;
  detail[0] = 0;
  detected_s = -1;
}

}  // namespace tendril::app
