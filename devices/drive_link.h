// The drive side of PrototypePlant: a thread that owns the EPOS4 bus and, every period, turns
// the requested tendon velocities into motor setpoints through the last line of defence:
// velocity clamp, slew limit, HOLD ramp, planner-stall ramp, tendon limits (motion into a limit
// zeroed, away allowed), quick stop on timeout, fault or e-stop. Then it reads positions and
// statuswords back.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/model/robot_model.h"
#include "devices/epos4.h"
#include "devices/realtime.h"
#include "devices/tracker_link.h"

namespace tendril::devices {

struct DriveLinkOptions {
  double period = 0.005;        // control period of the drive thread [s]
  double stall_timeout = 0.1;   // no Command for this long -> ramp to zero [s]
  double limit_margin = 0.002;  // beyond the tendon limit by this much -> quick stop [m]
  // The position-limit window (docs/DEVICES.md, Decisions: the position-limit window): every
  // period a moving drive's software position limit (0x607D) is put ahead of it by its travel
  // in window_horizon plus window_margin, so that on a dead line it stops by itself within
  // max_runaway of tendon travel after its last command; the tendon speed is capped so that
  // the travel to the limit and the quick stop after it fit in max_runaway.
  // The horizon covers the fault table's stale limit (90 ms) and the part of a drive period
  // between a drive's window write and its position read: a drive whose state is never older
  // than the stale limit never runs into its window.
  double window_horizon = 0.11;  // [s]
  double window_margin = 5e-5;   // [m]
  double max_runaway = 5e-4;     // [m]
  // Tendon lengths at the encoder positions found by the first Start (homing) [m]; zero means
  // the straight arm (every tendon at its normal length).
  Vec3 home_lengths = Vec3::Zero();
};

// The tendon speed the position-limit window allows: at most limits.tendon_speed, less when
// the travel to the window's limit and the quick stop after it would not fit in max_runaway
// (docs/DEVICES.md, Decisions: the position-limit window) [m/s].
double WindowSpeedCap(const RobotModel& model, const DriveLinkOptions& options);

class DriveLink {
 public:
  using Clock = std::chrono::steady_clock;
  struct Snapshot {
    Vec3 lengths = Vec3::Zero();  // measured tendon lengths [m]
    Vec3 applied = Vec3::Zero();  // tendon velocities last sent [m/s]
    double measured_at_s = -1;
    bool all_enabled = false;
    bool quick_stopped = false;
    double zero_since_s = -1;  // applied velocities have been zero since then (-1: moving)
    uint64_t motor_commands = 0;
    double last_event_s = -1;
    // The period's bus exchange (setpoint, encoder and statusword of every drive) [ms].
    double exchange_ms = 0;
    double exchange_max_ms = 0;  // the slowest complete exchange since Start
    // Timing budget (docs/DEVICES.md, Timing): replies after the reply timeout (discarded),
    // requests never answered, drive exchanges skipped because of either, and the oldest any
    // drive's state got before it was refreshed (while not held) [ms].
    uint64_t late_replies = 0, lost_replies = 0, missed_exchanges = 0, retried_exchanges = 0;
    double max_state_age_ms = 0;
    // Host stalls: exchange steps whose reply was read but that took over 10 ms longer than
    // the reply timeout, waits for bytes that returned over 10 ms later than asked, or gaps that
    // long between bus operations, which only a link thread that was not scheduled explains;
    // the longest [ms].
    uint64_t host_stalls = 0;
    double host_stall_max_ms = 0;
    bool realtime = false;  // the drive thread runs under SCHED_FIFO (realtime.h)
    std::array<double, 3> fresh_at_s = {-1, -1, -1};  // each drive's last complete exchange
    char last_miss[112] = "";                         // what the last missed exchange said
  };

