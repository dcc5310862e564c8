#include "devices/drive_link.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "devices/realtime.h"

namespace tendril::devices {

double WindowSpeedCap(const RobotModel& model, const DriveLinkOptions& options) {
  // The fastest tendon speed v whose travel to the window's limit, v (horizon + 20 ms of motor
  // response) + margin, and quick stop after it, v^2 / (2 * 4 max_accel) (0x6085 is four times
  // the profile deceleration), fit in max_runaway (docs/DEVICES.md, Decisions).
  const double a = 1.0 / (2 * 4 * model.drives.max_accel);
  const double b = options.window_horizon + 0.02;
  const double c = options.window_margin - options.max_runaway;
  const double v = c < 0 ? (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a) : 0.0;
  return std::min(model.limits.tendon_speed, v);
}

DriveLink::DriveLink(const RobotModel& model, DriveLinkOptions options, Clock::time_point t0)
    : model_(model),
      options_(options),
      t0_(t0),
      bus_(model.drives.reply_timeout),
      window_speed_(WindowSpeedCap(model, options)) {}

DriveLink::~DriveLink() { Stop(); }

double DriveLink::Now() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

namespace {

uint32_t MaxRpm(const RobotModel& m) {
  return static_cast<uint32_t>(TendonSpeedToRpm(m.drives, 1.2 * m.limits.tendon_speed));
}
uint32_t AccelRpmPerS(const RobotModel& m) {
  return static_cast<uint32_t>(TendonSpeedToRpm(m.drives, m.drives.max_accel));
}

}  // namespace

bool DriveLink::Start(const std::string& path, std::string* error) {
  if (!bus_.Open(path, model_.drives.baud, error)) return false;
  bus_.SetRetries(kSequenceRetries);
  // The enable sequence (also at re-arm) puts the position-limit window around the drive.
  bus_.SetPositionWindow(static_cast<int32_t>(
      std::ceil(options_.window_margin / TendonMetersPerCount(model_.drives))));
  Vec3 counts;
  for (int j = 0; j < 3; ++j) {
    const auto node = static_cast<uint8_t>(model_.drives.node_ids[j]);
    uint32_t c = 0;
    if (!bus_.EnableVelocityMode(node, MaxRpm(model_), AccelRpmPerS(model_), error) ||
        !bus_.Read(node, kPositionActual, 0, &c, error)) {
      bus_.Close();
      return false;
    }
    counts[j] = static_cast<int32_t>(c);
    window_counts_[j] = counts[j];
    window_counts_at_s_[j] = Now();
    window_sent_v_[j] = 0;
  }
  bus_.SetRetries(0);  // the drive period: no retries, the freshness budget decides
  {
    std::lock_guard<PiMutex> lock(mu_);
    if (!homed_) {
      home_counts_ = counts;
      const double L = model_.segments[0].normal_length;
      home_lengths_ = options_.home_lengths.isZero(0.0) ? Vec3(L, L, L) : options_.home_lengths;
    }
    homed_ = true;
    const double mpc = TendonMetersPerCount(model_.drives);
    for (int j = 0; j < 3; ++j) {
      snap_.lengths[j] = home_lengths_[j] + (counts[j] - home_counts_[j]) * mpc;
    }
    snap_.measured_at_s = Now();
    snap_.all_enabled = true;
    fresh_at_s_ = {snap_.measured_at_s, snap_.measured_at_s, snap_.measured_at_s};
    snap_.fresh_at_s = fresh_at_s_;
    requested_.setZero();
    requested_at_s_ = Now();
  }
  running_ = true;
  thread_ = std::thread([this] { Run(); });
  return true;
}

void DriveLink::Stop() {
  if (running_) {
    hold_ = true;
    // Let the ramp reach zero (at most tendon_speed / max_accel).
    const double ramp = model_.limits.tendon_speed / model_.drives.max_accel + 0.05;
    const auto until = Clock::now() + std::chrono::duration<double>(ramp);
    while (Clock::now() < until && Get().zero_since_s < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  running_ = false;
  if (thread_.joinable()) thread_.join();
  if (bus_.is_open()) {
    bus_.SetRetries(kSequenceRetries);
    std::string error;
    for (int node : model_.drives.node_ids) {
      bus_.Write(static_cast<uint8_t>(node), kTargetVelocity, 0, 0, &error);
      bus_.Write(static_cast<uint8_t>(node), kControlword, 0, 0x06, &error);  // shutdown
    }
    bus_.Close();
  }
}

void DriveLink::SetRequested(const Vec3& v) {
  std::lock_guard<PiMutex> lock(mu_);
  requested_ = v;
  requested_at_s_ = Now();
}

DriveLink::Snapshot DriveLink::Get() const {
  std::lock_guard<PiMutex> lock(mu_);
  return snap_;
}

void DriveLink::Rehome(const Vec3& lengths) {
  std::lock_guard<PiMutex> lock(mu_);
  home_lengths_ += lengths - snap_.lengths;
  snap_.lengths = lengths;
}

std::vector<LinkEvent> DriveLink::TakeEvents() {
  std::lock_guard<PiMutex> lock(mu_);
  std::vector<LinkEvent> out;
  out.swap(events_);
  return out;
}

void DriveLink::Event(PlantFault fault, const std::string& detail, double /*cycle_start*/) {
  // Stamped when detected (a timeout is known only after the wait), not at the cycle start.
  const double now = Now();
  std::lock_guard<PiMutex> lock(mu_);
  snap_.last_event_s = now;
  if (events_.size() < 64) events_.push_back({fault, detail, now});
}

void DriveLink::RequestRearm() {
  rearm_requested_s_ = Now();
  rearm_state_ = RearmState::kRequested;
}

RearmProgress DriveLink::PollRearm(std::string* error) {
  RearmState s = rearm_state_.load();
  if (s == RearmState::kRequested && Now() - rearm_requested_s_ > kRearmTimeout) {
    // Withdrawn unless the drive thread took it up meanwhile (then it is kRunning or done).
    if (rearm_state_.compare_exchange_strong(s, RearmState::kIdle)) {
      *error = "drives: re-arm timed out";
      return RearmProgress::kRefused;
    }
  }
  if (s == RearmState::kRequested || s == RearmState::kRunning) return RearmProgress::kPending;
  if (s == RearmState::kIdle) {
    *error = "drives: no re-arm requested";
    return RearmProgress::kRefused;
  }
  rearm_state_ = RearmState::kIdle;
  if (s == RearmState::kDone) return RearmProgress::kDone;
  std::lock_guard<PiMutex> lock(mu_);
  *error = rearm_error_;
  return RearmProgress::kRefused;
}

void DriveLink::Run() {
  const LinkThreadSetup rt = PrepareLinkThread();  // best effort; see realtime.h
  {
    std::lock_guard<PiMutex> lock(mu_);
    snap_.realtime = rt.scheduled;
  }
  double last = Now();
  auto next = Clock::now();
  while (running_) {
    next +=
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.period));
    const double now = Now();
    Cycle(now, now - last);
    last = now;
    if (hook_set_.load(std::memory_order_acquire) && hook_) hook_();
    const double sleep_start = Now();
    std::this_thread::sleep_until(next);
    // The next period's first request is due when the sleep ends: a later start is a host
    // stall (NoteHostStall).
    last_mark_s_ = std::max(sleep_start, std::chrono::duration<double>(next - t0_).count());
    if (Clock::now() > next + std::chrono::milliseconds(50)) next = Clock::now();  // overrun
  }
}

bool DriveLink::Cycle(double now, double dt) {
  if (rearm_state_ == RearmState::kRequested) RearmStage(now);
  CycleState cs = TargetStage(now, dt);
  // Quick stop (timeout, fault, e-stop, hard limit): every axis, latched until re-arm.
  if (quick_stop_request_.exchange(false)) {
    cs.applied.setZero();
    StopAllDrives();
  }
  ExchangeStage(&cs);
  PublishStage(cs);
  // A fault found in this exchange stops the drives now, not a period later.
  if (quick_stop_request_.exchange(false)) StopAllDrives();
  return cs.all_ok;
}

void DriveLink::RearmStage(double now) {
  RearmState requested = RearmState::kRequested;
  if (!rearm_state_.compare_exchange_strong(requested, RearmState::kRunning)) return;  // withdrawn
  last_mark_s_ = -1;  // the enable sequence is not timed as host stalls
  // Fault reset and enable, from this thread, which owns the bus.
  const auto& ids = model_.drives.node_ids;
  std::string error;
  bool ok = true;
  bus_.SetRetries(kSequenceRetries);
  for (int j = 0; j < 3 && ok; ++j) {
    ok = bus_.EnableVelocityMode(static_cast<uint8_t>(ids[j]), MaxRpm(model_), AccelRpmPerS(model_),
                                 &error);
  }
  bus_.SetRetries(0);
  const double fresh = Now();
  std::lock_guard<PiMutex> lock(mu_);
  if (ok) {
    quick_stop_request_ = false;  // requested by the fault that is now reset
    snap_.applied.setZero();
    snap_.quick_stopped = false;
    snap_.all_enabled = true;
    requested_.setZero();
    requested_at_s_ = now;
    stalled_ = false;
    fresh_at_s_ = {fresh, fresh, fresh};  // every drive just answered the enable sequence
    missed_in_row_ = {0, 0, 0};
    stale_reported_ = {false, false, false};
  } else {
    rearm_error_ = error;
  }
  rearm_state_ = ok ? RearmState::kDone : RearmState::kFailed;
}

DriveLink::CycleState DriveLink::TargetStage(double now, double dt) {
  // Target: zero when held, stalled or quick-stopped; else the request clamped to the limit.
  CycleState cs;
  cs.now = now;
  cs.dt = dt;
  Vec3 target;
  bool stall_event = false;
  {
    std::lock_guard<PiMutex> lock(mu_);
    const bool stalled = now - requested_at_s_ > options_.stall_timeout;
    stall_event = stalled && !stalled_ && !hold_;
    stalled_ = stalled;
    target = (hold_ || stalled || snap_.quick_stopped) ? Vec3::Zero() : requested_;
    cs.held = hold_ || snap_.quick_stopped;
    cs.applied = snap_.applied;
    cs.lengths = snap_.lengths;
  }
  if (stall_event) {
    Event(PlantFault::kBadCommand,
          "planner stall: no command for " +
              std::to_string(static_cast<int>(options_.stall_timeout * 1000)) +
              " ms, ramping to zero",
          now);
  }
  const DriveConfig& cfg = model_.drives;
  const double vmax = window_speed_;  // limits.tendon_speed, or less for the window
  const double dv = cfg.max_accel * std::max(dt, 0.0);
  const SegmentSpec& seg = model_.segments[0];
  const double lookahead = 2 * std::max(dt, options_.period) + 0.02;
  bool breach = false;
  for (int j = 0; j < 3; ++j) {
    const double t = std::clamp(target[j], -vmax, vmax);
    // Slew limit (also the ramp after a planner stall). HOLD sends zero at once: the drives'
    // own profile deceleration, set to max_accel at enable, is the ramp (docs/DEVICES.md,
    // Fault table), so zero is commanded within the fault table's 100 ms.
    cs.applied[j] = cs.held ? 0.0 : cs.applied[j] + std::clamp(t - cs.applied[j], -dv, dv);
    // Tendon limits, enforced here again: into a limit is zeroed, away from it allowed. The
    // check looks ahead by two periods and the motor's response, so the arm stops at the limit.
    const double ahead = cs.lengths[j] + cs.applied[j] * lookahead;
    if ((ahead <= seg.MinLength() && cs.applied[j] < 0) ||
        (ahead >= seg.MaxLength() && cs.applied[j] > 0)) {
      cs.applied[j] = 0;
    }
    if (cs.lengths[j] < seg.MinLength() - options_.limit_margin ||
        cs.lengths[j] > seg.MaxLength() + options_.limit_margin) {
      breach = true;
    }
  }
  if (breach) {
    Event(PlantFault::kLimit,
          "drives: tendon lengths " + std::to_string(cs.lengths[0]) + ", " +
              std::to_string(cs.lengths[1]) + ", " + std::to_string(cs.lengths[2]) +
              " m outside the hard limits",
          now);
    quick_stop_request_ = true;
  }
  return cs;
}

template <class Op>
bool DriveLink::TimedStep(int drive, TraceKind kind, Op&& op, double* end) {
  const double start = Now();
  // No reply is awaited past the moment the oldest drive state reaches stale_limit: the
  // budget check comes then, not a reply timeout later (docs/DEVICES.md, Timing).
  bus_.SetWaitLimit(FreshnessDeadline());
  const bool ok = op();
  bus_.SetWaitLimit(Clock::time_point::max());
  *end = Now();
  NoteHostStall(start, *end, ok);
  const Epos4Bus::Failure f = ok ? Epos4Bus::Failure::kNone : bus_.failure();
  Trace(drive, kind, start, *end,
        ok                                   ? TraceOutcome::kOk
        : f == Epos4Bus::Failure::kTimeout   ? TraceOutcome::kNoReply
        : f == Epos4Bus::Failure::kMalformed ? TraceOutcome::kMalformed
                                             : TraceOutcome::kFailed);
  return ok;
}

void DriveLink::NoteSetpointAcked(int j, int32_t rpm, double at) {
  if (rpm != 0) {
    zero_acked_at_s_[j] = -1;
  } else if (zero_acked_at_s_[j] < 0) {
    zero_acked_at_s_[j] = at;  // the first zero since it moved: the standstill command
  }
}

int32_t DriveLink::WindowLimit(int j, const CycleState& cs, uint8_t* sub) const {
  const double mpc = TendonMetersPerCount(model_.drives);
  const double v = cs.applied[j];
  // Where the drive is now, from its last position read and the velocity it was moving at.
  const double at = window_counts_[j] + window_sent_v_[j] / mpc * (cs.now - window_counts_at_s_[j]);
  // Ahead by the travel in the horizon at the faster of the old and new velocity.
  const double speed =
      std::max(std::abs(v), v * window_sent_v_[j] > 0 ? std::abs(window_sent_v_[j]) : 0.0);
  const double lead = (speed * options_.window_horizon + options_.window_margin) / mpc;
  // A positive motor turn lengthens its tendon (docs/DEVICES.md, Units): counts grow with it.
  *sub = v > 0 ? kMaxPositionLimit : kMinPositionLimit;
  const double limit = v > 0 ? std::ceil(at + lead) : std::floor(at - lead);
  return static_cast<int32_t>(std::clamp(limit, -2147483647.0, 2147483647.0));
}

DriveLink::ExchangeResult DriveLink::ExchangeDrive(int j, CycleState* cs, uint32_t* counts,
                                                   uint16_t* sw, std::string* error) {
  const auto node = static_cast<uint8_t>(model_.drives.node_ids[j]);
  bool retried = false;
  for (Step step = Step::kWriteWindow; step != Step::kDone;) {
    HoldNow(cs);
    const int32_t rpm = TendonSpeedToRpm(model_.drives, cs->applied[j]);
    // No motion, no window to move: the last one still bounds the drive.
    if (step == Step::kWriteWindow && (cs->held || rpm == 0)) step = Step::kWriteTarget;
    // A held drive that HoldNow wrote zero to in this period is not written again until the next
    // (answered or not: a silent drive costs one reply timeout per period, not two).
    if (step == Step::kWriteTarget && cs->held && cs->zero_tried[j]) step = Step::kReadPosition;
    bool ok = false;
    double end = 0;
    Step next = Step::kDone;
    switch (step) {
      case Step::kWriteWindow: {
        // The limit ahead goes out before the setpoint that moves towards it.
        uint8_t sub = 0;
        const int32_t limit = WindowLimit(j, *cs, &sub);
        ok = TimedStep(
            j, TraceKind::kWrite,
            [&] {
              return bus_.Write(node, kSoftwarePositionLimit, sub, static_cast<uint32_t>(limit),
                                error);
            },
            &end);
        next = Step::kWriteTarget;
        break;
      }
      case Step::kWriteTarget:
        ok = TimedStep(
            j, TraceKind::kWrite,
            [&] { return bus_.Write(node, kTargetVelocity, 0, static_cast<uint32_t>(rpm), error); },
            &end);
        if (ok) {
          NoteSetpointAcked(j, rpm, end);
          window_sent_v_[j] = cs->applied[j];
        }
        next = Step::kReadPosition;
        break;
      case Step::kReadPosition:
        ok = TimedStep(
            j, TraceKind::kRead, [&] { return bus_.Read(node, kPositionActual, 0, counts, error); },
            &end);
        if (ok) {
          window_counts_[j] = static_cast<int32_t>(*counts);
          window_counts_at_s_[j] = end;
        }
        next = Step::kReadStatus;
        break;
      case Step::kReadStatus:
        ok = TimedStep(
            j, TraceKind::kStatus, [&] { return bus_.Statusword(node, sw, error); }, &end);
        next = Step::kDone;
        break;
      case Step::kDone:
        break;
    }
    if (ok) {
      if (step != Step::kWriteTarget) fresh_at_s_[j] = end;  // the drive's state, read back
      step = next;
      continue;
    }
    const auto f = bus_.failure();
    if (f != Epos4Bus::Failure::kTimeout && f != Epos4Bus::Failure::kMalformed) {
      return ExchangeResult::kFailed;
    }
    // A late, lost or garbled reply: once per period the step is tried again after the late
    // reply has been waited out (within the freshness budget); else the exchange is skipped.
    if (retried || !Settle()) return ExchangeResult::kMissed;
    retried = true;
    ++retries_;
  }
  return ExchangeResult::kOk;
}

void DriveLink::ExchangeStage(CycleState* cs) {
  // Setpoints out, encoders and statuswords in, drive by drive; a drive that misses its
  // exchange is skipped for this period, and the freshness budget is checked after each one.
  const DriveConfig& cfg = model_.drives;
  cs->exchange_start = Now();
  std::string error;
  // A thread that woke late finds a crossed budget before it waits for anything.
  CheckFreshness();
  for (int j = 0; j < 3; ++j) {
    if (quick_stop_request_) break;  // decided meanwhile: stop first, exchange next period
    // The line must be clear of a late reply before the next request; wait no longer than the
    // freshness budget allows.
    if (!Settle()) {
      CheckFreshness();
      cs->all_ok = false;
      break;
    }
    const auto node = static_cast<uint8_t>(cfg.node_ids[j]);
    uint32_t c = 0;
    uint16_t sw = 0;
    const ExchangeResult r = ExchangeDrive(j, cs, &c, &sw, &error);
    if (r == ExchangeResult::kOk) {
      ++cs->sent;
      cs->counts[j] = static_cast<int32_t>(c);
      cs->measured[j] = true;
      missed_in_row_[j] = 0;
      stale_reported_[j] = false;
      if (StatusFault(sw)) {
        uint32_t code = 0;
        double end = 0;
        TimedStep(
            j, TraceKind::kErrorRead, [&] { return bus_.Read(node, kErrorCode, 0, &code, &error); },
            &end);
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "EPOS4 node %d: fault, statusword 0x%04X, error code 0x%04X%s", node, sw,
                      code,
                      code == kSoftwarePositionLimitError
                          ? " (software position limit: the window was not moved on in time)"
                          : "");
        Event(PlantFault::kDriveFault, buf, cs->now);
        quick_stop_request_ = true;
      }
    } else if (r == ExchangeResult::kMissed) {
      cs->all_ok = false;
      ++missed_in_row_[j];
      last_miss_ = error;
      std::lock_guard<PiMutex> lock(mu_);
      ++snap_.missed_exchanges;
      std::snprintf(snap_.last_miss, sizeof snap_.last_miss, "%s", error.c_str());
    } else {
      cs->all_ok = false;
      Event(PlantFault::kDriveFault, error, cs->now);
      quick_stop_request_ = true;
    }
    CheckFreshness();
  }
}

