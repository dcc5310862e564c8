// Recordings of runs: every cycle's state, world and planner diagnostics, plus events (faults,
// drags, parameter changes, plant switches), in a compact versioned binary file.
//
// Layout (little-endian): magic "TENDRILR", u32 version, u32 header length, header text (YAML:
// robot, scenario, planner, build, dof, dt, and the whole scenario file), then records
// [u8 type][u32 payload length][payload][u32 CRC-32 of payload]. A file cut short by a crash or
// a kill reads back up to its last whole record.
//
// Record types: 1 cycle, 2 event, 3 scenario (version 2: the operator loaded another scenario;
// payload [f64 time][u32 length][the header's YAML minus build], and the cycles after it run
// under it), 4 planner parameters (version 2: the operator changed them; payload [f64 time]
// [u32 length][a scenario's `planner:` flow map, every number exact]), 6 device link counts
// (device plants only, once a simulated second and when the plant stops; payload [f64 time]
// [u16 n][n f64 values in RecordedLinkRows()'s order], a reader takes the values it knows and skips
// the rest; see docs/DEVICES.md, Timing), 8 estimate (only in runs whose planner planned on an
// estimator, right after its cycle: [f64 time][u16 n][n f64: the state the planner used][3 f64
// tip innovation][f64 model disagreement][f64 offset sigma][u8 mismatch]; docs/USER_GUIDE.md,
// Homing and the backbone observer), 9 guide path and 10 guide carrot (only in runs with `guide:
// global`; docs/CONVENTIONS.md, Recordings: the path in effect whenever it changes, before the
// cycle it is first in effect for, and right after each cycle the carrot PlanStep followed).
// 11 obstacle table (only when the world is not just the cycle's spheres numbered in order: an
// obstacle of another kind, or ids that are not 0, 1, ...; docs/CONVENTIONS.md, Recordings):
// [f64 time][u16 n][n obstacles, record_fields.h ObstacleFields], the world as the planner saw
// it, written before the cycle it is first true for whenever it changed, and again after a
// reset; the cycle's spheres are its sphere-kind obstacles in order.
// 12 tip axis (only cycles whose plant measured the tracker coil's axis: device plants, the
// realistic plant): [f64 time][3 f64 the axis, world frame][f64 the tracker frame's time],
// right after its cycle; the cycle's tip is the backbone's end as ever (docs/CALIBRATION.md,
// Data).
// Version 1 files have the same layout without scenario and parameter records. Version 3 (the
// default) has the same records in zstd blocks after the header (core/record/block_codec.h):
// a file cut anywhere reads back to its last whole block.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/loop/simulation.h"
#include "core/planner/planner.h"
#include "core/record/record_sink.h"
#include "core/world/obstacle.h"

