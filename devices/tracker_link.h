// The tracker side of PrototypePlant: a thread that owns the NdiTracker, polls BX, checks every
// frame (CRC, frame counter, tool status, plausibility) and reconnects with backoff when the
// link is lost. It reports poses and fault events; it never decides about motion.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/loop/plant.h"
#include "core/model/robot_model.h"
#include "devices/ndi_tracker.h"
#include "devices/realtime.h"

namespace tendril::devices {

struct LinkEvent {
  PlantFault fault = PlantFault::kNone;
  std::string detail;
  double at_s = 0;  // plant clock
};

class TrackerLink {
 public:
  using Clock = std::chrono::steady_clock;
  struct Snapshot {
    bool connected = false;
    bool valid = false;      // latest accepted pose is usable
    double pose_at_s = -1;   // arrival of the newest accepted frame
    double reply_at_s = -1;  // arrival of the newest reply of any kind
    double last_event_s = -1;
    uint32_t frame = 0;
    Vec3 tip = Vec3::Zero();  // world [m]
    // The tip coil's axis (its +z, the backbone tangent at the tip), world, unit.
    Vec3 tip_axis = Vec3::UnitZ();
    bool obstacle_valid = false;
    Vec3 obstacle = Vec3::Zero();
    uint64_t frames = 0, corrupt = 0, reconnects = 0;
    // BX replies that took longer than kLateReply, and polls with no reply at all.
    uint64_t late_replies = 0, lost_replies = 0;
    // Host stalls (docs/DEVICES.md, Timing): the thread's 4 ms sleep, a wait for bytes, or its
    // work between a poll's end and the next sleep ran over kStallOvershoot later than it
    // should have, which only a thread that was not scheduled explains; the longest [ms].
    uint64_t host_stalls = 0;
    double host_stall_max_ms = 0;
    double last_stall_at_s = -1, last_stall_ms = 0;  // the latest: when it ended, how long
    bool realtime = false;  // the tracker thread runs under SCHED_FIFO (realtime.h)
  };
  // A BX reply slower than this is counted as late (a 40 Hz frame is 25 ms) [s].
  static constexpr double kLateReply = 0.03;
  // A wait or a stretch of work this much longer than it should have taken is a host stall [s].
  static constexpr double kStallOvershoot = 0.01;

  TrackerLink(const RobotModel& model, NdiTrackerOptions options, Clock::time_point t0);
  ~TrackerLink();
  // Connects (synchronously) and starts polling.
  bool Start(const std::string& path, std::string* error);
  void Stop();
  Snapshot Get() const;
  // Events since the last call.
  std::vector<LinkEvent> TakeEvents();

 private:
  // The thread's stages: reconnect with backoff while the link is down, otherwise poll, judge
  // the result, and drop the link when it says so.
  struct RunState {
    double backoff = 0.1;  // next reconnect delay [s]
    double retry_at = 0;   // plant clock
    int timeouts = 0;      // silent polls in a row
  };
  enum class PollAction { kNone, kRestart, kDrop };
  void Run();
  void Reconnect(RunState* st);
  PollAction OnPollResult(NdiTracker::PollResult result, const NdiFrame& frame,
                          const std::string& detail, double reply_s, RunState* st);
  void DropLink(RunState* st);
  // Counts a host stall of `overshoot_s` when it is over kStallOvershoot.
  void NoteHostStall(double overshoot_s);
  void OnFrame(const NdiFrame& f, double now);
  void Event(PlantFault fault, const std::string& detail, double now);
  double Now() const;

  const RobotModel& model_;
  const NdiTrackerOptions options_;
  const Clock::time_point t0_;
  std::string path_;
  NdiTracker tracker_;  // owned by the thread once started
  std::thread thread_;
  std::atomic<bool> running_{false};

  mutable PiMutex mu_;  // priority inheritance: shared with normal threads (realtime.h)
  Snapshot snap_;
  std::vector<LinkEvent> events_;
  bool have_frame_ = false;
  uint32_t last_frame_ = 0;
  int consecutive_corrupt_ = 0;
  int consecutive_implausible_ = 0;
  bool jump_reference_ = false;  // snap_.tip may be used for the jump check
};

// What a tracker absence (no accepted frame for tracker.max_frame_age) says, into out[0..n):
// its age, stuck counter (`stale`: replies still come) or silence, and a host stall of the
// link's thread since the last accepted frame, which names the host, not the device
// (docs/DEVICES.md, Timing). No allocation.
void DescribeTrackerAbsence(const TrackerLink::Snapshot& t, double now, bool stale, char* out,
                            size_t n);

}  // namespace tendril::devices