void DriveLink::HoldNow(CycleState* cs) {
  // Zero goes to every drive that has not acknowledged one yet, at once: before each bus step
  // of a held period (so also between two steps when a HOLD comes during one), not at each
  // drive's turn (docs/DEVICES.md, Fault table). One try per drive and period.
  if (hold_) cs->held = true;
  if (!cs->held) return;
  std::string error;
  for (int k = 0; k < 3; ++k) {
    cs->applied[k] = 0;
    if (zero_acked_at_s_[k] >= 0 || cs->zero_tried[k]) continue;
    cs->zero_tried[k] = true;
    if (!Settle()) return;
    const auto node = static_cast<uint8_t>(model_.drives.node_ids[k]);
    double end = 0;
    if (TimedStep(
            k, TraceKind::kWrite, [&] { return bus_.Write(node, kTargetVelocity, 0, 0, &error); },
            &end)) {
      NoteSetpointAcked(k, 0, end);
    }
  }
}

bool DriveLink::Settle() {
  const double start = Now();
  const bool clear = bus_.SettleOutstanding(FreshnessDeadline());
  const double end = Now();
  NoteHostStall(start, end, false);
  // Only a real wait for a late reply is worth a line in the timeline.
  if (end - start > 0.0005 || !clear) {
    Trace(-1, TraceKind::kSettle, start, end, clear ? TraceOutcome::kOk : TraceOutcome::kNoReply);
  }
  return clear;
}

