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
constexpr unsigned kMaxRecordBytes = 1u << 24;

template <typename T>
void Put(std::vector<unsigned char>* b, T v) {
  const size_t at = b->size();
  b->resize(at + sizeof(T));
  std::memcpy(b->data() + at, &v, sizeof(T));
}

void PutString(std::vector<unsigned char>* b, const std::string& s) {
  Put<unsigned>(b, static_cast<unsigned>(s.size()));
  const size_t at = b->size();
  b->resize(at + s.size());
  if (!s.empty()) std::memcpy(b->data() + at, s.data(), s.size());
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
  bool GetString(std::string* s) {
    unsigned len = 0;
    if (!Get(&len) || len > n_ - i_) return false;
    s->assign(reinterpret_cast<const char*>(p_ + i_), len);
    i_ += len;
    return true;
  }
  bool done() const { return i_ == n_; }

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
  std::istringstream yaml(ScenarioToYaml(sc));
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
  Scenario sc = LoadScenarioFromYaml(s.yaml, "recorded scenario '" + s.name + "'");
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

bool RecordingWriter::Open(const std::string& path, const Simulation& sim, std::string* error) {
  Close();
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    if (error) *error = path + ": cannot create recording: " + std::strerror(errno);
    return false;
  }
  const std::string header =
      std::string("build: tendril ") + TENDRIL_VERSION + "\n" + ScenarioDescription(sim.scenario());
  std::fwrite(kMagic, 1, sizeof kMagic, file_);
  const unsigned version = kRecordingVersion, len = static_cast<unsigned>(header.size());
  std::fwrite(&version, sizeof version, 1, file_);
  std::fwrite(&len, sizeof len, 1, file_);
  std::fwrite(header.data(), 1, header.size(), file_);
  buf_.reserve(4096);
  faults_seen_ = sim.faults().size();
  guide_events_seen_ = sim.guide_events().size();
  guide_path_written_.reset();
  cycles_ = 0;
  return !std::ferror(file_);
}

void RecordingWriter::WriteRecord(unsigned char type) {
  const unsigned len = static_cast<unsigned>(buf_.size());
  const unsigned crc = Crc32(buf_.data(), buf_.size());
  std::unique_lock<std::mutex> io;  // held while the drain thread may run
  if (!ring_.empty()) {
    if (RingPush(type, len, crc)) return;
    // The ring is full (or the record is larger than the ring): write the ring out here, in
    // order, then this record directly, all under io_mutex_ so the drain thread's fwrite and
    // fflush cannot come between them.
    io = std::unique_lock<std::mutex>(io_mutex_);
    ++ring_overflows_;
    RingDrainLocked();
  }
  std::fputc(type, file_);
  std::fwrite(&len, sizeof len, 1, file_);
  std::fwrite(buf_.data(), 1, buf_.size(), file_);
  std::fwrite(&crc, sizeof crc, 1, file_);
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
  const PlantReading& r = sim.reading();
  const PlannerOutput& out = sim.planner_output();
  buf_.clear();
  Put<double>(&buf_, r.time_s);
  Put<unsigned short>(&buf_, static_cast<unsigned short>(r.q.size()));
  for (int i = 0; i < r.q.size(); ++i) Put<double>(&buf_, r.q[i]);
  const VecQ& qdot = sim.commanded_qdot();
  for (int i = 0; i < r.q.size(); ++i) Put<double>(&buf_, qdot[i]);
  for (int i = 0; i < 3; ++i) Put<double>(&buf_, r.tip[i]);
  for (int i = 0; i < 3; ++i) Put<double>(&buf_, sim.target()[i]);
  Put<unsigned short>(&buf_, static_cast<unsigned short>(sim.obstacles().size()));
  for (const Obstacle& o : sim.obstacles()) {
    for (int i = 0; i < 3; ++i) Put<double>(&buf_, o.center[i]);
    Put<double>(&buf_, o.radius);
  }
  Put<double>(&buf_, out.w);
  Put<double>(&buf_, out.min_rho);
  Put<int>(&buf_, out.active_repulsions);
  Put<unsigned char>(&buf_, sim.holding() ? 1 : 0);
  WriteRecord(kCycleRecord);
  WriteEstimate(sim);
  WriteCarrot(sim);
  if (++cycles_ % 100 == 0 && ring_.empty()) Flush();  // else the drain thread flushes
}

