// Reading recordings (docs/CONVENTIONS.md, Recordings): LoadRecording, one reader per record
// type mirroring RecordingWriter's Write* (recording.cc), and the queries on a read Recording.
#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/base/config_error.h"
#include "core/base/yaml_reader.h"
#include "core/record/block_codec.h"
#include "core/record/record_fields.h"
#include "core/record/record_format.h"
#include "core/record/recording.h"

namespace tendril {

using namespace record_format;  // the file's record types

namespace {

// What the field lists (record_fields.h) read into where no Recorded* type holds the fields.
struct TextIn {
  double time = 0;
  std::string text;
};
struct CarrotIn {
  double time = 0;
  GuideCarrot carrot;
};
struct GuidePathIn {
  double time = 0;
  unsigned short n = 0, dof = 0;
  std::vector<VecQ> waypoints;
  std::vector<Vec3> tip_curve;
};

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

namespace {

// The newest of `records` (by first_cycle) in effect at `cycle`, if it is of that cycle's scenario
// part: a record of an earlier part is not this part's (a part that needs one writes its own).
template <class Record>
const Record* LatestOfPart(const Recording& rec, const std::vector<Record>& records, size_t cycle) {
  const auto after = std::upper_bound(records.begin(), records.end(), cycle,
                                      [](size_t c, const Record& r) { return c < r.first_cycle; });
  if (after == records.begin()) return nullptr;
  const size_t part_first =
      rec.scenarios.empty() ? 0 : rec.scenarios[rec.ScenarioIndexOf(cycle)].first_cycle;
  return (after - 1)->first_cycle < part_first ? nullptr : &*(after - 1);
}

}  // namespace

const RecordedGuidePath* Recording::GuidePathAt(size_t cycle) const {
  const RecordedGuidePath* latest = LatestOfPart(*this, guide_paths, cycle);
  return latest && !latest->waypoints.empty() ? latest : nullptr;
}

const RecordedObstacleTable* Recording::TableAt(size_t cycle) const {
  return LatestOfPart(*this, tables, cycle);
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
