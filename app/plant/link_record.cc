#include "app/plant/link_record.h"

namespace tendril::app {

RecordedLink ToRecordedLink(const devices::LinkStats& s, double time) {
  RecordedLink l;
  l.time = time;
  l.drive_late_replies = static_cast<long long>(s.drive_late_replies);
  l.drive_lost_replies = static_cast<long long>(s.drive_lost_replies);
  l.drive_missed_exchanges = static_cast<long long>(s.drive_missed_exchanges);
  l.drive_retried_exchanges = static_cast<long long>(s.drive_retried_exchanges);
  l.tracker_late_replies = static_cast<long long>(s.tracker_late_replies);
  l.tracker_lost_replies = static_cast<long long>(s.tracker_lost_replies);
  l.tracker_frames = static_cast<long long>(s.tracker_frames);
  l.motor_commands = static_cast<long long>(s.motor_commands);
  l.drive_max_state_age_ms = s.drive_max_state_age_ms;
  l.drive_state_age_ms = s.drive_state_age_ms;
  l.tracker_age_ms = s.tracker_age_ms;
  l.drive_host_stalls = static_cast<long long>(s.drive_host_stalls);
  l.tracker_host_stalls = static_cast<long long>(s.tracker_host_stalls);
  return l;
}

void LinkRecorder::AfterCycle(const devices::PrototypePlant* device, double time,
                              RecordingWriter* rec) {
  if (!device || !rec->is_open()) return;
  if (next_ < 0) next_ = time + kPeriod;
  if (time + 1e-9 < next_) return;
  rec->WriteLink(ToRecordedLink(device->stats(), time));
  next_ += kPeriod;
}

void LinkRecorder::Final(const devices::PrototypePlant* device, double time, RecordingWriter* rec) {
  if (device && rec->is_open()) rec->WriteLink(ToRecordedLink(device->stats(), time));
  next_ = -1;
}

}  // namespace tendril::app
