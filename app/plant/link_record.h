// Device link counts into a recording (docs/DEVICES.md, Timing; record type 6 in
// core/record/recording.h): once a simulated second while a device plant runs, and once more
// when it stops or is replaced. The simulated plant writes none, so its recordings are as before.
#pragma once

#include "core/record/recording.h"
#include "devices/prototype_plant.h"

namespace tendril::app {

RecordedLink ToRecordedLink(const devices::LinkStats& s, double time);

class LinkRecorder {
 public:
  static constexpr double kPeriod = 1.0;  // simulated seconds between records
  // After each cycle at simulation time `time` (device null: the simulated plant, nothing
  // written). Allocates nothing.
  void AfterCycle(const devices::PrototypePlant* device, double time, RecordingWriter* rec);
  // `device` is about to stop or be replaced: its last counts. The next device starts afresh.
  void Final(const devices::PrototypePlant* device, double time, RecordingWriter* rec);

 private:
  double next_ = -1;  // when the next record is due (-1: with the next device's first cycle)
};

}  // namespace tendril::app
