// The planner in a worker thread at a fixed rate (docs/ARCHITECTURE.md, Threads). It owns the
// Simulation; the UI talks to it only through Submit() (intents merged into one pending command,
// swapped out at the top of each cycle) and Latest() (the last immutable snapshot). Neither side
// ever waits for the other beyond a pointer swap. Its parts: the loop timing (worker_loop.h),
// the plant handling (worker_plant.h), snapshots from a pool (snapshot_pool.h, filled in
// snapshot_builder.cc); a cycle without a command allocates nothing and does no file I/O.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "app/plant/link_record.h"
#include "app/plant/rearm.h"
#include "app/worker/clearance_thread.h"
#include "app/worker/guide_thread.h"
#include "app/worker/loop_stats.h"
#include "app/worker/snapshot_pool.h"
#include "app/worker/worker_plant.h"
#include "app/worker/worker_types.h"
#include "core/model/kinematics.h"
#include "core/record/recording.h"

namespace tendril::app {

struct WorkerOptions {
  double rate_hz = 1000;         // loop rate; each loop runs `speed` simulation steps on average
  double publish_hz = 250;       // snapshot rate (also after every applied command)
  bool paused = false;           // start paused
  int samples_per_segment = 24;  // backbone samples in the snapshot
  int max_events = 16;           // events kept in the snapshot
  double overrun_hold_ms = 0;    // HOLD when a cycle wakes this late; 0 = never (simulated plant)
  int realtime_priority = 0;     // SCHED_FIFO priority of the thread (best effort); 0 = normal
  bool lock_memory = true;       // mlockall where permitted (devices/realtime.h)
  std::string record_path;       // record every cycle and event here (empty: no recording)
  // The recording goes through a ring of this many bytes, written to the file by its own
  // thread every record_drain_s (RecordingWriter::StartBackgroundWrites): about 6 s of cycles.
  size_t record_ring_bytes = size_t{2} << 20;
  double record_drain_s = 0.05;
  // Called on the worker thread at the end of every loop iteration, for tests that measure the
  // cycle from inside (allocation counts). Must not block.
  std::function<void()> after_cycle;
};

class PlannerWorker {
 public:
  PlannerWorker(const Scenario& scenario, const WorkerOptions& options);
  ~PlannerWorker();  // stops the thread
  PlannerWorker(const PlannerWorker&) = delete;
  PlannerWorker& operator=(const PlannerWorker&) = delete;

  // Starts the plant and the thread; false with *error when the plant cannot start.
  bool Start(std::string* error);
  // Stops the thread (joins) and the plant. Safe to call twice.
  void Stop();
  bool running() const { return thread_.joinable(); }

  // Merges an edit into the pending command; returns its number, which snapshots echo in
  // applied_command once the worker has applied it. Callable from any thread.
  uint64_t Submit(const std::function<void(WorkerCommand*)>& edit);
  // The last published snapshot (never null after construction).
  std::shared_ptr<const Snapshot> Latest() const;

 private:
  void Run();
  void ApplyCommand(WorkerCommand* cmd);
  void ApplyObstacles(const std::vector<WorldObstacle>& set, bool drag);
  void ApplyTarget(const TargetMotion& motion, bool drag);
  void StepSimulation();
  void Publish();     // before the thread runs
  bool TryPublish();  // in the thread: false (nothing published) when the UI holds the lock
  void Event(EventKind kind, const std::string& detail);
  void LogEvent(LoggedEvent event);        // into events_ (no recording)
  void PollRearm();                        // between cycles: the re-arm request's progress
  void RecordTo(const std::string& path);  // the recording goes on in `path` (worker_recording.cc)
  void UpdateHoldReason();                 // hold_ from the simulation's current HOLD
  std::shared_ptr<const Scenario> LiveScenario() const;

  // The global guide between cycles (worker_guide.cc): results adopted, requests handed out.
  void GuideBetweenCycles();
  void RequestGuide();
  void AdoptGuide(const GuideResult& result);
  void FillGuide(Snapshot* s) const;

  // Snapshot building (snapshot_builder.cc): a pooled snapshot filled in named parts.
  std::shared_ptr<const Snapshot> MakeSnapshot(uint64_t seq);
  void FillSnapshot(uint64_t seq, Snapshot* s);
  void FillState(Snapshot* s);              // time, command echo, q, tip, target
  void FillWorld(Snapshot* s);              // obstacles now and the body's clearance to each
  void FillSceneClearance(Snapshot* s);     // FillWorld: the non-spheres' from their thread
  void FillDiagnostics(Snapshot* s) const;  // strains, planner outputs, run metrics
  void FillPlant(Snapshot* s) const;        // plant name, devices and link statistics
  void FillStatus(Snapshot* s) const;       // hold, pause, speed, events, timing

  WorkerOptions options_;

  // Owned by the worker thread once started (the constructor and Stop touch them otherwise).
  std::unique_ptr<Simulation> sim_;
  Scenario initial_;  // the scenario as loaded, for reset
  TargetMotion target_motion_;
  double target_motion_start_ = 0;       // simulated time the motion started [s]
  Vec3 velocity_target_ = Vec3::Zero();  // integrated position in kVelocity mode
  bool paused_ = false;
  bool dragging_ = false;  // the last world edit was a step of a drag
  int pending_steps_ = 0;
  double speed_ = 1;
  double step_credit_ = 0;
  uint64_t applied_command_ = 0;
  std::string command_source_;  // ApplyCommand: the command's source, added to its events
  mutable std::shared_ptr<const Scenario> scenario_copy_;  // refreshed when the world changes
  std::vector<LoggedEvent> events_;
  uint64_t events_seq_ = 0;  // changes with events_
  size_t faults_seen_ = 0;
  HoldReason hold_;     // the cause that latched the current HOLD
  int holds_seen_ = 0;  // sim_->hold_count() when hold_ was set
  LoopStats stats_;
  bool realtime_ = false;  // SCHED_FIFO granted
  bool memory_locked_ = false;
  long long lock_misses_ = 0;  // sync points skipped because the UI held the lock
  uint64_t publish_seq_ = 0;
  // The global guide (worker thread only).
  GuideThread guide_thread_;
  uint64_t guide_generation_ = 0;  // increases with every new Simulation
  bool guide_in_flight_ = false;
  double guide_next_request_s_ = 0;  // simulated time [s]
  int guide_plans_ = 0, guide_failures_ = 0;
  double guide_last_ms_ = 0;
  char guide_message_[96] = {};
  uint64_t guide_path_seq_ = 0;

  SnapshotPool pool_{4, 64};  // before latest_: destroyed after it

  // The sync points.
  mutable std::mutex command_mutex_;
  WorkerCommand pending_;
  uint64_t submitted_ = 0;
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const Snapshot> latest_;

  KinematicsWorkspace snapshot_kin_;  // the snapshot's kinematics pass
  // The scene obstacles' exact clearances, measured on their own thread (FillSceneClearance).
  ClearanceThread clearance_thread_;
  ClearanceResult scene_clearance_;  // the last measurement taken from it
  RecordingWriter recorder_;
  char recording_failure_[384] = {};  // set once the recording failed (Snapshot's)
  char recording_before_[384] = {};   // RecordTo: what became of the last file that recorded
  LinkRecorder link_recorder_;        // device plants: their link counts into the recording
  WorkerPlant plant_;                 // worker thread only (opened in Start, closed in Stop)
  Rearm rearm_;                       // the operator's re-arm while the plant works on it

  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace tendril::app