void DriveLink::Trace(int drive, TraceKind kind, double start, double end, TraceOutcome outcome) {
  TraceEntry& e = trace_[trace_count_++ % kTraceSize];
  e.start_s = start;
  e.end_s = end;
  e.drive = static_cast<int8_t>(drive);
  e.kind = kind;
  e.outcome = outcome;
}

void DriveLink::FormatTrace(double since, char* out, size_t n) const {
  // "n3 W 3.1, n3 R 2.9, gap 4.0, settle 12.5, n1 W 43.2, n2 R 1.0 no reply" [ms]: each step
  // since `since`, the gaps over 1 ms between them (the thread not on the bus: its period's
  // sleep, computing, or not scheduled).
  static constexpr const char* kKind[] = {"W", "R", "S", "settle", "0x603F"};
  static constexpr const char* kOutcome[] = {"", " no reply", " malformed", " failed"};
  const uint64_t first = trace_count_ > kTraceSize ? trace_count_ - kTraceSize : 0;
  size_t used = 0;
  double prev_end = since;
  bool cut = false;
  for (uint64_t i = first; i < trace_count_; ++i) {
    const TraceEntry& e = trace_[i % kTraceSize];
    if (e.end_s <= since) continue;
    if (i == first && first > 0 && e.start_s > since) cut = true;  // older steps overwritten
    char item[64];
    int len = 0;
    const double gap_ms = (e.start_s - prev_end) * 1e3;
    if (gap_ms > 1.0) len = std::snprintf(item, sizeof item, "gap %.1f, ", gap_ms);
    const size_t kind = static_cast<size_t>(e.kind);
    if (e.drive >= 0) {
      len += std::snprintf(item + len, sizeof item - len, "n%d ", model_.drives.node_ids[e.drive]);
    }
    std::snprintf(item + len, sizeof item - len, "%s %.1f%s", kKind[kind],
                  (e.end_s - e.start_s) * 1e3, kOutcome[static_cast<size_t>(e.outcome)]);
    const int w = std::snprintf(out + used, n - used, "%s%s%s", used ? ", " : "",
                                cut ? "(earlier steps not kept) " : "", item);
    cut = false;
    if (w < 0 || used + static_cast<size_t>(w) >= n) break;
    used += static_cast<size_t>(w);
    prev_end = e.end_s;
  }
}

