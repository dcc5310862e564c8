#include "devices/prototype_plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/model/tendon_routing.h"

namespace tendril::devices {
namespace {

RobotModel WithReplyTimeoutFloor(RobotModel model, double floor_s) {
  model.drives.reply_timeout = std::max(model.drives.reply_timeout, floor_s);
  return model;
}

// The drive link's tendon lengths are motor-side: a motor at length l pulls its tendon by L - l.
// With a `routing` block the planner's lengths are those pulls through the routing
// (docs/CALIBRATION.md, The model); without one they are the motor lengths themselves.
Vec3 PlannerFromMotor(const RobotModel& m, const Vec3& motor) {
  if (m.routing.empty()) return motor;
  const double L = m.segments[0].normal_length;
  VecQ pulls(3), q;
  for (int j = 0; j < 3; ++j) pulls[j] = L - motor[j];
  if (!LengthsFromPulls(m, m.routing, pulls, false, m.NeutralQ(), &q)) return motor;
  return q.segment<3>(TendonIndex(0, 0));
}

Vec3 MotorFromPlanner(const RobotModel& m, const Vec3& planner) {
  if (m.routing.empty()) return planner;
  VecQ q = m.NeutralQ(), pulls;
  q.segment<3>(TendonIndex(0, 0)) = planner;
  PullsFromLengths(m, m.routing, q, &pulls);
  return Vec3::Constant(m.segments[0].normal_length) - pulls.head<3>();
}

}  // namespace

PrototypePlant::PrototypePlant(const RobotModel& model, PrototypePlantOptions options)
    : model_(WithReplyTimeoutFloor(model, options.reply_timeout_floor)),
      options_(std::move(options)),
      t0_(std::chrono::steady_clock::now()) {}

PrototypePlant::~PrototypePlant() { Stop(); }

double PrototypePlant::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

bool PrototypePlant::Start(std::string* error) {
  Stop();
  if (model_.num_segments() != 1) {
    *error = "prototype plant: robot '" + model_.name + "' has " +
             std::to_string(model_.num_segments()) + " segments; the prototype has 1";
    return false;
  }
  tracker_ = std::make_unique<TrackerLink>(model_, options_.tracker, t0_);
  drives_ = std::make_unique<DriveLink>(model_, options_.drives, t0_);
  if (!tracker_->Start(options_.tracker_path, error)) return false;
  if (!drives_->Start(options_.motors_path, error)) {
    tracker_->Stop();
    return false;
  }
  // Read the state back before any motion: a valid tip pose must arrive.
  const double until = Now() + options_.first_frame_timeout;
  while (!tracker_->Get().valid && Now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!tracker_->Get().valid) {
    *error = "tracker " + options_.tracker_path + ": no valid tip pose within " +
             std::to_string(options_.first_frame_timeout) + " s after TSTART";
    drives_->Stop();
    tracker_->Stop();
    return false;
  }
  if (options_.home_from_tracker && !HomeFromTip("start", error)) {
    drives_->Stop();
    tracker_->Stop();
    return false;
  }
  tracker_->TakeEvents();
  {
    std::lock_guard<PiMutex> lock(mu_);
    held_ = false;
    hold_status_ = PlantStatus();
    hold_event_ = -1;
  }
  drives_->SetTickHook([this] { Monitor(); });
  started_ = true;
  return true;
}

bool PrototypePlant::HomeFromTip(const char* when, std::string* error) {
  const TrackerLink::Snapshot t = tracker_->Get();
  const DriveLink::Snapshot d = drives_->Get();
  VecQ prior = model_.NeutralQ();
  prior.segment<3>(TendonIndex(0, 0)) = PlannerFromMotor(model_, d.lengths);
  TipPose pose;
  pose.position = t.tip;
  pose.axis = t.tip_axis;
  HomingResult h = HomeFromTracker(model_, prior, pose);
  if (!h.ok) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "homing from the tracker at %s refused (tracked tip %.1f mm",
                  when, 1e3 * h.prior_tip_error);
    std::string why = h.reason;
    const std::string prefix = "homing refused: ";
    if (why.compare(0, prefix.size(), prefix) == 0) why.erase(0, prefix.size());
    *error = std::string(buf) + " from the encoders' model tip): " + why;
    std::lock_guard<PiMutex> lock(mu_);
    homing_ = std::move(h);
    return false;
  }
  drives_->Rehome(MotorFromPlanner(model_, h.q.segment<3>(TendonIndex(0, 0))));
  std::lock_guard<PiMutex> lock(mu_);
  homing_ = std::move(h);
  return true;
}

HomingResult PrototypePlant::last_homing() const {
  std::lock_guard<PiMutex> lock(mu_);
  return homing_;
}

