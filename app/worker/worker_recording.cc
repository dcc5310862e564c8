// PlannerWorker's recording moved to another file between cycles (docs/CONVENTIONS.md,
// Recordings: failures): after a failure the operator asks for a new file, and the worker
// starts a recording of its own there: its header is the live world (robot, obstacles, target
// and parameters as they are now), the obstacle table follows before its first cycle, and an
// event says where it continues from. The old file stays as it was closed.
#include <cstdio>
#include <cstring>

#include "app/worker/planner_worker.h"

namespace tendril::app {

void PlannerWorker::RecordTo(const std::string& path) {
  // A failure since the last cycle's check is reported first, as that check would have.
  if (recorder_.is_open() && recorder_.failed() && !recording_failure_[0]) {
    FormatRecordingFailure(recorder_.sink(), recorder_.cycles_written(), recording_failure_,
                           sizeof recording_failure_);
    Event(EventKind::kRecording, recording_failure_);
  }
  // What the new file continues: the last file that recorded (a refused path holds nothing),
  // and what became of it.
  if (recorder_.is_open() && recording_failure_[0]) {
    std::snprintf(recording_before_, sizeof recording_before_, "%s", recording_failure_);
  } else if (recorder_.is_open()) {
    std::snprintf(recording_before_, sizeof recording_before_,
                  "recording %s closed after %lld cycles", recorder_.path().c_str(),
                  recorder_.cycles_written());
  } else if (!recording_before_[0]) {
    std::snprintf(recording_before_, sizeof recording_before_, "no recording before");
  }
  if (!recorder_.failed()) link_recorder_.Final(sim_->plant(), sim_->time(), &recorder_);
  recorder_.Close();  // a failed file is already cut back to its last whole record

  // The header is the live world; the obstacle table follows before the first cycle.
  std::string error;
  if (!recorder_.Open(path, *sim_, &error, RecordingFormat::kCompressed, LiveScenario().get())) {
    std::snprintf(recording_failure_, sizeof recording_failure_, "recording %s",
                  error.empty() ? path.c_str() : error.c_str());
    Event(EventKind::kRecording, recording_failure_);
    return;
  }
  // No file I/O on the cycle, as at the start (docs/ARCHITECTURE.md, Threads).
  recorder_.StartBackgroundWrites(options_.record_ring_bytes, options_.record_drain_s);
  recording_failure_[0] = 0;
  char text[sizeof recording_before_ + 640];
  std::snprintf(text, sizeof text, "recording to %s from t = %.3f s (cycle %lld of the run); %s",
                path.c_str(), sim_->time(), sim_->cycle(), recording_before_);
  Event(EventKind::kRecording, text);  // the new file's first record after its header
}

}  // namespace tendril::app
