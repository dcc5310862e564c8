// Device link counts into a recording (docs/DEVICES.md, Timing; record type 6 in
// core/record/recording.h): once a simulated second while a device plant runs, and once more
// when it stops or is replaced. A plant without links (the simulator) writes none, so its
// recordings are as before.
#pragma once

#include "core/loop/plant.h"
#include "core/record/recording.h"

namespace tendril::app {

class LinkRecorder {
 public:
  static constexpr double kPeriod = 1.0;  // simulated seconds between records
  // After each cycle of `plant` at simulation time `time`. Allocates nothing.
  void AfterCycle(const Plant& plant, double time, RecordingWriter* rec);
  // `plant` is about to stop or be replaced: its last counts. The next plant starts afresh.
  void Final(const Plant& plant, double time, RecordingWriter* rec);

 private:
  double next_ = -1;  // when the next record is due (-1: with the next device's first cycle)
};

}  // namespace tendril::app
