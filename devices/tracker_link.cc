#include "devices/tracker_link.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "devices/realtime.h"

namespace tendril::devices {
namespace {

constexpr uint32_t kToolOk = kPortOccupied | kPortInitialized | kPortEnabled;

// Why a tool's pose cannot be used, or "" if it can.
std::string ToolProblem(const NdiTool* t, const char* name) {
  if (t == nullptr) return std::string(name) + " coil absent from the frame";
  if (t->missing) return std::string(name) + " coil MISSING";
  if (t->disabled) return std::string(name) + " coil DISABLED";
  if ((t->port_status & kToolOk) != kToolOk) {
    return std::string(name) + " coil port status 0x" + Hex4(t->port_status & 0xFFFF);
  }
  if (t->port_status & (kPortOutOfVolume | kPortPartiallyOut)) {
    return std::string(name) + " coil out of volume";
  }
  return "";
}

}  // namespace

TrackerLink::TrackerLink(const RobotModel& model, NdiTrackerOptions options, Clock::time_point t0)
    : model_(model), options_(options), t0_(t0), tracker_(options) {}

TrackerLink::~TrackerLink() { Stop(); }

double TrackerLink::Now() const {
  return std::chrono::duration<double>(Clock::now() - t0_).count();
}

bool TrackerLink::Start(const std::string& path, std::string* error) {
  path_ = path;
  if (!tracker_.Connect(path, error)) return false;
  {
    std::lock_guard<PiMutex> lock(mu_);
    snap_.connected = true;
  }
  running_ = true;
  thread_ = std::thread([this] { Run(); });
  return true;
}

void TrackerLink::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  tracker_.Disconnect();
}

TrackerLink::Snapshot TrackerLink::Get() const {
  std::lock_guard<PiMutex> lock(mu_);
  return snap_;
}

std::vector<LinkEvent> TrackerLink::TakeEvents() {
  std::lock_guard<PiMutex> lock(mu_);
  std::vector<LinkEvent> out;
  out.swap(events_);
  return out;
}

void TrackerLink::Event(PlantFault fault, const std::string& detail, double now) {
  // Called with mu_ held.
  snap_.valid = false;
  snap_.last_event_s = now;
  if (events_.size() < 64) events_.push_back({fault, detail, now});
}

void TrackerLink::Run() {
  const LinkThreadSetup rt = PrepareLinkThread();  // best effort; see realtime.h
  {
    std::lock_guard<PiMutex> lock(mu_);
    snap_.realtime = rt.scheduled;
  }
  RunState st;
  constexpr auto kSleep = std::chrono::milliseconds(4);
  while (running_) {
    if (!tracker_.connected()) {
      Reconnect(&st);
      continue;
    }
    const auto sent = Clock::now();
    NdiFrame frame;
    std::string detail;
    int code = -1;
    const auto result = tracker_.Poll(&frame, &detail, &code);
    const auto replied = Clock::now();
    const double reply_s = std::chrono::duration<double>(replied - sent).count();
    const PollAction action = OnPollResult(result, frame, detail, reply_s, &st);
    bool drop = action == PollAction::kDrop;
    if (action == PollAction::kRestart) {
      std::string error;
      if (!tracker_.RestartTracking(&error)) drop = true;
    }
    if (drop) DropLink(&st);
    // Host stalls, from this thread's own clock (docs/DEVICES.md, Timing): a poll's wait that
    // returned late, the judging of its result (microseconds of work; not a restart or a drop,
    // which talk to the device), and the sleep.
    const auto sleep_start = Clock::now();
    double stall = tracker_.TakeWaitOvershoot();
    if (action == PollAction::kNone) {
      stall = std::max(stall, std::chrono::duration<double>(sleep_start - replied).count());
    }
    std::this_thread::sleep_for(kSleep);
    stall =
        std::max(stall, std::chrono::duration<double>(Clock::now() - sleep_start - kSleep).count());
    NoteHostStall(stall);
  }
}