void DriveLink::NoteHostStall(double start, double end, bool answered) {
  // This thread was not running (docs/DEVICES.md, Timing) when an answered request took
  // kStallOvershootMs longer than the reply timeout (the reply was there; nobody read it), when
  // a wait for bytes returned that much later than asked, or when an operation began that long
  // after the previous one ended (nothing runs between them). Each compares this thread's own
  // clock readings around something that should have been short; intended waits (a late reply
  // waited out, a deadline already passed) count nothing.
  const double overshoot_ms = bus_.TakeWaitOvershoot() * 1e3;
  double ms = overshoot_ms > kStallOvershootMs ? overshoot_ms : 0;
  if (answered && (end - start) * 1e3 > bus_.reply_timeout() * 1e3 + kStallOvershootMs) {
    ms = std::max(ms, (end - start) * 1e3);
  }
  if (last_mark_s_ >= 0 && (start - last_mark_s_) * 1e3 > kStallOvershootMs) {
    ms = std::max(ms, (start - last_mark_s_) * 1e3);
  }
  last_mark_s_ = end;
  if (ms <= 0) return;
  ++host_stalls_;
  host_stall_max_ms_ = std::max(host_stall_max_ms_, ms);
  last_stall_at_s_ = end;
  last_stall_ms_ = ms;
}

