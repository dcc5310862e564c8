// What crosses between the UI thread and the planner worker (docs/ARCHITECTURE.md, Threads:
// one sync point): a command struct of operator intents going in, an immutable snapshot coming out.
// Plain data only; no GL, no GLFW, no ImGui.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/loop/reach_verdict.h"
#include "core/loop/simulation.h"
#include "core/planner/planner.h"
#include "core/planner/planner_params.h"
#include "core/world/obstacle.h"
#include "core/world/scenario.h"

namespace tendril::app {

// How the target moves. Positions are world frame [m]; speeds along the path [m/s].
enum class TargetMode {
  kScenario,  // as the scenario file says (TargetSpec)
  kStatic,    // fixed at `position`
  kLine,      // back and forth between `position` and `end`
  kCircle,    // around `position` with `radius`, in the plane normal to `axis`
  kVelocity,  // integrates `velocity` (gamepad), starting from `position`
  kCount
};
// The modes' names in events and the GUI's list, [i] for the mode of value i (one table:
// planner_worker.cc).
const char* const* TargetModeNames();
const char* TargetModeName(TargetMode mode);

struct TargetMotion {
  TargetMode mode = TargetMode::kScenario;
  Vec3 position = Vec3::Zero();
  Vec3 end = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 0.03;
  double speed = 0.01;
  Vec3 velocity = Vec3::Zero();
  // kVelocity: the motion stops after this long [s of run time], however late the sender's
  // stop comes (an interface twist's ttl: the deadman held by the worker itself).
  double duration = std::numeric_limits<double>::infinity();
  // Target position `t` seconds after the motion started.
  Vec3 At(double t) const;
};

// UI -> planner. Fields left empty change nothing; PlannerWorker::Submit merges edits into one
// pending command that the worker swaps out at the top of its next cycle.
struct WorkerCommand {
  std::optional<TargetMotion> target;
  // The whole set as the operator sees it now (each `center` is where it is now, whatever its
  // `time`); replaces the world's. `dragged` marks the one a drag holds.
  std::optional<std::vector<WorldObstacle>> obstacles;
  // The target/obstacle edit is a step of a mouse drag: the recording marks the drag's start
  // and its drop (the next edit without this flag), not each of its frames.
  bool drag = false;
  std::optional<PlannerParams> params;
  std::optional<bool> paused;
  int steps = 0;                // single steps to run while paused
  bool reset = false;           // restart the run from the initial state with the world as edited
  std::optional<double> speed;  // simulated seconds per wall second, in [0.05, 4]
  bool hold = false;            // operator e-stop: HOLD
  bool rearm = false;           // leave HOLD
  // Switch the plant (between cycles, only at rest): "sim", "emulator" (the built-in device
  // emulators over pseudo-terminals) or "prototype" (plant_tracker / plant_motors devices).
  std::optional<std::string> plant;
  std::string plant_tracker, plant_motors;
  std::shared_ptr<const Scenario> load;  // replace the scenario and restart
  // Record from the next cycle on to this file, a recording of its own that starts with the
  // live world (docs/CONVENTIONS.md, Recordings: failures); "" changes nothing.
  std::string record_to;
  // Who sent it, recorded with the events it causes ("" the window; "network" the network
  // interface, docs/INTERFACE.md, Recording). Of merged edits, the last sender that set it.
  std::string source;
};

// Timing of the worker loop, measured on the steady clock.
struct WorkerTiming {
  double rate_hz = 0;              // nominal loop rate
  double achieved_hz = 0;          // loop iterations per second over the last second
  double cycle_us = 0;             // last planning step (plan + plant) [us]
  double cycle_p99_us = 0;         // since start or reset
  double period_error_p50_us = 0;  // |actual period - nominal| since start or reset
  double period_error_p99_us = 0;
  double period_error_max_us = 0;
  long long period_error_max_loop = 0;  // loop iteration where the largest error happened
  long long overruns = 0;               // iterations that woke later than one full period
  long long loops = 0;                  // loop iterations since start or reset
  bool realtime = false;                // the thread runs under SCHED_FIFO
  bool memory_locked = false;           // the process's memory is locked (mlockall)
  long long lock_misses = 0;            // sync points the worker skipped (the UI held the lock)
};

// Why the system holds, in fixed buffers so that a publication copies it without allocating
// (docs/ARCHITECTURE.md, Threads): the cause that latched the HOLD as the simulation logged it.
// Its name and re-arm hint are the cause table's (HoldCauseName, RearmHint: core/loop/events.h).
struct HoldReason {
  HoldCause cause = HoldCause::kNone;  // kNone when not holding, or held after a start
  char detail[192] = "";
  double detected_s = -1;  // simulated time the planner saw it [s]
  void Set(const LoggedEvent& e);
  void Clear();
};

// The worker's global guide as the UI shows it (docs/CONVENTIONS.md, Global guide: in the loop).
// Fixed capacity, so that a publication allocates nothing.
struct GuideView {
  static constexpr int kMaxTipPoints = 256;
  bool active = false;     // the parameters say guide: global
  bool planning = false;   // a request is with the guide thread
  bool following = false;  // a path is in effect
  int plans = 0;           // results the worker received
  int failures = 0;        // of them, without a path or refused by the re-check
  double last_plan_ms = 0;
  char message[96] = {};  // the last result: "plan: 42 waypoints" or why there is no path
  uint64_t path_seq = 0;  // changes with the path in effect
  int tip_points = 0;     // of tip_curve; a longer curve is subsampled
  std::array<Vec3, kMaxTipPoints> tip_curve;  // the path's tip positions, world [m]
  // A few of the path's waypoints, drawn as ghost arms (core/guide/ghost_waypoints.h picks them);
  // copied when path_seq changes (ghost_seq is the path they belong to).
  static constexpr int kMaxGhosts = 4;
  uint64_t ghost_seq = 0;
  int ghosts = 0;
  std::array<VecQ, kMaxGhosts> ghost_q;  // actuator states [m, rad]
};

// Planner -> UI: everything the UI draws, copied out of the simulation at one instant.
// What the planner plans on (docs/USER_GUIDE.md, Homing and the backbone observer): the model's
// state or an estimator's, and the estimator's last report. Fixed size: filled every publication.
struct SnapshotEstimate {
  const char* mode = "model";      // the estimator's Name() (static storage), "model" for none
  Vec3 innovation = Vec3::Zero();  // the last tracker frame's tip innovation, world [m]
  double sigma = 0;                // sqrt of the mean variance of the estimated offsets [m]
  double disagreement = 0;         // the last frame's distance from the model's tip [m]
};

struct Snapshot {
  uint64_t seq = 0;              // increases with every publication
  uint64_t applied_command = 0;  // last Submit() number this state reflects
  double time_s = 0;             // simulated time [s]
  long long cycle = 0;
  // The live scenario: robot, the world as edited referenced to t = 0, the live parameters.
  std::shared_ptr<const Scenario> scenario;
  PlannerParams params;

