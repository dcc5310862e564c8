#include "core/record/recording.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/base/config_error.h"
#include "core/base/yaml_reader.h"
#include "core/record/block_codec.h"
#include "core/record/record_fields.h"
#include "core/record/record_format.h"

namespace tendril {

using namespace record_format;  // the file's record types

namespace {

template <typename T>
void Put(std::vector<unsigned char>* b, T v) {
  const size_t at = b->size();
  b->resize(at + sizeof(T));
  std::memcpy(b->data() + at, &v, sizeof(T));
}

// What the header and each scenario record say about a scenario (YAML; the header adds build).
std::string ScenarioDescription(const Scenario& sc) {
  std::ostringstream h;
  h.precision(17);
  h << "robot: " << sc.robot.name << "\nscenario: " << sc.name
    << "\nplanner: " << PlannerMethodName(sc.planner.method) << "\ndof: " << sc.robot.dof()
    << "\ndt: " << sc.sim.dt << "\nscenario_yaml: |\n";
  std::istringstream yaml(ScenarioToYaml(sc, ScenarioText::kRecorded));
  for (std::string line; std::getline(yaml, line);) h << "  " << line << "\n";
  return h.str();
}

// What the writer hands the field lists (record_fields.h): the simulation's values, by
// reference, named as the records' read side (RecordedCycle, RecordedEvent) names them.
struct CycleOut {
  double time;
  const VecQ& q;
  const VecQ& qdot;
  const Vec3& tip;
  const Vec3& target;
  const std::vector<Obstacle>& obstacles;
  double w;
  double min_rho;
  int active_repulsions;
  bool hold;
};
struct EventOut {
  double time;
  const std::string& name;  // EventKindName of its kind
  const std::string& detail;
};
struct TextOut {
  double time;
  std::string text;
};
struct EstimateOut {
  double time;
  const VecQ& q;
  const Vec3& innovation;
  double disagreement;
  double sigma;
  bool mismatch;
};
struct CarrotOut {
  double time;
  const GuideCarrot& carrot;
};
struct GuidePathOut {
  double time;
  unsigned short n, dof;
  const std::vector<VecQ>& waypoints;
  const std::vector<Vec3>& tip_curve;
};

}  // namespace

unsigned Crc32(const unsigned char* data, size_t n) {
  static const auto table = [] {
    std::array<unsigned, 256> t{};
    for (unsigned i = 0; i < 256; ++i) {
      unsigned c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  unsigned crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

bool RecordingWriter::Open(const std::string& path, const Simulation& sim, std::string* error,
                           RecordingFormat format, const Scenario* described) {
  Close();
  if (!sink_.Open(path, error, format)) return false;
  file_ = &sink_;
  const std::string header = std::string("build: tendril ") + TENDRIL_VERSION + "\n" +
                             ScenarioDescription(described ? *described : sim.scenario());
  std::vector<unsigned char> head(kMagic, kMagic + sizeof kMagic);
  Put<unsigned>(&head, format == RecordingFormat::kCompressed ? kRecordingVersion
                                                              : kUncompressedRecordingVersion);
  Put<unsigned>(&head, static_cast<unsigned>(header.size()));
  head.insert(head.end(), header.begin(), header.end());
  if (!sink_.WriteHeader(head.data(), head.size())) {
    if (error) *error = path + ": cannot write the recording's header: " + sink_.reason();
    file_ = nullptr;
    return false;
  }
  buf_.reserve(4096);
  rec_.reserve(4096);
  faults_seen_ = sim.faults().size();
  guide_events_seen_ = sim.guide_events().size();
  guide_path_written_.reset();
  table_written_.clear();
  table_due_ = false;
  cycles_ = 0;
  return true;
}

void RecordingWriter::WriteRecord(unsigned char type) {
  if (sink_.failed()) return;  // the file is closed at its last whole record
  const unsigned len = static_cast<unsigned>(buf_.size());
  const unsigned crc = Crc32(buf_.data(), buf_.size());
  std::unique_lock<std::mutex> io;  // held while the drain thread may run
  if (!ring_.empty()) {
    if (RingPush(type, len, crc)) return;
    // The ring is full (or the record is larger than the ring): write the ring out here, in
    // order, then this record directly, all under io_mutex_ so the drain thread's writes and
    // flush cannot come between them.
    io = std::unique_lock<std::mutex>(io_mutex_);
    ++ring_overflows_;
    RingDrainLocked();
  }
  rec_.clear();
  rec_.push_back(type);
  Put<unsigned>(&rec_, len);
  rec_.insert(rec_.end(), buf_.begin(), buf_.end());
  Put<unsigned>(&rec_, crc);
  sink_.WriteRecords(rec_.data(), rec_.size(), type == kCycleRecord ? 1 : 0);
}

void RecordingWriter::WriteFaults(const Simulation& sim) {
  const auto& faults = sim.faults();
  for (; faults_seen_ < faults.size(); ++faults_seen_) {
    const LoggedEvent& f = faults[faults_seen_];
    WriteEvent(f.time_s, EventKind::kFault, std::string(f.name()) + ": " + f.detail);
  }
}

void RecordingWriter::WriteGuideEvents(const Simulation& sim) {
  const auto& events = sim.guide_events();
  for (; guide_events_seen_ < events.size(); ++guide_events_seen_) {
    const GuideEvent& e = events[guide_events_seen_];
    WriteEvent(e.time_s, e.kind, e.detail);
  }
}

void RecordingWriter::WriteCycle(const Simulation& sim) {
  if (!file_) return;
  WriteFaults(sim);
  WriteGuideEvents(sim);
  WriteGuidePath(sim);
  WriteObstacleTable(sim);
  const PlantReading& r = sim.reading();
  const PlannerOutput& out = sim.planner_output();
  const CycleOut cycle{
      r.time_s, r.q,         sim.commanded_qdot(),  r.tip,        sim.target(), sim.obstacles(),
      out.w,    out.min_rho, out.active_repulsions, sim.holding()};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::CycleFields(payload, cycle);
  WriteRecord(kCycleRecord);
  WriteTipAxis(sim);
  WriteEstimate(sim);
  WriteCarrot(sim);
  if (++cycles_ % 100 == 0 && ring_.empty()) Flush();  // else the drain thread flushes
}

void RecordingWriter::WriteObstacleTable(const Simulation& sim) {
  const World& world = sim.world();
  const std::vector<WorldObstacle>& obstacles = world.obstacles();
  // Needed once the world is more than the cycle's spheres with ids 0, 1, ...; from then on
  // in this part every change is written (an older table would otherwise stay in effect).
  bool needed = !table_written_.empty();
  for (size_t i = 0; i < obstacles.size() && !needed; ++i) {
    needed = obstacles[i].kind() != ObstacleKind::kSphere ||
             obstacles[i].id != static_cast<int>(i) || !obstacles[i].name.empty();
  }
  if (!needed) return;
  const double t = world.time();
  buf_.clear();
  record::PayloadOut payload(&buf_);
  payload.Num(t);
  payload.Num<unsigned short>(static_cast<unsigned short>(obstacles.size()));
  size_t sphere = 0;
  for (const WorldObstacle& o : obstacles) {
    // Where the planner saw it: a sphere as planned (measured ones where they were).
    Vec3 center = o.At(t);
    if (o.kind() == ObstacleKind::kSphere && sphere < world.spheres().size()) {
      center = world.spheres()[sphere++].center;
    }
    const record::ObstacleRow row = record::RowOf(o, center);
    record::ObstacleFields(payload, row, record::FileOf(o));
  }
  // The names after the list, only when one has a name (older readers stop before them).
  const bool named = std::any_of(obstacles.begin(), obstacles.end(),
                                 [](const WorldObstacle& o) { return !o.name.empty(); });
  if (named) record::ObstacleNames(payload, obstacles);
  const size_t head = sizeof(double);  // the time changes every cycle; the rest may not
  const bool same = buf_.size() - head == table_written_.size() &&
                    std::equal(buf_.begin() + head, buf_.end(), table_written_.begin());
  if (same && !table_due_) return;
  table_written_.assign(buf_.begin() + head, buf_.end());  // grows only with the world
  table_due_ = false;
  WriteRecord(kTableRecord);
}

void RecordingWriter::WriteTipAxis(const Simulation& sim) {
  const PlantReading& r = sim.reading();
  if (!r.tip_axis_measured) return;
  struct {
    double time;
    Vec3 axis;
    double frame_time;
  } a{r.time_s, r.tip_axis, r.tip_time_s};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::TipAxisFields(payload, a);
  WriteRecord(kTipAxisRecord);
}

void RecordingWriter::WriteEstimate(const Simulation& sim) {
  const StateEstimator* e = sim.estimator();
  if (!e) return;
  const EstimateReport r = e->report();
  const EstimateOut estimate{sim.reading().time_s, e->estimate(), r.innovation,
                             r.disagreement,       r.sigma,       e->mismatch()};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::EstimateFields(payload, estimate);
  WriteRecord(kEstimateRecord);
}

void RecordingWriter::WriteGuidePath(const Simulation& sim) {
  // In effect: the Simulation's path while the parameters say guide: global (GuideCycle).
  if (sim.params().guide != GuideMode::kGlobal && !guide_path_written_) return;
  std::shared_ptr<const GuidePath> path =
      sim.params().guide == GuideMode::kGlobal ? sim.guide_path() : nullptr;
  if (path == guide_path_written_) return;
  guide_path_written_ = path;
  // A new path: a rare event, and the only record whose buffer may grow past a cycle's.
  const int n = path ? static_cast<int>(std::min<size_t>(path->waypoints.size(), 65535)) : 0;
  const int dof = n > 0 ? static_cast<int>(path->waypoints[0].size()) : 0;
  static const std::vector<VecQ> kNoWaypoints;
  static const std::vector<Vec3> kNoTips;
  const GuidePathOut out{sim.time(), static_cast<unsigned short>(n),
                         static_cast<unsigned short>(dof), path ? path->waypoints : kNoWaypoints,
                         path ? path->tip_curve : kNoTips};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::GuidePathFields(payload, out);
  WriteRecord(kGuidePathRecord);
}

void RecordingWriter::WriteCarrot(const Simulation& sim) {
  const GuideCarrot* c = sim.guide_carrot();
  if (!c) return;
  const CarrotOut carrot{sim.reading().time_s, *c};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::CarrotFields(payload, carrot);
  WriteRecord(kCarrotRecord);
}

void RecordingWriter::WriteEvent(double time, EventKind kind, const std::string& detail) {
  if (!file_) return;
  buf_.clear();
  record::PayloadOut payload(&buf_);
  const std::string name = EventKindName(kind);
  const EventOut event{time, name, detail};
  record::EventFields(payload, event);
  WriteRecord(kEventRecord);
}

void RecordingWriter::WriteScenario(const Simulation& sim) {
  if (!file_) return;
  const TextOut text{sim.time(), ScenarioDescription(sim.scenario())};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::TextFields(payload, text);
  WriteRecord(kScenarioRecord);
  table_written_.clear();  // a new part: no table in effect
  Restarted(sim);
}

void RecordingWriter::WriteParams(double time, const PlannerParams& params) {
  if (!file_) return;
  const TextOut text{time, PlannerParamsToYaml(params)};
  buf_.clear();
  record::PayloadOut payload(&buf_);
  record::TextFields(payload, text);
  WriteRecord(kParamsRecord);
}

void RecordingWriter::WriteLink(const RecordedLink& link) {
  if (!file_) return;
  buf_.clear();
  Put<double>(&buf_, link.time);
  // The recorded fields in their file order (core/loop/link_stats.h): append only.
  int n = 0;
  const LinkStatsRow* const* rows = RecordedLinkRows(&n);
  Put<unsigned short>(&buf_, static_cast<unsigned short>(n));
  for (int i = 0; i < n; ++i) Put<double>(&buf_, rows[i]->Get(link.stats));
  WriteRecord(kLinkRecord);
}

void RecordingWriter::Restarted(const Simulation& sim) {
  if (!file_) return;
  faults_seen_ = 0;  // a new simulation: its faults count from its start
  guide_events_seen_ = 0;
  table_due_ = !table_written_.empty();  // its world, even if it looks like the last table
  WriteFaults(sim);
  WriteGuideEvents(sim);
}

void RecordingWriter::Flush() {
  if (file_ && ring_.empty()) sink_.Flush();
}

void RecordingWriter::Close() {
  if (!file_) return;
  StopBackgroundWrites();
  sink_.Close();
  file_ = nullptr;
}

void RecordingWriter::StartBackgroundWrites(size_t ring_bytes, double drain_period_s) {
  if (!file_ || drain_thread_.joinable()) return;
  ring_.assign(ring_bytes, 0);
  ring_head_.store(0);
  ring_tail_.store(0);
  stop_drain_ = false;
  drain_thread_ = std::thread([this, drain_period_s] { DrainLoop(drain_period_s); });
}

void RecordingWriter::StopBackgroundWrites() {
  if (!drain_thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    stop_drain_ = true;
  }
  wake_.notify_one();
  drain_thread_.join();
  RingDrainLocked();  // the thread is gone: nobody else touches the file
  ring_.clear();
  ring_.shrink_to_fit();
}

bool RecordingWriter::RingPush(unsigned char type, unsigned len, unsigned crc) {
  const size_t n = ring_.size();
  const size_t need = 1 + sizeof len + buf_.size() + sizeof crc;
  const size_t head = ring_head_.load(std::memory_order_relaxed);
  if (need > n - (head - ring_tail_.load(std::memory_order_acquire))) return false;
  size_t at = head;
  const auto put = [&](const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t done = 0; done < size;) {
      const size_t off = at % n;
      const size_t chunk = std::min(size - done, n - off);
      std::memcpy(ring_.data() + off, p + done, chunk);
      done += chunk;
      at += chunk;
    }
  };
  put(&type, 1);
  put(&len, sizeof len);
  put(buf_.data(), buf_.size());
  put(&crc, sizeof crc);
  ring_head_.store(at, std::memory_order_release);
  return true;
}

void RecordingWriter::RingDrainLocked() {
  const size_t n = ring_.size();
  const size_t head = ring_head_.load(std::memory_order_acquire);
  size_t tail = ring_tail_.load(std::memory_order_relaxed);
  // Record by record, so that the sink knows the cycles among them; one that wraps around the
  // ring's end is joined in rec_ first.
  while (tail != head) {
    const auto at = [&](size_t k) { return ring_[(tail + k) % n]; };
    const unsigned len = static_cast<unsigned>(at(1)) | static_cast<unsigned>(at(2)) << 8 |
                         static_cast<unsigned>(at(3)) << 16 | static_cast<unsigned>(at(4)) << 24;
    const size_t size = 1 + 4 + static_cast<size_t>(len) + 4;
    const long long cycles = at(0) == kCycleRecord ? 1 : 0;
    const size_t off = tail % n;
    if (off + size <= n) {
      sink_.WriteRecords(ring_.data() + off, size, cycles);
    } else {
      rec_.assign(ring_.begin() + static_cast<std::ptrdiff_t>(off), ring_.end());
      rec_.insert(rec_.end(), ring_.begin(),
                  ring_.begin() + static_cast<std::ptrdiff_t>(size - (n - off)));
      sink_.WriteRecords(rec_.data(), size, cycles);
    }
    tail += size;
  }
  ring_tail_.store(tail, std::memory_order_release);
  sink_.Flush();
}

void RecordingWriter::DrainLoop(double period_s) {
  const auto period = std::chrono::duration<double>(period_s);
  for (bool stop = false; !stop;) {
    {
      std::unique_lock<std::mutex> wake(wake_mutex_);
      wake_.wait_for(wake, period, [this] { return stop_drain_; });
      stop = stop_drain_;
    }
    std::lock_guard<std::mutex> io(io_mutex_);
    RingDrainLocked();
  }
}

}  // namespace tendril
