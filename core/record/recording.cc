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

namespace tendril {
namespace {

constexpr char kMagic[8] = {'T', 'E', 'N', 'D', 'R', 'I', 'L', 'R'};
constexpr unsigned char kCycleRecord = 1;
constexpr unsigned char kEventRecord = 2;
constexpr unsigned char kScenarioRecord = 3;   // version 2
constexpr unsigned char kParamsRecord = 4;     // version 2
constexpr unsigned char kLinkRecord = 6;       // version 2, device plants only
constexpr unsigned char kEstimateRecord = 8;   // version 2, runs with an estimator only
constexpr unsigned char kGuidePathRecord = 9;  // version 2, guided runs only
constexpr unsigned char kCarrotRecord = 10;    // version 2, guided runs only
constexpr unsigned char kTableRecord = 11;     // version 2, worlds not of spheres in order only
constexpr unsigned char kTipAxisRecord = 12;   // version 2, plants that measure the coil's axis
constexpr unsigned kMaxRecordBytes = 1u << 24;

template <typename T>
void Put(std::vector<unsigned char>* b, T v) {
  const size_t at = b->size();
  b->resize(at + sizeof(T));
  std::memcpy(b->data() + at, &v, sizeof(T));
}

// Bounds-checked reader over one record's payload.
class Cursor {
 public:
  Cursor(const unsigned char* p, size_t n) : p_(p), n_(n) {}
  template <typename T>
  bool Get(T* v) {
    if (n_ - i_ < sizeof(T) || i_ > n_) return false;
    std::memcpy(v, p_ + i_, sizeof(T));
    i_ += sizeof(T);
    return true;
  }
  bool done() const { return i_ == n_; }
  // The rest of the payload, for a record read by its field list (record_fields.h).
  record::PayloadIn Fields() const { return record::PayloadIn(p_ + i_, n_ - i_); }