  VecQ q;                      // actuator state [m, rad]
  Vec3 tip = Vec3::Zero();     // measured tip, world [m]
  Vec3 target = Vec3::Zero();  // x_d, world [m]
  TargetMotion target_motion;
  std::vector<Vec3> backbone;  // samples_per_segment * N + 1 points, base first [m]
  int samples_per_segment = 0;
  std::vector<Iso3> segment_ends;        // world frame of each segment's end (z along the tangent)
  std::vector<PspDiagnostics> psps;      // with repulsive velocities v_rep [m/s]
  std::vector<WorldObstacle> obstacles;  // as of time_s
  // Body surface to obstacle surface, per obstacle [m]: spheres in this snapshot's state; every
  // other kind exactly, measured off the cycle in the state of snapshot `clearance_seq` (a few
  // milliseconds earlier; NaN until its first measurement after an add or delete).
  std::vector<double> obstacle_clearance;
  // Per obstacle, with its clearance: unit, world, from the body's nearest backbone point toward
  // the obstacle's nearest surface point; zero for spheres (toward the centre is that) and where
  // not measured.
  std::vector<Vec3> obstacle_direction;
  uint64_t clearance_seq = 0;
  std::vector<double> tendon_strain;  // signed (l - L) / (zeta L), 3 per segment; |.| > 1 violates

  double w = 0;               // w(x) (eq. 13)
  Vec3 v_att = Vec3::Zero();  // attractive tip velocity [m/s]
  double tip_error = 0;       // |x_e - x_d| [m]
  ReachVerdict reach;         // whether the target is reached, and if not the likely reason
  double min_clearance = 0;   // over obstacle_clearance [m] (large when there are none)
  double tip_condition = 0;   // condition number of J_e J_e^T
  double tip_damping = 0;
  int active_repulsions = 0;
  double slowdown_scale = 1;           // whole-body slowdown of the goal velocity (1 = none)
  bool local_minimum = false;          // a local minimum is detected now
  bool escaping = false;               // the circulation escape is active
  long long local_minimum_events = 0;  // since the run started
  // Since the run started.
  double run_min_clearance = 0;
  long long collisions = 0;
  double max_strain = 0;
  long long limit_violations = 0;
  SnapshotEstimate estimate;
  std::vector<Vec3> estimated_backbone;  // the estimator's belief, sampled as `backbone`; or empty

  // The recording failed (docs/CONVENTIONS.md, Recordings: failures): what `run` would print;
  // "" while it records or none is on.
  char recording_failure[384] = "";
  // The file being recorded to, or the one that failed; "" when none was asked for.
  char recording_path[512] = "";
  std::string plant = "sim";  // the plant the planner drives
  std::string plant_devices;  // its serial devices ("" for the simulator)
  // Device links (prototype or emulator): counts since the plant started, on its clock; all
  // defaults for the simulated plant. The HOLD limit on the drive state's age [ms].
  LinkStats link;
  double drive_stale_limit_ms = 0;
  double plant_time_s = 0;
  bool holding = false;
  HoldReason hold;  // while holding
  bool paused = false;
  double speed = 1;
  std::vector<LoggedEvent> events;  // most recent last (HOLD causes and operator actions)
  uint64_t events_seq = 0;          // changes whenever `events` does
  WorkerTiming timing;
  GuideView guide;
};

}  // namespace tendril::app