void TrackerLink::NoteHostStall(double overshoot_s) {
  if (overshoot_s <= kStallOvershoot) return;
  std::lock_guard<PiMutex> lock(mu_);
  ++snap_.host_stalls;
  snap_.host_stall_max_ms = std::max(snap_.host_stall_max_ms, overshoot_s * 1e3);
  snap_.last_stall_at_s = Now();
  snap_.last_stall_ms = overshoot_s * 1e3;
}

void TrackerLink::Reconnect(RunState* st) {
  // Reconnect with backoff; resuming motion is the operator's decision, not ours.
  if (Now() < st->retry_at) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return;
  }
  std::string error;
  const bool ok = tracker_.Connect(path_, &error);
  std::lock_guard<PiMutex> lock(mu_);
  snap_.connected = ok;
  if (ok) {
    ++snap_.reconnects;
    have_frame_ = false;
    jump_reference_ = false;
    st->backoff = 0.1;
  } else {
    st->retry_at = Now() + st->backoff;
    st->backoff = std::min(2.0, st->backoff * 2);
  }
}

TrackerLink::PollAction TrackerLink::OnPollResult(NdiTracker::PollResult result,
                                                  const NdiFrame& frame, const std::string& detail,
                                                  double reply_s, RunState* st) {
  const double now = Now();
  PollAction action = PollAction::kNone;
  std::lock_guard<PiMutex> lock(mu_);
  if (result != NdiTracker::PollResult::kTimeout && result != NdiTracker::PollResult::kLinkDown) {
    snap_.reply_at_s = now;
    st->timeouts = 0;
    // Counted, never acted upon: the frame age decides (docs/DEVICES.md, Timing).
    if (reply_s > kLateReply) ++snap_.late_replies;
  }
  switch (result) {
    case NdiTracker::PollResult::kFrame:
      consecutive_corrupt_ = 0;
      OnFrame(frame, now);
      break;
    case NdiTracker::PollResult::kCorrupt:
      ++snap_.corrupt;
      if (++consecutive_corrupt_ >= 2) {
        Event(PlantFault::kTrackerInvalid,
              std::to_string(consecutive_corrupt_) + " corrupt replies in a row, last: " + detail,
              now);
      }
      break;
    case NdiTracker::PollResult::kDeviceError:
      Event(PlantFault::kTrackerInvalid, detail, now);
      action = PollAction::kRestart;
      break;
    case NdiTracker::PollResult::kTimeout:
      // The frame-age watchdog reports the loss; after 3 silent polls re-initialize.
      ++snap_.lost_replies;
      if (++st->timeouts >= 3) action = PollAction::kDrop;
      break;
    case NdiTracker::PollResult::kLinkDown:
      Event(PlantFault::kTrackerLost, detail, now);
      action = PollAction::kDrop;
      break;
  }
  if (action == PollAction::kDrop) snap_.connected = false;
  return action;
}

void TrackerLink::DropLink(RunState* st) {
  tracker_.Disconnect();
  st->retry_at = Now() + st->backoff;
  st->timeouts = 0;
  std::lock_guard<PiMutex> lock(mu_);
  snap_.connected = false;
}

