// Recordings of runs: every cycle's state, world and planner diagnostics, plus events (faults,
// drags, parameter changes, plant switches), in a compact versioned binary file.
//
// Layout (little-endian): magic "TENDRILR", u32 version, u32 header length, header text (YAML:
// robot, scenario, planner, build, dof, and the whole scenario file), then records
// [u8 type][u32 payload length][payload][u32 CRC-32 of payload]. A file cut short by a crash or
// a kill reads back up to its last whole record.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/simulation.h"

namespace tendril {

inline constexpr unsigned kRecordingVersion = 1;

struct RecordingHeader {
  unsigned version = kRecordingVersion;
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
};

struct RecordedEvent {
  double time = 0;
  std::string kind;  // "fault", "drag", "param", "plant", ...
  std::string detail;
};

struct Recording {
  RecordingHeader header;
  std::vector<RecordedCycle> cycles;
  std::vector<RecordedEvent> events;
  bool truncated = false;  // the file ended inside a record (crash or kill); the rest is intact
  std::string warning;
};

class RecordingWriter {
 public:
  RecordingWriter() = default;
  ~RecordingWriter() { Close(); }
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Creates `path` and writes the header of `sim`'s scenario. False with *error on failure.
  bool Open(const std::string& path, const Simulation& sim, std::string* error);
  bool is_open() const { return file_ != nullptr; }
  // Appends the cycle `sim` just ran, and any fault events new since the last call.
  void WriteCycle(const Simulation& sim);
  void WriteEvent(double time, const std::string& kind, const std::string& detail);
  // Pushes buffered records to the OS (done every 100 cycles and on Close).
  void Flush();
  void Close();
  long long cycles_written() const { return cycles_; }

 private:
  void WriteRecord(unsigned char type);
  std::FILE* file_ = nullptr;
  std::vector<unsigned char> buf_;
  size_t faults_seen_ = 0;
  long long cycles_ = 0;
};

// Loads a recording; throws ConfigError "path: what is wrong" for foreign or corrupt files.
// A truncated tail is not an error: `truncated` is set and the whole records are returned.
Recording LoadRecording(const std::string& path);

// CRC-32 (IEEE 802.3, reflected 0xEDB88320) of `n` bytes.
unsigned Crc32(const unsigned char* data, size_t n);

}  // namespace tendril