DriveLink::Clock::time_point DriveLink::FreshnessDeadline() const {
  // Drives already reported stale are past their budget (the quick stop is out); the others'
  // budgets still run. None left: no limit, waits take their full time.
  double oldest = -1;
  for (int j = 0; j < 3; ++j) {
    if (!stale_reported_[j] && (oldest < 0 || fresh_at_s_[j] < oldest)) oldest = fresh_at_s_[j];
  }
  if (oldest < 0) return Clock::time_point::max();
  return t0_ + std::chrono::duration_cast<Clock::duration>(
                   std::chrono::duration<double>(oldest + model_.drives.stale_limit));
}

void DriveLink::CheckFreshness() {
  const DriveConfig& cfg = model_.drives;
  const double now = Now();
  bool held = hold_ || quick_stop_request_;
  {
    std::lock_guard<PiMutex> lock(mu_);
    held = held || snap_.quick_stopped;
    snap_.late_replies = bus_.late_replies();
    snap_.lost_replies = bus_.lost_replies();
    snap_.retried_exchanges = retries_;
    snap_.host_stalls = host_stalls_;
    snap_.host_stall_max_ms = host_stall_max_ms_;
    snap_.fresh_at_s = fresh_at_s_;
    for (int j = 0; j < 3 && !held; ++j) {
      snap_.max_state_age_ms = std::max(snap_.max_state_age_ms, (now - fresh_at_s_[j]) * 1e3);
    }
  }
  for (int j = 0; j < 3; ++j) {
    const double age = now - fresh_at_s_[j];
    if (stale_reported_[j] || (age < cfg.stale_limit && missed_in_row_[j] < cfg.max_missed)) {
      continue;
    }
    stale_reported_[j] = true;
    // A host stall since the drive's last good reply is named: the drives answered, the host
    // was not there to read them.
    char stall[80] = "";
    if (last_stall_at_s_ > fresh_at_s_[j]) {
      std::snprintf(stall, sizeof stall, "; the host's link thread stalled %.0f ms",
                    last_stall_ms_);
    }
    // Where the time went since the drive's last good reply: the bus steps and the gaps
    // between them, in ms (docs/DEVICES.md, Timing: the timeline).
    char timeline[640] = "";
    FormatTrace(fresh_at_s_[j], timeline, sizeof timeline);
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "EPOS4 node %d: no fresh state for %.0f ms (%d exchange%s missed in a row, "
                  "%llu late and %llu lost replies on the line%s); last: %s; since its last "
                  "good reply [ms]: %s",
                  cfg.node_ids[j], age * 1e3, missed_in_row_[j], missed_in_row_[j] == 1 ? "" : "s",
                  static_cast<unsigned long long>(bus_.late_replies()),
                  static_cast<unsigned long long>(bus_.lost_replies()), stall, last_miss_.c_str(),
                  timeline);
    Event(PlantFault::kDriveTimeout, buf, now);
    quick_stop_request_ = true;
  }
}