namespace tendril {

// Written by default (compressed blocks); kUncompressedRecordingVersion: records as they are.
inline constexpr unsigned kRecordingVersion = 3;
inline constexpr unsigned kUncompressedRecordingVersion = 2;

// The file's header: the scenario the recording started with (Recording::scenarios[0]).
struct RecordingHeader {
  unsigned version = kRecordingVersion;  // of the file read
  std::string robot;
  std::string scenario;  // scenario name
  std::string planner;   // method name at the start
  std::string build;     // "tendril <version>"
  int dof = 0;
  double dt = 0;
  std::string scenario_yaml;  // the scenario as a loadable file (ScenarioToYaml)
};

struct RecordedCycle {
  double time = 0;
  VecQ q;
  VecQ qdot;
  Vec3 tip = Vec3::Zero();
  Vec3 target = Vec3::Zero();
  std::vector<Obstacle> obstacles;
  double w = 0;
  double min_rho = 0;
  int active_repulsions = 0;
  bool hold = false;
  // The tracker coil's axis measured in this cycle (record type 12; world frame, unit), and the
  // time of the tracker frame the cycle's tip and axis are from.
  bool tip_axis_measured = false;
  Vec3 tip_axis = Vec3::UnitZ();
  double tip_frame_time = -1;
};

struct RecordedEvent {
  double time = 0;
  EventKind kind = EventKind::kUnknown;  // kUnknown: a name this build does not know
  std::string name;                      // as in the file: EventKindName(kind) if known
  std::string detail;
  size_t cycle_index = 0;  // cycles in the file before this event
};

// The device links' timing budget at one instant (docs/DEVICES.md, Timing): counts since the
// plant started, and the ages then.
struct RecordedLink {
  double time = 0;  // simulation time [s]
  // The fields a recording keeps (LinkStatsRow::record; later ones are defaults in older
  // recordings, the others always).
  LinkStats stats;
  size_t cycle_index = 0;  // cycles in the file before this record
};

// A scenario a part of the recording ran under: the header's, then one per "load" event.
struct RecordedScenario {
  size_t first_cycle = 0;  // index in Recording::cycles of the first cycle run under it
  double time = 0;         // simulation time when it took effect (0 for the header's)
  std::string name;        // scenario name
  std::string robot;       // robot name
  int dof = 0;
  std::string yaml;  // loadable scenario file (ScenarioToYaml)
};

// Planner parameters the operator set (a "param" event), in effect from `first_cycle` on until
// the next change or the next part.
struct RecordedParams {
  size_t first_cycle = 0;
  double time = 0;  // simulation time of the change
  PlannerParams params;
};

// The estimator's state of one cycle (record type 8).
struct RecordedEstimate {
  size_t cycle = 0;  // index in Recording::cycles
  double time = 0;
  VecQ q;  // what the planner planned on
  Vec3 innovation = Vec3::Zero();
  double disagreement = 0;
  double sigma = 0;
  bool mismatch = false;
};

// The global guide's path in effect from cycle `first_cycle` on (record type 9), until the next
// such record or the next part; no waypoints: none in effect (not found yet, or the guide off).
struct RecordedGuidePath {
  size_t first_cycle = 0;       // index in Recording::cycles
  double time = 0;              // simulation time when it was written [s]
  std::vector<VecQ> waypoints;  // actuator states, start first [m, rad]
  std::vector<Vec3> tip_curve;  // the tip at each waypoint, world [m]
};

// The world's obstacles in effect from cycle `first_cycle` on (record type 11), until the next
// table or the next part: every kind, with ids, poses and shape numbers but no triangles or
// points (shape and points are null: see ObstacleFields).
struct RecordedObstacleTable {
  size_t first_cycle = 0;  // index in Recording::cycles
  double time = 0;
  std::vector<WorldObstacle> obstacles;
};

// The carrot PlanStep followed in one cycle (record type 10): what `replay --verify` hands it.
struct RecordedCarrot {
  size_t cycle = 0;  // index in Recording::cycles
  GuideCarrot carrot;
};

struct Recording {
  RecordingHeader header;
  std::vector<RecordedScenario> scenarios;  // [0] is the header's; later ones follow "load" events
  std::vector<RecordedCycle> cycles;
  std::vector<RecordedEvent> events;
  std::vector<RecordedParams> params;          // changes within the parts, in file order
  std::vector<RecordedLink> links;             // device plants only, in file order
  std::vector<RecordedEstimate> estimates;     // in cycle order; empty unless an estimator ran
  std::vector<RecordedGuidePath> guide_paths;  // in file order; empty unless guided
  std::vector<RecordedCarrot> carrots;         // in cycle order; empty unless guided
  std::vector<RecordedObstacleTable> tables;   // in file order; empty for spheres numbered in order
  // The obstacle table in effect at `cycle` within its part, or null (its spheres are then the
  // whole world, obstacle b having id b).
  const RecordedObstacleTable* TableAt(size_t cycle) const;
  // Every obstacle of `cycle` by id, as the planner saw it: the table's (with the cycle's
  // spheres where they were), else the cycle's spheres with ids 0, 1, ... No shape or points.
  std::vector<WorldObstacle> ObstaclesAt(size_t cycle) const;
  // The estimate recorded with `cycle`, or null.
  const RecordedEstimate* EstimateAt(size_t cycle) const;
  // The carrot `cycle` followed, or null (no guide then, or a file written before carrots were).
  const RecordedCarrot* CarrotAt(size_t cycle) const;
  // The guide's path in effect at `cycle` within its part, or null when there was none.
  const RecordedGuidePath* GuidePathAt(size_t cycle) const;
  bool truncated = false;  // the file ended inside a record (crash or kill); the rest is intact
  // Version 3: the byte offset of a block that did not decode (bad header, zstd data or
  // checksum), -1 if none. The records of the blocks before it are kept, none after it.
  long long corrupt_block_at = -1;
  std::string warning;  // set when truncated or corrupt_block_at >= 0: what was kept

  // Index in `scenarios` of the part that `cycle` belongs to (0 when `scenarios` is empty).
  size_t ScenarioIndexOf(size_t cycle) const;
  // The planner parameters `cycle` ran with: the latest change within its part, else
  // `part_params` (its part's scenario's).
  const PlannerParams& ParamsAt(size_t cycle, const PlannerParams& part_params) const;
};

class RecordingWriter {
 public:
  RecordingWriter() = default;
  ~RecordingWriter() { Close(); }
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Creates `path` and writes the header of `sim`'s scenario. False with *error on failure.
  // kCompressed writes version 3 (zstd blocks), kUncompressed version 2. A recording begun in
  // the middle of a run (docs/CONVENTIONS.md, Recordings: failures) passes the live world as
  // `described`: the header then names it, the world and parameters as they are now, and the
  // cycles from the next one on follow it.
  bool Open(const std::string& path, const Simulation& sim, std::string* error,
            RecordingFormat format = RecordingFormat::kCompressed,
            const Scenario* described = nullptr);
  bool is_open() const { return file_ != nullptr; }
  // The recording failed (docs/CONVENTIONS.md, Recordings: failures): the file was cut back to
  // its last whole record and closed, and later records are dropped; the run goes on. Any
  // thread may ask; failure() and cycles_in_file() are then final.
  bool failed() const { return sink_.failed(); }
  const std::string& failure() const { return sink_.reason(); }
  long long cycles_in_file() const { return sink_.cycles_in_file(); }
  const std::string& path() const { return sink_.path(); }
  const RecordSink& sink() const { return sink_; }
  // Appends the cycle `sim` just ran, and any fault events new since the last call.
  void WriteCycle(const Simulation& sim);
  void WriteEvent(double time, EventKind kind, const std::string& detail);
  // Records that the cycles from now on run `sim`, a new simulation of another scenario (after a
  // "load"): writes its scenario (as the header describes the first) and the faults it raised
  // so far; later faults are taken from `sim` with each WriteCycle.
  void WriteScenario(const Simulation& sim);
  // The planner parameters changed to `params` at simulation time `time` (before the next
  // cycle), exactly as the planner will use them.
  void WriteParams(double time, const PlannerParams& params);
  // The device links' counts (record type 6); allocates nothing once the record buffer has
  // grown to a cycle's size, so the worker may call it on its cycle.
  void WriteLink(const RecordedLink& link);
  // `sim` is a new simulation of the same scenario (a reset): its faults count from its start.
  void Restarted(const Simulation& sim);
  // Pushes buffered records to the OS (done every 100 cycles and on Close).
  void Flush();
  void Close();
  long long cycles_written() const { return cycles_; }