 private:
  const unsigned char* p_;
  size_t n_;
  size_t i_ = 0;
};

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

// The inverse of ScenarioDescription, without first_cycle and time. Throws YAML::Exception.
RecordedScenario ParseDescription(const YAML::Node& d) {
  RecordedScenario s;
  s.name = d["scenario"].as<std::string>();
  s.robot = d["robot"].as<std::string>();
  s.dof = d["dof"].as<int>();
  s.yaml = d["scenario_yaml"].as<std::string>();
  return s;
}

bool PossibleDof(int dof) { return dof >= kBaseDof + 3 && dof <= kMaxDof; }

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
struct TextIn {
  double time = 0;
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
struct CarrotIn {
  double time = 0;
  GuideCarrot carrot;
};
struct GuidePathOut {
  double time;
  unsigned short n, dof;
  const std::vector<VecQ>& waypoints;
  const std::vector<Vec3>& tip_curve;
};
struct GuidePathIn {
  double time = 0;
  unsigned short n = 0, dof = 0;
  std::vector<VecQ> waypoints;
  std::vector<Vec3> tip_curve;
};

}  // namespace

size_t Recording::ScenarioIndexOf(size_t cycle) const {
  // The last part that starts at or before `cycle` (a part may hold no cycles at all).
  const auto after =
      std::upper_bound(scenarios.begin(), scenarios.end(), cycle,
                       [](size_t c, const RecordedScenario& s) { return c < s.first_cycle; });
  return after == scenarios.begin() ? 0 : static_cast<size_t>(after - scenarios.begin()) - 1;
}

const RecordedEstimate* Recording::EstimateAt(size_t cycle) const {
  const auto it = std::lower_bound(estimates.begin(), estimates.end(), cycle,
                                   [](const RecordedEstimate& e, size_t c) { return e.cycle < c; });
  return it != estimates.end() && it->cycle == cycle ? &*it : nullptr;
}

const RecordedCarrot* Recording::CarrotAt(size_t cycle) const {
  const auto it = std::lower_bound(carrots.begin(), carrots.end(), cycle,
                                   [](const RecordedCarrot& c, size_t i) { return c.cycle < i; });
  return it != carrots.end() && it->cycle == cycle ? &*it : nullptr;
}

const RecordedGuidePath* Recording::GuidePathAt(size_t cycle) const {
  const auto after =
      std::upper_bound(guide_paths.begin(), guide_paths.end(), cycle,
                       [](size_t c, const RecordedGuidePath& p) { return c < p.first_cycle; });
  if (after == guide_paths.begin()) return nullptr;
  const RecordedGuidePath& latest = *(after - 1);
  // A path of an earlier part is not this part's (its first cycle writes its own).
  const size_t part_first = scenarios.empty() ? 0 : scenarios[ScenarioIndexOf(cycle)].first_cycle;
  if (latest.first_cycle < part_first || latest.waypoints.empty()) return nullptr;
  return &latest;
}

const RecordedObstacleTable* Recording::TableAt(size_t cycle) const {
  const auto after =
      std::upper_bound(tables.begin(), tables.end(), cycle,
                       [](size_t c, const RecordedObstacleTable& t) { return c < t.first_cycle; });
  if (after == tables.begin()) return nullptr;
  const RecordedObstacleTable& latest = *(after - 1);
  // A table of an earlier part is not this part's (a part that needs one writes its own).
  const size_t part_first = scenarios.empty() ? 0 : scenarios[ScenarioIndexOf(cycle)].first_cycle;
  return latest.first_cycle < part_first ? nullptr : &latest;
}

std::vector<WorldObstacle> Recording::ObstaclesAt(size_t cycle) const {
  std::vector<WorldObstacle> out;
  if (cycle >= cycles.size()) return out;
  const RecordedCycle& c = cycles[cycle];
  const RecordedObstacleTable* table = TableAt(cycle);
  if (!table) {
    for (size_t b = 0; b < c.obstacles.size(); ++b) {
      out.push_back(WorldObstacle::Sphere(c.obstacles[b].center, c.obstacles[b].radius));
      out.back().id = static_cast<int>(b);
      out.back().time = c.time;
    }
    return out;
  }
  // Where the table put them (a moving one changes the table every cycle, so it is this
  // cycle's), the spheres where the cycle planned them.
  out = table->obstacles;
  size_t sphere = 0;
  for (WorldObstacle& o : out) {
    if (o.kind() != ObstacleKind::kSphere) continue;
    if (sphere < c.obstacles.size()) o.center = c.obstacles[sphere].center;
    ++sphere;
  }
  return out;
}

const PlannerParams& Recording::ParamsAt(size_t cycle, const PlannerParams& part_params) const {
  const size_t part_first = scenarios.empty() ? 0 : scenarios[ScenarioIndexOf(cycle)].first_cycle;
  const auto after =
      std::upper_bound(params.begin(), params.end(), cycle,
                       [](size_t c, const RecordedParams& p) { return c < p.first_cycle; });
  if (after == params.begin()) return part_params;
  const RecordedParams& latest = *(after - 1);
  // A change before this part's start belongs to an earlier part; a change at the part's very
  // first cycle came after its load (the load's records come first).
  return latest.first_cycle >= part_first ? latest.params : part_params;
}

Scenario LoadRecordedScenario(const RecordedScenario& s) {
  Scenario sc =
      LoadScenarioFromYaml(s.yaml, "recorded scenario '" + s.name + "'", ScenarioText::kRecorded);
  if (sc.robot.dof() != s.dof) {
    throw ConfigError("recorded scenario '" + s.name + "': robot '" + sc.robot.name + "' has " +
                      std::to_string(sc.robot.dof()) + " actuators here, the recording " +
                      std::to_string(s.dof));
  }
  return sc;
}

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

namespace {

std::vector<unsigned char> ReadWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw ConfigError(path + ": cannot open recording: " + std::strerror(errno));
  std::vector<unsigned char> data;
  unsigned char chunk[65536];
  for (size_t n; (n = std::fread(chunk, 1, sizeof chunk, f)) > 0;) {
    data.insert(data.end(), chunk, chunk + n);
  }
  std::fclose(f);
  return data;
}

constexpr size_t kFixedBytes = sizeof kMagic + 8;  // magic, version, header length

// The magic, version and header written by RecordingWriter::Open; returns where the records
// start.
size_t ReadHeader(const std::string& path, const std::vector<unsigned char>& data, Recording* rec) {
  if (data.size() < kFixedBytes || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) {
    throw ConfigError(path + ": not a Tendril recording (bad magic)");
  }
  unsigned version = 0, hlen = 0;
  std::memcpy(&version, data.data() + 8, 4);
  std::memcpy(&hlen, data.data() + 12, 4);
  if (version < 1 || version > kRecordingVersion) {
    throw ConfigError(path + ": recording version " + std::to_string(version) +
                      " is not supported (this build reads versions 1 to " +
                      std::to_string(kRecordingVersion) + ")");
  }
  if (hlen > data.size() - kFixedBytes) throw ConfigError(path + ": header is truncated");
  const std::string header(reinterpret_cast<const char*>(data.data() + kFixedBytes), hlen);
  try {
    const YAML::Node h = YAML::Load(header);
    rec->scenarios.push_back(ParseDescription(h));
    const RecordedScenario& first = rec->scenarios[0];
    rec->header.version = version;
    rec->header.robot = first.robot;
    rec->header.scenario = first.name;
    rec->header.planner = h["planner"].as<std::string>();
    rec->header.build = h["build"].as<std::string>();
    rec->header.dof = first.dof;
    rec->header.dt = h["dt"].as<double>();
    rec->header.scenario_yaml = first.yaml;
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": corrupt header: " + e.what());
  }
  if (!PossibleDof(rec->header.dof)) {
    throw ConfigError(path + ": header has an impossible dof " + std::to_string(rec->header.dof));
  }
  return kFixedBytes + hlen;
}

// Names a record in errors: "file: record 12 at byte 3456" (version 3: "file: record 12 at
// byte 345 of the block at byte 6789").
struct RecordPlace {
  const std::string& path;
  long long index;
  size_t byte;
  long long block = -1;  // the block's offset in the file (version 3)
  std::string Where() const {
    std::string w = path + ": record " + std::to_string(index) + " at byte " + std::to_string(byte);
    if (block >= 0) w += " of the block at byte " + std::to_string(block);
    return w;
  }
};

// The readers of RecordingWriter's records, one per Write*; false if the payload is malformed.
bool ReadCycle(Cursor* c, const RecordPlace& at, Recording* rec) {
  RecordedCycle cy;
  record::PayloadIn in = c->Fields();
  record::CycleFields(in, cy);
  const RecordedScenario& part = rec->scenarios.back();
  if (in.ok() && cy.q.size() != part.dof) {
    throw ConfigError(at.Where() + " is a cycle of " + std::to_string(cy.q.size()) +
                      " actuators, but its scenario '" + part.name + "' (robot '" + part.robot +
                      "') has " + std::to_string(part.dof));
  }
  if (!in.done()) return false;
  rec->cycles.push_back(std::move(cy));
  return true;
}

bool ReadEvent(Cursor* c, Recording* rec) {
  RecordedEvent ev;
  record::PayloadIn in = c->Fields();
  record::EventFields(in, ev);
  ParseEventKind(ev.name, &ev.kind);
  ev.cycle_index = rec->cycles.size();
  if (!in.done()) return false;
  rec->events.push_back(std::move(ev));
  return true;
}

// An obstacle table: in effect from the next cycle on. Ids are unique (they name obstacles).
bool ReadTable(Cursor* c, Recording* rec) {
  RecordedObstacleTable t;
  record::PayloadIn in = c->Fields();
  in.Num(t.time);
  bool rows_ok = true;
  in.List(t.obstacles, [&rows_ok](record::PayloadIn& io, WorldObstacle& o) {
    record::ObstacleRow row;
    std::string file;
    record::ObstacleFields(io, row, file);
    rows_ok = rows_ok && (!io.ok() || record::ObstacleOfRow(row, std::move(file), &o));
  });
  std::vector<std::string> names;  // none in a table of unnamed obstacles
  if (in.ok() && !in.done()) record::ObstacleNames(in, names);
  if (!in.done() || !rows_ok || !std::isfinite(t.time)) return false;
  if (!names.empty() && names.size() != t.obstacles.size()) return false;
  for (size_t i = 0; i < names.size(); ++i) {
    std::string error;
    if (!names[i].empty() && !ValidObstacleName(names[i], &error)) return false;
    for (size_t j = 0; j < i && !names[i].empty(); ++j) {
      if (names[j] == names[i]) return false;
    }
    t.obstacles[i].name = names[i];
  }
  for (size_t i = 0; i < t.obstacles.size(); ++i) {
    const WorldObstacle& o = t.obstacles[i];  // its numbers checked by ObstacleOfRow
    for (size_t j = 0; j < i; ++j) {
      if (t.obstacles[j].id == o.id) return false;
    }
  }
  for (WorldObstacle& o : t.obstacles) o.time = t.time;
  t.first_cycle = rec->cycles.size();
  rec->tables.push_back(std::move(t));
  return true;
}

bool ReadScenario(Cursor* c, const RecordPlace& at, Recording* rec) {
  TextIn t;
  record::PayloadIn in = c->Fields();
  record::TextFields(in, t);
  if (!in.done()) return false;
  const double time = t.time;
  const std::string& text = t.text;
  RecordedScenario s;
  try {
    s = ParseDescription(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(at.Where() + ": corrupt scenario: " + e.what());
  }
  if (!PossibleDof(s.dof)) {
    throw ConfigError(at.Where() + ": scenario '" + s.name + "' has an impossible dof " +
                      std::to_string(s.dof));
  }
  s.first_cycle = rec->cycles.size();
  s.time = time;
  rec->scenarios.push_back(std::move(s));
  return true;
}

bool ReadParams(Cursor* c, const RecordPlace& at, Recording* rec) {
  RecordedParams p;
  TextIn t;
  record::PayloadIn in = c->Fields();
  record::TextFields(in, t);
  if (!in.done()) return false;
  p.time = t.time;
  const std::string& text = t.text;
  try {
    p.params = PlannerParamsFromYaml(text, at.Where() + " (planner parameters)");
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("corrupt planner parameters: ") + e.what());
  }
  p.first_cycle = rec->cycles.size();
  rec->params.push_back(std::move(p));
  return true;
}

// A device link record; values past the ones this build knows are skipped (added later).
bool ReadLink(Cursor* c, Recording* rec) {
  RecordedLink link;
  unsigned short n = 0;
  if (!(c->Get(&link.time) && c->Get(&n))) return false;
  int known = 0;
  const LinkStatsRow* const* rows = RecordedLinkRows(&known);
  for (int i = 0; i < n; ++i) {
    double x = 0;
    if (!c->Get(&x) || !std::isfinite(x)) return false;
    if (i < known) rows[i]->Set(x, &link.stats);
  }
  if (!c->done()) return false;
  link.cycle_index = rec->cycles.size();
  rec->links.push_back(link);
  return true;
}

// An estimate record: belongs to the cycle read last, whose dof it must have.
bool ReadEstimate(Cursor* c, Recording* rec) {
  if (rec->cycles.empty()) return false;
  RecordedEstimate e;
  e.cycle = rec->cycles.size() - 1;
  record::PayloadIn in = c->Fields();
  record::EstimateFields(in, e);
  if (!in.done() || e.q.size() != rec->cycles.back().q.size()) return false;
  rec->estimates.push_back(std::move(e));
  return true;
}

// A guide path record: the path in effect from the next cycle on, with its part's dof.
bool ReadGuidePath(Cursor* c, Recording* rec) {
  GuidePathIn g;
  record::PayloadIn in = c->Fields();
  record::GuidePathFields(in, g);
  if (!in.done() || (g.n > 0 && g.dof != rec->scenarios.back().dof)) return false;
  RecordedGuidePath p;
  p.time = g.time;
  p.waypoints = std::move(g.waypoints);
  p.tip_curve = std::move(g.tip_curve);
  p.first_cycle = rec->cycles.size();
  rec->guide_paths.push_back(std::move(p));
  return true;
}

// A carrot record: belongs to the cycle read last, whose dof it must have.
bool ReadCarrot(Cursor* c, Recording* rec) {
  if (rec->cycles.empty()) return false;
  RecordedCarrot r;
  r.cycle = rec->cycles.size() - 1;
  CarrotIn in_carrot;
  record::PayloadIn in = c->Fields();
  record::CarrotFields(in, in_carrot);
  if (!in.done() || in_carrot.carrot.q.size() != rec->cycles.back().q.size()) return false;
  r.carrot = std::move(in_carrot.carrot);
  rec->carrots.push_back(std::move(r));
  return true;
}

bool ReadTipAxis(Cursor* c, Recording* rec) {
  if (rec->cycles.empty()) return false;
  struct {
    double time = 0;
    Vec3 axis = Vec3::UnitZ();
    double frame_time = -1;
  } a;
  record::PayloadIn in = c->Fields();
  record::TipAxisFields(in, a);
  if (!in.done()) return false;
  rec->cycles.back().tip_axis_measured = true;
  rec->cycles.back().tip_axis = a.axis;
  rec->cycles.back().tip_frame_time = a.frame_time;
  return true;
}

// One record's payload by its type; false if malformed or of a type this version lacks.
bool ReadRecord(unsigned char type, Cursor* c, const RecordPlace& at, Recording* rec) {
  const bool v2 = rec->header.version >= 2;
  if (type == kCycleRecord) return ReadCycle(c, at, rec);
  if (type == kEventRecord) return ReadEvent(c, rec);
  if (type == kScenarioRecord && v2) return ReadScenario(c, at, rec);
  if (type == kParamsRecord && v2) return ReadParams(c, at, rec);
  if (type == kLinkRecord && v2) return ReadLink(c, rec);
  if (type == kEstimateRecord && v2) return ReadEstimate(c, rec);
  if (type == kGuidePathRecord && v2) return ReadGuidePath(c, rec);
  if (type == kCarrotRecord && v2) return ReadCarrot(c, rec);
  if (type == kTableRecord && v2) return ReadTable(c, rec);
  if (type == kTipAxisRecord && v2) return ReadTipAxis(c, rec);
  return false;
}

}  // namespace