  DriveLink(const RobotModel& model, DriveLinkOptions options, Clock::time_point t0);
  ~DriveLink();
  // Opens the bus, enables the three drives in profile velocity mode, reads the encoders
  // (the first start defines the straight arm: every tendon at its normal length).
  bool Start(const std::string& path, std::string* error);
  // Ramps to zero, disables the drives (shutdown) and closes the bus.
  void Stop();

  // Tendon velocities wanted by the planner [m/s]; finite, already checked by the plant.
  void SetRequested(const Vec3& v);
  // While held the target is zero, whatever is requested.
  void SetHold(bool on) { hold_ = on; }
  void QuickStopAll() { quick_stop_request_ = true; }
  // Fault reset and re-enable of every drive that is not enabled; waits for the thread.
  bool Rearm(std::string* error);
  Snapshot Get() const;
  // The tendon speed the position-limit window allows (at most limits.tendon_speed) [m/s].
  double window_speed() const { return window_speed_; }
  // Homing (docs/USER_GUIDE.md, Homing and the backbone observer): the tendons are `lengths` at the
  // encoder positions of the newest snapshot; later lengths follow the encoder increments.
  void Rehome(const Vec3& lengths);
  std::vector<LinkEvent> TakeEvents();
  // Called once per drive period from the drive thread, without locks held. Set once, also
  // while the thread runs (the thread takes it only once hook_set_ says it is complete).
  void SetTickHook(std::function<void()> hook) {
    hook_ = std::move(hook);
    hook_set_.store(true, std::memory_order_release);
  }

 private:
  // One drive period in stages: re-arm (when asked), target (request, HOLD, stall, clamp, slew
  // and tendon limits), quick stop (when asked), exchange with each drive, publish.
  enum class RearmState { kIdle, kRequested, kDone, kFailed };
  // The steps of one drive's exchange, in bus order.
  enum class Step { kWriteWindow, kWriteTarget, kReadPosition, kReadStatus, kDone };
  enum class ExchangeResult { kOk, kMissed, kFailed };
  struct CycleState {
    double now = 0, dt = 0;
    Vec3 applied = Vec3::Zero(), lengths = Vec3::Zero();
    Vec3 counts = Vec3::Zero();
    std::array<bool, 3> measured = {false, false, false};
    uint64_t sent = 0;
    bool all_ok = true;
    bool held = false;  // HOLD or quick stop: zero at once, no ramp
    std::array<bool, 3> zero_tried = {false, false, false};  // HoldNow wrote zero this period
    double exchange_start = 0;
  };
  void Run();
  bool Cycle(double now, double dt);
  void RearmStage(double now);
  CycleState TargetStage(double now, double dt);
  void ExchangeStage(CycleState* cs);
  void PublishStage(const CycleState& cs);
  ExchangeResult ExchangeDrive(int j, CycleState* cs, uint32_t* counts, uint16_t* sw,
                               std::string* error);
  // Budget check after every exchange: a drive without fresh state for stale_limit, or with
  // max_missed misses in a row, is a drive timeout (quick stop of all three).
  void CheckFreshness();
  // Counts a host stall: an answered step that took kStallOvershootMs longer than the reply
  // timeout, a wait for bytes that returned that much later than asked, or a gap that long
  // between two bus operations.
  void NoteHostStall(double start, double end, bool answered);
  // SettleOutstanding within the freshness budget, timed for host stalls.
  bool Settle();
  // A HOLD seen during the period: zero setpoints to every drive still moving, at once.
  void HoldNow(CycleState* cs);
  // The software position limit ahead of drive j moving at cs->applied[j], from its last
  // position read extrapolated to now [counts]; *sub the limit's subindex.
  int32_t WindowLimit(int j, const CycleState& cs, uint8_t* sub) const;
  // A drive answered setpoint `rpm` at `at`: the first zero since it moved is its standstill
  // command (zero_acked_at_s_).
  void NoteSetpointAcked(int j, int32_t rpm, double at);
  static constexpr double kStallOvershootMs = 10;
  // The time by which the oldest drive state not yet reported stale reaches stale_limit
  // (time_point::max() when every drive is).
  Clock::time_point FreshnessDeadline() const;
  // Quick stop of all three drives, from this thread (latched until re-arm).
  void StopAllDrives();
  // How long a quick stop waits for each drive's reply (a real EPOS4 answers in ~1 ms) [s].
  static constexpr double kQuickStopReplyWait = 0.005;
  // Enable, re-arm and stop sequences send a request again after a timeout, this many times.
  static constexpr int kSequenceRetries = 2;
  void Event(PlantFault fault, const std::string& detail, double now);
  double Now() const;
  // The timeline of the last bus steps (docs/DEVICES.md, Timing: the timeline), kept so that a
  // drive timeout can say where the time since the stale drive's last good reply went.
  enum class TraceKind : uint8_t { kWrite, kRead, kStatus, kSettle, kErrorRead };
  enum class TraceOutcome : uint8_t { kOk, kNoReply, kMalformed, kFailed };
  struct TraceEntry {
    double start_s = 0, end_s = 0;
    int8_t drive = -1;
    TraceKind kind = TraceKind::kWrite;
    TraceOutcome outcome = TraceOutcome::kOk;
  };
  static constexpr int kTraceSize = 32;
  void Trace(int drive, TraceKind kind, double start, double end, TraceOutcome outcome);
  // One bus operation `op` (returns whether it was answered) of drive `drive` (-1: none): its
  // wait capped at the freshness budget, timed for host stalls, traced; *end when it ended.
  template <class Op>
  bool TimedStep(int drive, TraceKind kind, Op&& op, double* end);
  // Appends the steps that ended after `since` to `out` (at most `n` chars), oldest first.
  void FormatTrace(double since, char* out, size_t n) const;