void RecordingWriter::WriteEstimate(const Simulation& sim) {
  const StateEstimator* e = sim.estimator();
  if (!e) return;
  const VecQ& q = e->estimate();
  const EstimateReport r = e->report();
  buf_.clear();
  Put<double>(&buf_, sim.reading().time_s);
  Put<unsigned short>(&buf_, static_cast<unsigned short>(q.size()));
  for (int i = 0; i < q.size(); ++i) Put<double>(&buf_, q[i]);
  for (int i = 0; i < 3; ++i) Put<double>(&buf_, r.innovation[i]);
  Put<double>(&buf_, r.disagreement);
  Put<double>(&buf_, r.sigma);
  Put<unsigned char>(&buf_, e->mismatch() ? 1 : 0);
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
  buf_.clear();
  Put<double>(&buf_, sim.time());
  Put<unsigned short>(&buf_, static_cast<unsigned short>(n));
  Put<unsigned short>(&buf_, static_cast<unsigned short>(dof));
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < dof; ++i) Put<double>(&buf_, path->waypoints[k][i]);
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) Put<double>(&buf_, path->tip_curve[k][i]);
  }
  WriteRecord(kGuidePathRecord);
}

void RecordingWriter::WriteCarrot(const Simulation& sim) {
  const GuideCarrot* c = sim.guide_carrot();
  if (!c) return;
  buf_.clear();
  Put<double>(&buf_, sim.reading().time_s);
  Put<unsigned short>(&buf_, static_cast<unsigned short>(c->q.size()));
  for (int i = 0; i < 3; ++i) Put<double>(&buf_, c->tip[i]);
  for (int i = 0; i < c->q.size(); ++i) Put<double>(&buf_, c->q[i]);
  Put<unsigned char>(&buf_, c->at_end ? 1 : 0);
  for (int i = 0; i < 3; ++i) Put<double>(&buf_, c->goal_tip[i]);
  WriteRecord(kCarrotRecord);
}

void RecordingWriter::WriteEvent(double time, EventKind kind, const std::string& detail) {
  if (!file_) return;
  buf_.clear();
  Put<double>(&buf_, time);
  PutString(&buf_, EventKindName(kind));
  PutString(&buf_, detail);
  WriteRecord(kEventRecord);
}

void RecordingWriter::WriteScenario(const Simulation& sim) {
  if (!file_) return;
  buf_.clear();
  Put<double>(&buf_, sim.time());
  PutString(&buf_, ScenarioDescription(sim.scenario()));
  WriteRecord(kScenarioRecord);
  Restarted(sim);
}

void RecordingWriter::WriteParams(double time, const PlannerParams& params) {
  if (!file_) return;
  buf_.clear();
  Put<double>(&buf_, time);
  PutString(&buf_, PlannerParamsToYaml(params));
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
  WriteFaults(sim);
  WriteGuideEvents(sim);
}

void RecordingWriter::Flush() {
  if (file_ && ring_.empty()) std::fflush(file_);
}