namespace {

// The records in bytes [i, n) of `data`; true if they end inside a record. `block`: the
// offset of the block they came from (version 3), -1 for a version 1 or 2 file.
bool ReadRecords(const std::string& path, const unsigned char* data, size_t n, size_t i,
                 long long block, long long* index, Recording* rec) {
  // Records: type, length, payload, CRC of the payload (RecordingWriter::WriteRecord).
  for (; i < n; ++*index) {
    if (n - i < 5) return true;
    const RecordPlace at{path, *index, i, block};
    const unsigned char type = data[i];
    unsigned len = 0;
    std::memcpy(&len, data + i + 1, 4);
    if (len > kMaxRecordBytes) throw ConfigError(at.Where() + " has an impossible length");
    if (n - i - 5 < static_cast<size_t>(len) + 4) return true;
    const unsigned char* payload = data + i + 5;
    unsigned crc = 0;
    std::memcpy(&crc, payload + len, 4);
    if (crc != Crc32(payload, len)) throw ConfigError(at.Where() + " fails its CRC");
    Cursor c(payload, len);
    if (!ReadRecord(type, &c, at, rec)) {
      throw ConfigError(at.Where() + " is malformed (type " + std::to_string(type) + ")");
    }
    i += 5 + len + 4;
  }
  return false;
}

// Version 3: the blocks after the header, each decoded and its records read. A cut block ends
// the file (truncated); a corrupt one too, named by its offset.
void ReadBlocks(const std::string& path, const std::vector<unsigned char>& data, size_t i,
                Recording* rec) {
  record::BlockDecoder decoder;
  std::vector<unsigned char> raw;
  long long index = 0;
  while (i < data.size()) {
    size_t size = 0;
    std::string why;
    const record::BlockStatus status =
        decoder.Decode(data.data() + i, data.size() - i, &raw, &size, &why);
    if (status == record::BlockStatus::kCut) {
      rec->truncated = true;
      return;
    }
    if (status == record::BlockStatus::kCorrupt) {
      rec->corrupt_block_at = static_cast<long long>(i);
      rec->warning = path + ": the block at byte " + std::to_string(i) + " " +
                     (why == "fails its checksum" ? why : "is corrupt (" + why + ")") +
                     "; read the " + std::to_string(rec->cycles.size()) +
                     " whole cycles before it, none after it";
      return;
    }
    // A block holds whole records only: one cut inside it is corrupt, not a crash's tail.
    if (ReadRecords(path, raw.data(), raw.size(), 0, static_cast<long long>(i), &index, rec)) {
      throw ConfigError(path + ": the block at byte " + std::to_string(i) +
                        " ends inside a record");
    }
    i += size;
  }
}

}  // namespace

Recording LoadRecording(const std::string& path) {
  const std::vector<unsigned char> data = ReadWholeFile(path);
  Recording rec;
  const size_t i = ReadHeader(path, data, &rec);
  if (rec.header.version >= 3) {
    ReadBlocks(path, data, i, &rec);
    if (rec.truncated) {
      rec.warning = path + ": recording ends inside a block (cut short?); read the " +
                    std::to_string(rec.cycles.size()) + " whole cycles of its whole blocks";
    }
    return rec;
  }
  long long index = 0;
  rec.truncated = ReadRecords(path, data.data(), data.size(), i, -1, &index, &rec);
  if (rec.truncated) {
    rec.warning = path + ": recording ends inside a record (cut short?); read " +
                  std::to_string(rec.cycles.size()) + " whole cycles";
  }
  return rec;
}

}  // namespace tendril