  const RobotModel& model_;
  const DriveLinkOptions options_;
  const Clock::time_point t0_;
  Epos4Bus bus_;
  std::thread thread_;
  std::function<void()> hook_;
  std::atomic<bool> hook_set_{false};
  std::atomic<bool> running_{false}, hold_{false}, quick_stop_request_{false};
  std::atomic<RearmState> rearm_state_{RearmState::kIdle};
  // Owned by the drive thread: each drive's last complete exchange and misses in a row.
  std::array<double, 3> fresh_at_s_ = {0, 0, 0};
  std::array<int, 3> missed_in_row_ = {0, 0, 0};
  std::array<bool, 3> stale_reported_ = {false, false, false};
  // When each drive first acknowledged the zero setpoint it still has (-1: moving).
  std::array<double, 3> zero_acked_at_s_ = {-1, -1, -1};
  std::string last_miss_;
  // Owned by the drive thread: each drive's last position read and when, and the tendon
  // velocity it last acknowledged, for the position-limit window.
  std::array<double, 3> window_counts_ = {0, 0, 0}, window_counts_at_s_ = {0, 0, 0};
  std::array<double, 3> window_sent_v_ = {0, 0, 0};
  double window_speed_ = 0;
  uint64_t retries_ = 0;  // steps sent again after a late or lost reply
  uint64_t host_stalls_ = 0;
  double host_stall_max_ms_ = 0;
  double last_stall_at_s_ = -1, last_stall_ms_ = 0;  // the latest host stall (drive thread)
  double last_mark_s_ = -1;                     // when the last bus operation ended (-1: not timed)
  std::array<TraceEntry, kTraceSize> trace_{};  // a ring, owned by the drive thread
  uint64_t trace_count_ = 0;

  mutable PiMutex mu_;  // priority inheritance: shared with normal threads (realtime.h)
  Snapshot snap_;
  Vec3 requested_ = Vec3::Zero();
  double requested_at_s_ = -1;
  bool stalled_ = false;
  std::vector<LinkEvent> events_;
  std::string rearm_error_;
  bool homed_ = false;
  Vec3 home_counts_ = Vec3::Zero();
  Vec3 home_lengths_ = Vec3::Zero();
};

}  // namespace tendril::devices