void RecordingWriter::Close() {
  if (!file_) return;
  StopBackgroundWrites();
  std::fclose(file_);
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
  while (tail != head) {
    const size_t off = tail % n;
    const size_t chunk = std::min(head - tail, n - off);
    std::fwrite(ring_.data() + off, 1, chunk, file_);
    tail += chunk;
  }
  ring_tail_.store(tail, std::memory_order_release);
  std::fflush(file_);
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

// Names a record in errors: "file: record 12 at byte 3456".
struct RecordPlace {
  const std::string& path;
  long long index;
  size_t byte;
  std::string Where() const {
    return path + ": record " + std::to_string(index) + " at byte " + std::to_string(byte);
  }
};

// The readers of RecordingWriter's records, one per Write*; false if the payload is malformed.
bool ReadCycle(Cursor* c, const RecordPlace& at, Recording* rec) {
  RecordedCycle cy;
  unsigned short n = 0, nobs = 0;
  bool ok = c->Get(&cy.time) && c->Get(&n);
  const RecordedScenario& part = rec->scenarios.back();
  if (ok && n != part.dof) {
    throw ConfigError(at.Where() + " is a cycle of " + std::to_string(n) +
                      " actuators, but its scenario '" + part.name + "' (robot '" + part.robot +
                      "') has " + std::to_string(part.dof));
  }
  cy.q.resize(n);
  cy.qdot.resize(n);
  for (int k = 0; ok && k < n; ++k) ok = c->Get(&cy.q[k]);
  for (int k = 0; ok && k < n; ++k) ok = c->Get(&cy.qdot[k]);
  for (int k = 0; ok && k < 3; ++k) ok = c->Get(&cy.tip[k]);
  for (int k = 0; ok && k < 3; ++k) ok = c->Get(&cy.target[k]);
  ok = ok && c->Get(&nobs);
  cy.obstacles.resize(ok ? nobs : 0);
  for (Obstacle& o : cy.obstacles) {
    for (int k = 0; ok && k < 3; ++k) ok = c->Get(&o.center[k]);
    ok = ok && c->Get(&o.radius);
  }
  unsigned char hold = 0;
  ok = ok && c->Get(&cy.w) && c->Get(&cy.min_rho) && c->Get(&cy.active_repulsions) &&
       c->Get(&hold) && c->done();
  cy.hold = hold != 0;
  if (ok) rec->cycles.push_back(std::move(cy));
  return ok;
}

bool ReadEvent(Cursor* c, Recording* rec) {
  RecordedEvent ev;
  const bool ok =
      c->Get(&ev.time) && c->GetString(&ev.name) && c->GetString(&ev.detail) && c->done();
  ParseEventKind(ev.name, &ev.kind);
  ev.cycle_index = rec->cycles.size();
  if (ok) rec->events.push_back(std::move(ev));
  return ok;
}

bool ReadScenario(Cursor* c, const RecordPlace& at, Recording* rec) {
  double time = 0;
  std::string text;
  if (!(c->Get(&time) && c->GetString(&text) && c->done())) return false;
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
  std::string text;
  if (!(c->Get(&p.time) && c->GetString(&text) && c->done())) return false;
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
  unsigned short n = 0;
  if (!(c->Get(&e.time) && c->Get(&n)) || n != rec->cycles.back().q.size()) return false;
  e.q.resize(n);
  for (int i = 0; i < n; ++i) {
    if (!c->Get(&e.q[i])) return false;
  }
  unsigned char mismatch = 0;
  if (!(c->Get(&e.innovation[0]) && c->Get(&e.innovation[1]) && c->Get(&e.innovation[2]) &&
        c->Get(&e.disagreement) && c->Get(&e.sigma) && c->Get(&mismatch) && c->done())) {
    return false;
  }
  e.mismatch = mismatch != 0;
  rec->estimates.push_back(std::move(e));
  return true;
}

// A guide path record: the path in effect from the next cycle on, with its part's dof.
bool ReadGuidePath(Cursor* c, Recording* rec) {
  RecordedGuidePath p;
  unsigned short n = 0, dof = 0;
  if (!(c->Get(&p.time) && c->Get(&n) && c->Get(&dof))) return false;
  if (n > 0 && dof != rec->scenarios.back().dof) return false;
  p.waypoints.assign(n, VecQ::Zero(dof));
  p.tip_curve.assign(n, Vec3::Zero());
  for (VecQ& q : p.waypoints) {
    for (int i = 0; i < dof; ++i) {
      if (!c->Get(&q[i])) return false;
    }
  }
  for (Vec3& x : p.tip_curve) {
    for (int i = 0; i < 3; ++i) {
      if (!c->Get(&x[i])) return false;
    }
  }
  if (!c->done()) return false;
  p.first_cycle = rec->cycles.size();
  rec->guide_paths.push_back(std::move(p));
  return true;
}

// A carrot record: belongs to the cycle read last, whose dof it must have.
bool ReadCarrot(Cursor* c, Recording* rec) {
  if (rec->cycles.empty()) return false;
  RecordedCarrot r;
  r.cycle = rec->cycles.size() - 1;
  double time = 0;
  unsigned short n = 0;
  if (!(c->Get(&time) && c->Get(&n)) || n != rec->cycles.back().q.size()) return false;
  for (int i = 0; i < 3; ++i) {
    if (!c->Get(&r.carrot.tip[i])) return false;
  }
  r.carrot.q.resize(n);
  for (int i = 0; i < n; ++i) {
    if (!c->Get(&r.carrot.q[i])) return false;
  }
  unsigned char at_end = 0;
  if (!c->Get(&at_end)) return false;
  r.carrot.at_end = at_end != 0;
  for (int i = 0; i < 3; ++i) {
    if (!c->Get(&r.carrot.goal_tip[i])) return false;
  }
  if (!c->done()) return false;
  rec->carrots.push_back(std::move(r));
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
  return false;
}

}  // namespace

Recording LoadRecording(const std::string& path) {
  const std::vector<unsigned char> data = ReadWholeFile(path);
  Recording rec;
  size_t i = ReadHeader(path, data, &rec);
  // Records: type, length, payload, CRC of the payload (RecordingWriter::WriteRecord).
  for (long long index = 0; i < data.size(); ++index) {
    if (data.size() - i < 5) {
      rec.truncated = true;
      break;
    }
    const RecordPlace at{path, index, i};
    const unsigned char type = data[i];
    unsigned len = 0;
    std::memcpy(&len, data.data() + i + 1, 4);
    if (len > kMaxRecordBytes) throw ConfigError(at.Where() + " has an impossible length");
    if (data.size() - i - 5 < static_cast<size_t>(len) + 4) {
      rec.truncated = true;
      break;
    }
    const unsigned char* payload = data.data() + i + 5;
    unsigned crc = 0;
    std::memcpy(&crc, payload + len, 4);
    if (crc != Crc32(payload, len)) throw ConfigError(at.Where() + " fails its CRC");
    Cursor c(payload, len);
    if (!ReadRecord(type, &c, at, &rec)) {
      throw ConfigError(at.Where() + " is malformed (type " + std::to_string(type) + ")");
    }
    i += 5 + len + 4;
  }
  if (rec.truncated) {
    rec.warning = path + ": recording ends inside a record (cut short?); read " +
                  std::to_string(rec.cycles.size()) + " whole cycles";
  }
  return rec;
}

}  // namespace tendril