void DriveLink::PublishStage(const CycleState& cs) {
  const DriveConfig& cfg = model_.drives;
  std::lock_guard<PiMutex> lock(mu_);
  snap_.applied = cs.applied;
  snap_.motor_commands += cs.sent;
  if (cs.all_ok) {
    snap_.exchange_ms = (Now() - cs.exchange_start) * 1e3;
    snap_.exchange_max_ms = std::max(snap_.exchange_max_ms, snap_.exchange_ms);
  }
  const double mpc = TendonMetersPerCount(cfg);
  bool any = false;
  for (int j = 0; j < 3; ++j) {
    if (!cs.measured[j]) continue;
    snap_.lengths[j] = home_lengths_[j] + (cs.counts[j] - home_counts_[j]) * mpc;
    any = true;
  }
  if (any) snap_.measured_at_s = cs.now;
  // Zero since every drive acknowledged a zero setpoint (or a quick stop went out).
  const bool zero = cs.applied.isZero(0.0);
  double zero_at = -1;
  for (int j = 0; j < 3 && zero; ++j) {
    if (zero_acked_at_s_[j] < 0) {
      zero_at = -1;
      break;
    }
    zero_at = std::max(zero_at, zero_acked_at_s_[j]);
  }
  if (!zero) {
    snap_.zero_since_s = -1;
  } else if (snap_.zero_since_s < 0 && zero_at >= 0) {
    snap_.zero_since_s = zero_at;
  }
}

