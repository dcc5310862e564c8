// The connected prototype as a Plant (docs/ARCHITECTURE.md, Threads, docs/DEVICES.md, Fault table):
// three EPOS4 drives pull the tendons, an Aurora measures the tip coil and the obstacle coil. Every
// fault latches HOLD: tendon velocities ramp to zero at the drives' maximum deceleration, the
// drives stay enabled (unless the fault needs a quick stop), the event is logged, and nothing moves
// again until Rearm(). The watchdogs run in the drive thread too, so a stalled planner is covered.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/estimate/homing.h"
#include "core/loop/plant.h"
#include "core/model/robot_model.h"
#include "devices/drive_link.h"
#include "devices/realtime.h"
#include "devices/tracker_link.h"

namespace tendril::devices {

struct PrototypePlantOptions {
  std::string tracker_path;  // serial device of the Aurora (a pty for the emulator)
  std::string motors_path;   // serial device of the EPOS4 line
  NdiTrackerOptions tracker;
  DriveLinkOptions drives;
  double first_frame_timeout = 1.0;  // Start waits this long for a valid tip pose [s]
  // Lower bound on the robot file's drives.reply_timeout [s] (0: the file's value). Device
  // emulators in the same process share the cores with the planner and the UI, so their replies
  // may come later than a real EPOS4's (docs/DEVICES.md, Decisions: Reply timeout).
  double reply_timeout_floor = 0;
  // Home from the tracker at Start and at every Rearm (docs/USER_GUIDE.md, Homing and the
  // backbone observer): the tendon lengths fitted to the tracked tip pose replace the encoders'
  // belief (drives.home_lengths plus increments); a poor fit refuses to start or to re-arm.
  bool home_from_tracker = true;
};

struct PlantEvent {
  PlantFault fault = PlantFault::kNone;
  std::string detail;
  double detected_at_s = 0;  // plant clock
  double hold_at_s = -1;     // velocities reached zero (-1: not yet)
  // The last good input of the link that faulted (the newest accepted tracker frame for a
  // stale or lost tracker; -1 where the fault is a report, not an absence). The fault table's
  // 100 ms run from here (docs/DEVICES.md, "Timing budget").
  double last_good_s = -1;
  bool caused_hold = false;  // the first event of a HOLD; later ones happened while held
};

struct LinkStats {
  uint64_t tracker_frames = 0;
  uint64_t crc_errors = 0;
  uint64_t motor_commands = 0;
  uint64_t reconnects = 0;
  // Latency: the drive period's bus exchange (last, and slowest since start) and the age of the
  // newest tracker pose when the stats were taken (-1: none yet) [ms].
  double drive_exchange_ms = 0;
  double drive_exchange_max_ms = 0;
  double tracker_age_ms = -1;
  // Timing budget per link (docs/DEVICES.md, Timing): replies after the reply timeout, requests
  // never answered; drive exchanges skipped for either, and the oldest drive state seen.
  uint64_t drive_late_replies = 0, drive_lost_replies = 0, drive_missed_exchanges = 0;
  uint64_t drive_retried_exchanges = 0;
  uint64_t tracker_late_replies = 0, tracker_lost_replies = 0;
  double drive_max_state_age_ms = 0;
  // The newest of the three drives' last complete exchanges (plant clock, -1: none) [s].
  double drive_newest_fresh_s = -1;
  // The age of the oldest drive's state when the stats were taken (-1: none yet) [ms]; HOLD at
  // drives.stale_limit (docs/DEVICES.md, Timing).
  double drive_state_age_ms = -1;
  // Drive exchange steps answered but slower than the reply timeout: the host's link thread was
  // not scheduled (a loaded machine), not a drive that was late; the longest [ms].
  uint64_t drive_host_stalls = 0;
  double drive_host_stall_max_ms = 0;
  // The same for the tracker link's thread: its sleep, a wait for bytes, or its work between
  // polls that ran over 10 ms longer than it should have (docs/DEVICES.md, Timing).
  uint64_t tracker_host_stalls = 0;
  double tracker_host_stall_max_ms = 0;
  // Both link threads run under SCHED_FIFO (docs/DEVICES.md, Decisions: Threads).
  bool realtime = false;
};

class PrototypePlant : public Plant {
 public:
  PrototypePlant(const RobotModel& model, PrototypePlantOptions options);
  ~PrototypePlant() override;

  const char* Name() const override { return "prototype"; }
  bool Start(std::string* error) override;
  void Stop() override;
  PlantStatus Read(PlantReading* reading) override;
  PlantStatus Command(const VecQ& qdot, double dt) override;
  bool measures_model_tip() const override { return false; }

  // Operator re-arm: needs a valid tracker frame after the last fault and every drive enabled
  // (fault reset done here). False with *error saying what is still wrong.
  bool Rearm(std::string* error);
  // Quick stop of all axes within one drive period, latched until Rearm().
  void EStop();
  bool held() const;
  double Now() const;
  std::vector<PlantEvent> events() const;
  // How many events events() would return, and whether any has its HOLD time yet: lets a
  // caller copy them only when they changed.
  size_t event_count() const;
  int holds_reached() const;
  LinkStats stats() const;
  // The last homing from the tracker (Start or Rearm); ok = false before the first.
  HomingResult last_homing() const;

 private:
  // Collects link events and checks the frame-age watchdog; latches HOLD.
  void Monitor();
  void Latch(PlantFault fault, const std::string& detail, double now, double last_good_s = -1);
  // Fits the tendons to the newest tracked tip pose and re-homes the drives on them; false with
  // *error (what was refused and why) when the fit is poor.
  bool HomeFromTip(const char* when, std::string* error);

  const RobotModel model_;
  const PrototypePlantOptions options_;
  const std::chrono::steady_clock::time_point t0_;
  std::unique_ptr<TrackerLink> tracker_;
  std::unique_ptr<DriveLink> drives_;
  bool started_ = false;

  mutable PiMutex mu_;  // priority inheritance: shared with normal threads (realtime.h)
  bool held_ = false;
  PlantStatus hold_status_;
  std::vector<PlantEvent> events_;
  int hold_event_ = -1;               // index of the event that caused the current HOLD
  int holds_reached_ = 0;             // HOLDs whose standstill time is known
  double fault_cleared_after_s_ = 0;  // re-arm needs a frame newer than this
  HomingResult homing_;
};

}  // namespace tendril::devices
