#include "app/plant/link_record.h"

namespace tendril::app {

void LinkRecorder::AfterCycle(const Plant& plant, double time, RecordingWriter* rec) {
  if (!rec->is_open() || (next_ >= 0 && time + 1e-9 < next_)) return;
  // The counts only when due (they take the device links' locks); a plant without links says
  // so every cycle at the cost of a call.
  RecordedLink link;
  if (!plant.link_stats(&link.stats)) return;
  if (next_ < 0) {
    next_ = time + kPeriod;
    return;
  }
  link.time = time;
  rec->WriteLink(link);
  next_ += kPeriod;
}

void LinkRecorder::Final(const Plant& plant, double time, RecordingWriter* rec) {
  RecordedLink link;
  link.time = time;
  if (rec->is_open() && plant.link_stats(&link.stats)) rec->WriteLink(link);
  next_ = -1;
}

}  // namespace tendril::app