  // For a real-time writer (docs/ARCHITECTURE.md, Threads): from now on the Write* calls copy
  // each record into a preallocated ring of `ring_bytes` and a thread of this writer writes the
  // ring to the file every `drain_period_s`, so the caller does no file I/O. The bytes in the
  // file are the same. Should the ring fill up (the disk stalls for longer than the ring
  // holds), the caller writes the ring out itself (counted in ring_overflows()). Close() stops
  // the thread and writes what is left. Call after Open, from the thread that writes.
  void StartBackgroundWrites(size_t ring_bytes, double drain_period_s);
  long long ring_overflows() const { return ring_overflows_; }

 private:
  void WriteRecord(unsigned char type);
  void WriteFaults(const Simulation& sim);    // those of `sim` not written yet, as events
  void WriteEstimate(const Simulation& sim);  // the cycle's estimate, if an estimator ran
  void WriteTipAxis(const Simulation& sim);   // the cycle's measured coil axis, if any
  // The guide's path in effect when it differs from the last written (record type 9), and the
  // carrot of the cycle (type 10); unguided runs write neither.
  void WriteGuidePath(const Simulation& sim);
  void WriteCarrot(const Simulation& sim);
  // The obstacle table (record type 11) when the world needs one and it changed.
  void WriteObstacleTable(const Simulation& sim);
  // The global guide's events of `sim` not written yet, as events "guide-plan", "guide-no-path"
  // and "guide-stale" (docs/CONVENTIONS.md, Recordings).
  void WriteGuideEvents(const Simulation& sim);
  // Background writes: the producer side (the caller) and the file side (under io_mutex_).
  bool RingPush(unsigned char type, unsigned len, unsigned crc);
  void RingDrainLocked();
  void DrainLoop(double period_s);
  void StopBackgroundWrites();

  RecordSink sink_;                 // the file: every write checked (record_sink.h)
  RecordSink* file_ = nullptr;      // &sink_ while open
  std::vector<unsigned char> rec_;  // a whole record for the sink: framing and payload
  std::vector<unsigned char> buf_;
  size_t faults_seen_ = 0;
  size_t guide_events_seen_ = 0;
  std::shared_ptr<const GuidePath> guide_path_written_;  // held: no other path reuses its address
  long long cycles_ = 0;
  std::vector<unsigned char> table_written_;  // the last table's payload after its time
  bool table_due_ = false;                    // write the table before the next cycle

  std::vector<unsigned char> ring_;   // empty: direct writes
  std::atomic<size_t> ring_head_{0};  // bytes ever pushed (written by the caller)
  std::atomic<size_t> ring_tail_{0};  // bytes ever written to the file (under io_mutex_)
  long long ring_overflows_ = 0;
  std::mutex io_mutex_;  // the file, while the drain thread runs
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stop_drain_ = false;  // under wake_mutex_
  std::thread drain_thread_;
};

// Loads a recording (version 1, 2 or 3); throws ConfigError "path: what is wrong" for foreign or
// corrupt files, and for cycles whose dof is not their scenario's. A truncated tail is not an
// error: `truncated` is set and the whole records (version 3: of the whole blocks) are
// returned; nor is a version 3 block that does not decode: `corrupt_block_at` is set and the
// blocks before it are returned.
Recording LoadRecording(const std::string& path);

// The scenario of a part of a recording, parsed from its YAML; throws ConfigError naming the
// recorded scenario when it does not load (e.g. its robot file is missing on this machine).
Scenario LoadRecordedScenario(const RecordedScenario& s);

// CRC-32 (IEEE 802.3, reflected 0xEDB88320) of `n` bytes.
unsigned Crc32(const unsigned char* data, size_t n);

}  // namespace tendril