void DriveLink::StopAllDrives() {
  last_mark_s_ = -1;  // its requests are not timed as host stalls
  {
    std::lock_guard<PiMutex> lock(mu_);
    snap_.applied.setZero();
    snap_.quick_stopped = true;
    snap_.all_enabled = false;
    if (snap_.zero_since_s < 0) snap_.zero_since_s = Now();
  }
  // Every drive gets its quick stop at once: a drive that does not answer must not hold up
  // the others' for a full reply timeout each. Replies that come late are discarded before
  // the next exchange, so that none is taken for another request's.
  const double wait = std::min(model_.drives.reply_timeout, kQuickStopReplyWait);
  bool late = false;
  std::string error;
  // No waiting out a late reply first: the quick stops' answers are not needed, and the line is
  // cleared afterwards, so no late reply is taken for a later request's.
  const bool had_outstanding = bus_.outstanding();
  bus_.SetUrgent(true);
  for (int j = 0; j < 3; ++j) {
    const auto node = static_cast<uint8_t>(model_.drives.node_ids[j]);
    if (!bus_.QuickStop(node, &error, wait) && bus_.failure() == Epos4Bus::Failure::kTimeout) {
      late = true;
    }
  }
  bus_.SetUrgent(false);
  if (late || had_outstanding) bus_.DiscardLateReplies(model_.drives.reply_timeout);
}

}  // namespace tendril::devices