void PrototypePlant::Stop() {
  if (drives_) drives_->Stop();
  if (tracker_) tracker_->Stop();
  drives_.reset();
  tracker_.reset();
  started_ = false;
}

void PrototypePlant::Latch(PlantFault fault, const std::string& detail, double now,
                           double last_good_s) {
  // Called with mu_ held.
  PlantEvent e;
  e.fault = fault;
  e.detail = detail;
  e.detected_at_s = now;
  e.last_good_s = last_good_s;
  fault_cleared_after_s_ = now;
  if (!held_) {
    held_ = true;
    hold_status_ = {fault, detail};
    e.caused_hold = true;
    drives_->SetHold(true);
    if (events_.size() < 1000) {
      events_.push_back(e);
      hold_event_ = static_cast<int>(events_.size()) - 1;
    }
    return;
  }
  // While held, log each kind once per HOLD, not every cycle.
  for (size_t i = hold_event_ < 0 ? 0 : hold_event_; i < events_.size(); ++i) {
    if (events_[i].fault == fault) return;
  }
  if (events_.size() < 1000) events_.push_back(e);
}

void PrototypePlant::Monitor() {
  if (!tracker_ || !drives_) return;
  const auto tracker_events = tracker_->TakeEvents();
  const auto drive_events = drives_->TakeEvents();
  const TrackerLink::Snapshot t = tracker_->Get();
  const DriveLink::Snapshot d = drives_->Get();
  const double now = Now();
  std::lock_guard<PiMutex> lock(mu_);
  for (const auto& e : tracker_events) Latch(e.fault, e.detail, e.at_s);
  for (const auto& e : drive_events) Latch(e.fault, e.detail, e.at_s);
  // Frame age: no accepted frame for max_frame_age. Replies still coming -> stale counter.
  const double age = now - t.pose_at_s;
  if (age > model_.tracker.max_frame_age) {
    char buf[224];
    // Healthy polling answers every few ms; a reply within 30 ms means the device talks.
    const bool stale = t.reply_at_s >= 0 && now - t.reply_at_s < 0.03;
    DescribeTrackerAbsence(t, now, stale, buf, sizeof buf);
    if (stale) {
      Latch(PlantFault::kTrackerStale, buf, now, t.pose_at_s);
    } else {
      Latch(PlantFault::kTrackerLost, buf, now, t.pose_at_s);
    }
  }
  if (held_ && hold_event_ >= 0 && events_[hold_event_].hold_at_s < 0 && d.zero_since_s >= 0) {
    events_[hold_event_].hold_at_s = std::max(d.zero_since_s, events_[hold_event_].detected_at_s);
    ++holds_reached_;
  }
}

PlantStatus PrototypePlant::Read(PlantReading* reading) {
  if (!started_) return {PlantFault::kTrackerLost, "prototype plant: not started"};
  Monitor();
  const TrackerLink::Snapshot t = tracker_->Get();
  const DriveLink::Snapshot d = drives_->Get();
  reading->time_s = Now();
  reading->q = model_.NeutralQ();
  reading->q.segment<3>(TendonIndex(0, 0)) = PlannerFromMotor(model_, d.lengths);
  const bool fresh = t.valid && reading->time_s - t.pose_at_s <= model_.tracker.max_frame_age;
  reading->tip_measured = fresh;
  reading->tip = t.tip;
  // The coil is `tip_marker_offset` beyond the backbone's end (docs/CALIBRATION.md).
  if (model_.tracker.tip_marker_offset != 0) {
    reading->tip -= model_.tracker.tip_marker_offset * t.tip_axis;
  }
  reading->tip_axis_measured = fresh;
  reading->tip_axis = t.tip_axis;
  reading->tip_time_s = t.pose_at_s;
  reading->num_tracked_obstacles = fresh && t.obstacle_valid ? 1 : 0;
  reading->tracked_obstacles[0] = t.obstacle;
  std::lock_guard<PiMutex> lock(mu_);
  return held_ ? hold_status_ : PlantStatus();
}