void TrackerLink::OnFrame(const NdiFrame& f, double now) {
  // Called with mu_ held.
  const auto& handles = tracker_.enabled_handles();
  const TrackerConfig& cfg = model_.tracker;
  if (cfg.tip_tool >= static_cast<int>(handles.size())) {
    Event(PlantFault::kTrackerInvalid,
          "tracker: only " + std::to_string(handles.size()) + " tools enabled, tip is tool " +
              std::to_string(cfg.tip_tool),
          now);
    return;
  }
  const NdiTool* tip = f.Find(handles[cfg.tip_tool]);
  const NdiTool* obstacle =
      cfg.obstacle_tool >= 0 && cfg.obstacle_tool < static_cast<int>(handles.size())
          ? f.Find(handles[cfg.obstacle_tool])
          : nullptr;
  // Frame counter: repeats are normal when polling faster than 40 Hz; going back is not.
  const uint32_t number = tip != nullptr ? tip->frame : 0;
  if (have_frame_ && number < last_frame_) {
    Event(PlantFault::kTrackerStale,
          "tracker: frame counter went back from " + std::to_string(last_frame_) + " to " +
              std::to_string(number),
          now);
    last_frame_ = number;
    return;
  }
  if (have_frame_ && number == last_frame_) return;
  have_frame_ = true;
  last_frame_ = number;
  ++snap_.frames;
  snap_.frame = number;
  std::string problem = ToolProblem(tip, "tip");
  if (problem.empty() && cfg.obstacle_tool >= 0) problem = ToolProblem(obstacle, "obstacle");
  if (!problem.empty()) {
    Event(PlantFault::kTrackerInvalid, "tracker frame " + std::to_string(number) + ": " + problem,
          now);
    return;
  }
  // Plausibility of the tip pose: finite, unit quaternion, small RMS, no jump.
  const double qn = std::sqrt(tip->q[0] * tip->q[0] + tip->q[1] * tip->q[1] +
                              tip->q[2] * tip->q[2] + tip->q[3] * tip->q[3]);
  const Vec3 world = cfg.tracker_to_base * (tip->position_mm / 1000.0);
  std::string implausible;
  if (!world.allFinite() || !std::isfinite(qn) || !std::isfinite(tip->rms_mm)) {
    implausible = "non-finite pose";
  } else if (std::abs(qn - 1) > 0.01) {
    implausible = "quaternion norm " + std::to_string(qn);
  } else if (tip->rms_mm > cfg.max_rms_mm) {
    implausible = "RMS error " + std::to_string(tip->rms_mm) + " mm";
  } else if (jump_reference_ && (world - snap_.tip).norm() > cfg.max_jump) {
    implausible = "jump of " + std::to_string((world - snap_.tip).norm() * 1000) + " mm";
  }
  if (!implausible.empty()) {
    snap_.valid = false;
    if (++consecutive_implausible_ >= 2) {
      Event(PlantFault::kTrackerInvalid,
            "tracker frame " + std::to_string(number) +
                ": implausible tip pose twice: " + implausible,
            now);
    }
    return;
  }
  consecutive_implausible_ = 0;
  jump_reference_ = true;
  snap_.valid = true;
  snap_.pose_at_s = now;
  snap_.tip = world;
  const Eigen::Quaterniond rot(tip->q[0], tip->q[1], tip->q[2], tip->q[3]);
  snap_.tip_axis = (cfg.tracker_to_base.linear() * (rot.normalized() * Vec3::UnitZ())).normalized();
  snap_.obstacle_valid = obstacle != nullptr && obstacle->valid;
  if (snap_.obstacle_valid) snap_.obstacle = cfg.tracker_to_base * (obstacle->position_mm / 1000.0);
}

void DescribeTrackerAbsence(const TrackerLink::Snapshot& t, double now, bool stale, char* out,
                            size_t n) {
  char stall[64] = "";
  if (t.last_stall_at_s > t.pose_at_s) {
    std::snprintf(stall, sizeof stall, "; the host's link thread stalled %.0f ms", t.last_stall_ms);
  }
  const double age_ms = (now - t.pose_at_s) * 1000;
  if (stale) {
    std::snprintf(out, n, "tracker: no new valid frame for %.0f ms (frame counter stuck at %u)%s",
                  age_ms, t.frame, stall);
  } else {
    std::snprintf(out, n, "tracker: no reply for %.0f ms%s%s", age_ms,
                  t.connected ? "" : " (link down, reconnecting)", stall);
  }
}

}  // namespace tendril::devices