PlantStatus PrototypePlant::Command(const VecQ& qdot, double /*dt*/) {
  if (!started_) return {PlantFault::kBadCommand, "prototype plant: not started"};
  // A non-finite or mis-sized command never reaches a drive.
  Vec3 v = Vec3::Zero();
  std::string bad;
  if (qdot.size() != model_.dof()) {
    bad = "command has " + std::to_string(qdot.size()) + " entries, robot has " +
          std::to_string(model_.dof());
  } else {
    for (int i = 0; i < model_.dof() && bad.empty(); ++i) {
      if (!std::isfinite(qdot[i])) bad = "non-finite command qdot[" + std::to_string(i) + "]";
    }
    for (int j = 0; j < 3; ++j) v[j] = qdot[TendonIndex(0, j)];
  }
  if (!bad.empty()) {
    drives_->SetRequested(Vec3::Zero());
    std::lock_guard<PiMutex> lock(mu_);
    Latch(PlantFault::kBadCommand, bad, Now());
    return hold_status_;
  }
  // The routing is linear in the lengths: the motors' rates are its difference quotient.
  if (!model_.routing.empty()) {
    const Vec3 n = model_.NeutralQ().segment<3>(TendonIndex(0, 0));
    v = MotorFromPlanner(model_, n + v) - MotorFromPlanner(model_, n);
  }
  // Velocity clamp here; slew limit, HOLD ramp and tendon limits in the drive thread.
  const double vmax = model_.limits.tendon_speed;
  for (int j = 0; j < 3; ++j) v[j] = std::clamp(v[j], -vmax, vmax);
  drives_->SetRequested(v);
  std::lock_guard<PiMutex> lock(mu_);
  return held_ ? hold_status_ : PlantStatus();
}

bool PrototypePlant::Rearm(std::string* error) {
  if (!started_) {
    *error = "prototype plant: not started";
    return false;
  }
  Monitor();
  const TrackerLink::Snapshot t = tracker_->Get();
  double cleared_after = 0;
  {
    std::lock_guard<PiMutex> lock(mu_);
    cleared_after = fault_cleared_after_s_;
  }
  if (!t.valid || t.pose_at_s <= cleared_after ||
      Now() - t.pose_at_s > model_.tracker.max_frame_age) {
    *error = std::string("tracker: no valid frame since the last fault") +
             (t.connected ? "" : " (reconnecting)");
    return false;
  }
  drives_->SetRequested(Vec3::Zero());
  // The arm may have moved while held (friction, an operator's hand): home again first.
  if (options_.home_from_tracker && !HomeFromTip("re-arm", error)) return false;
  if (!drives_->Rearm(error)) return false;
  drives_->TakeEvents();
  tracker_->TakeEvents();
  std::lock_guard<PiMutex> lock(mu_);
  held_ = false;
  hold_status_ = PlantStatus();
  hold_event_ = -1;
  drives_->SetHold(false);
  return true;
}

void PrototypePlant::EStop() {
  if (!drives_) return;
  drives_->QuickStopAll();
  std::lock_guard<PiMutex> lock(mu_);
  Latch(PlantFault::kBadCommand, "e-stop by operator", Now());
}

bool PrototypePlant::held() const {
  std::lock_guard<PiMutex> lock(mu_);
  return held_;
}

std::vector<PlantEvent> PrototypePlant::events() const {
  std::lock_guard<PiMutex> lock(mu_);
  return events_;
}

size_t PrototypePlant::event_count() const {
  std::lock_guard<PiMutex> lock(mu_);
  return events_.size();
}

int PrototypePlant::holds_reached() const {
  std::lock_guard<PiMutex> lock(mu_);
  return holds_reached_;
}

LinkStats PrototypePlant::stats() const {
  LinkStats s;
  if (tracker_) {
    const auto t = tracker_->Get();
    s.tracker_frames = t.frames;
    s.crc_errors = t.corrupt;
    s.reconnects = t.reconnects;
    s.tracker_late_replies = t.late_replies;
    s.tracker_lost_replies = t.lost_replies;
    if (t.pose_at_s >= 0) s.tracker_age_ms = (Now() - t.pose_at_s) * 1e3;
    s.tracker_host_stalls = t.host_stalls;
    s.tracker_host_stall_max_ms = t.host_stall_max_ms;
    s.realtime = t.realtime;
  }
  if (drives_) {
    const auto d = drives_->Get();
    s.motor_commands = d.motor_commands;
    s.drive_exchange_ms = d.exchange_ms;
    s.drive_exchange_max_ms = d.exchange_max_ms;
    s.drive_late_replies = d.late_replies;
    s.drive_lost_replies = d.lost_replies;
    s.drive_missed_exchanges = d.missed_exchanges;
    s.drive_retried_exchanges = d.retried_exchanges;
    s.drive_max_state_age_ms = d.max_state_age_ms;
    s.drive_host_stalls = d.host_stalls;
    s.drive_host_stall_max_ms = d.host_stall_max_ms;
    s.realtime = s.realtime && d.realtime;
    s.drive_newest_fresh_s = *std::max_element(d.fresh_at_s.begin(), d.fresh_at_s.end());
    const double oldest = *std::min_element(d.fresh_at_s.begin(), d.fresh_at_s.end());
    if (oldest >= 0) s.drive_state_age_ms = (Now() - oldest) * 1e3;
  }
  return s;
}

}  // namespace tendril::devices
