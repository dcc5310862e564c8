// Recordings: round trip, truncation, foreign files, determinism, scenario switches, version 1.
#include "core/record/recording.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>

#include "core/base/config_error.h"
#include "tests/core/load_while_recording.h"

namespace tendril {
namespace {

// A file in a directory of this process only: ctest runs the tests of one executable as
// parallel processes, and other builds of the repository share the temporary directory, so a
// fixed name can be rewritten under a test by another one while it reads it back. The
// directory goes when the tests end (TempFiles).
std::string TempDirOfThisProcess() {
  return ::testing::TempDir() + "/tendril-recording-" + std::to_string(::getpid());
}

std::string TempPath(const std::string& name) {
  std::filesystem::create_directories(TempDirOfThisProcess());
  return TempDirOfThisProcess() + "/" + name;
}

class TempFiles : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(TempDirOfThisProcess()); }
};
[[maybe_unused]] ::testing::Environment* const kTempFiles =
    ::testing::AddGlobalTestEnvironment(new TempFiles);

// ring_bytes > 0: through the background writer's ring of that size. Uncompressed (version 2)
// unless told: most tests here look at the records' bytes (recording_blocks_test.cc: version 3).
std::string Record(double duration, const std::string& path, size_t ring_bytes = 0,
                   long long* ring_overflows = nullptr,
                   RecordingFormat format = RecordingFormat::kUncompressed) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.sim.duration = duration;
  sc.sim.tracker_noise = 0.0002;
  Simulation sim(sc);
  EXPECT_TRUE(sim.Start(nullptr));
  RecordingWriter w;
  std::string error;
  EXPECT_TRUE(w.Open(path, sim, &error, format)) << error;
  if (ring_bytes > 0) w.StartBackgroundWrites(ring_bytes, 0.002);
  for (long long c = 0; c < sim.TotalCycles(); ++c) {
    sim.Step();
    w.WriteCycle(sim);
    if (c == 10) w.WriteEvent(sim.time(), EventKind::kDrag, "obstacle 1 to (0.1, 0, 0.3)");
  }
  if (ring_overflows) *ring_overflows = w.ring_overflows();
  w.Close();
  return path;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Recording, RoundTripsEveryCycle) {
  const std::string path = Record(0.5, TempPath("a.trec"));
  const Recording rec = LoadRecording(path);
  EXPECT_FALSE(rec.truncated);
  EXPECT_EQ(rec.header.robot, "paper-sim");
  EXPECT_EQ(rec.header.scenario, "a1-moving-obstacles");
  EXPECT_EQ(rec.header.dof, 15);
  ASSERT_EQ(rec.cycles.size(), 500u);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_EQ(rec.events[0].kind, EventKind::kDrag);
  EXPECT_EQ(rec.cycles[0].obstacles.size(), 2u);
  EXPECT_NEAR(rec.cycles[499].time, 0.499, 1e-12);
  // The header carries the scenario as a loadable file.
  const std::string yaml = TempPath("from_rec.yaml");
  std::ofstream(yaml) << rec.header.scenario_yaml;
  EXPECT_EQ(LoadScenario(yaml).name, "a1-moving-obstacles");
}

TEST(Recording, TruncatedFileReadsUpToItsLastWholeCycle) {
  const std::string path = Record(0.2, TempPath("b.trec"));
  const std::string bytes = Slurp(path);
  const Recording full = LoadRecording(path);
  for (size_t cut : {bytes.size() - 1, bytes.size() - 7, bytes.size() / 2}) {
    const std::string cut_path = TempPath("cut.trec");
    std::ofstream(cut_path, std::ios::binary) << bytes.substr(0, cut);
    const Recording rec = LoadRecording(cut_path);
    EXPECT_TRUE(rec.truncated);
    EXPECT_FALSE(rec.warning.empty());
    ASSERT_GT(rec.cycles.size(), 0u);
    EXPECT_LT(rec.cycles.size(), full.cycles.size());
    const RecordedCycle& last = rec.cycles.back();
    const RecordedCycle& same = full.cycles[rec.cycles.size() - 1];
    EXPECT_EQ(last.q, same.q);
  }
}

TEST(Recording, RejectsForeignAndCorruptFiles) {
  const std::string foreign = TempPath("foreign.trec");
  std::ofstream(foreign) << "name: not a recording\n";
  EXPECT_THROW(LoadRecording(foreign), ConfigError);
  EXPECT_THROW(LoadRecording(TempPath("does-not-exist.trec")), ConfigError);
  const std::string path = Record(0.1, TempPath("c.trec"));
  std::string bytes = Slurp(path);
  bytes[bytes.size() / 2] ^= 0x5A;  // flip bits in the middle of a record
  const std::string bad = TempPath("flipped.trec");
  std::ofstream(bad, std::ios::binary) << bytes;
  try {
    LoadRecording(bad);
    FAIL() << "corrupt record accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

TEST(Recording, SameScenarioAndSeedGiveBitIdenticalFiles) {
  const std::string a = Record(1.0, TempPath("d1.trec"));
  const std::string b = Record(1.0, TempPath("d2.trec"));
  EXPECT_EQ(Slurp(a), Slurp(b));
  // Compressed too: blocks end by record count, at one zstd level (docs/CONVENTIONS.md).
  const RecordingFormat z = RecordingFormat::kCompressed;
  const std::string za = Slurp(Record(1.0, TempPath("z1.trec"), 0, nullptr, z));
  EXPECT_EQ(za, Slurp(Record(1.0, TempPath("z2.trec"), 0, nullptr, z)));
  EXPECT_LT(za.size(), Slurp(a).size() / 2);  // tracker noise in every tip and qdot
}

// The worker's recordings (docs/ARCHITECTURE.md, Threads) go through a ring written out by the
// recorder's own thread: the file holds the same bytes, also when the ring fills up and the
// caller has to write it out itself.
TEST(Recording, BackgroundWritesGiveTheSameBytes) {
  const std::string direct = Slurp(Record(1.0, TempPath("bg0.trec")));
  long long overflows = -1;
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bg1.trec"), 1 << 20, &overflows)), direct);
  EXPECT_EQ(overflows, 0);
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bg2.trec"), 1000, &overflows)), direct);
  EXPECT_GT(overflows, 0);  // a 1000-byte ring holds two cycles
  // A 16 KiB ring (about 40 cycles) wraps around some 25 times while the drain thread writes;
  // whether it also overflows depends on the scheduler, the bytes must not.
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bg3.trec"), 16 << 10)), direct);
  // Every cycle (394 bytes) is larger than a 300-byte ring: each one is written directly.
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bg4.trec"), 300, &overflows)), direct);
  EXPECT_GE(overflows, 1000);
  // Compressed: the blocks end at the same records whichever thread writes them.
  const RecordingFormat z = RecordingFormat::kCompressed;
  const std::string zdirect = Slurp(Record(1.0, TempPath("bgz0.trec"), 0, nullptr, z));
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bgz1.trec"), 1 << 20, nullptr, z)), zdirect);
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bgz2.trec"), 1000, nullptr, z)), zdirect);
  EXPECT_EQ(Slurp(Record(1.0, TempPath("bgz3.trec"), 16 << 10, nullptr, z)), zdirect);
}

// A GUI session as the worker records it: `n1` cycles of a1-moving-obstacles (paper-sim, 15
// actuators), then a load of e-prototype-line (prototype, 9 actuators) and `n2` cycles of it.
// `q` receives every cycle's actuator vector as written.
constexpr long long kCyclesBefore = 120, kCyclesAfter = 80;

std::string RecordTwoScenarios(const std::string& path, std::vector<VecQ>* q = nullptr,
                               RecordingFormat format = RecordingFormat::kUncompressed) {
  RecordingWriter w;
  std::string error;
  auto sim = std::make_unique<Simulation>(LoadScenario("a1-moving-obstacles"));
  EXPECT_TRUE(sim->Start(nullptr));
  EXPECT_TRUE(w.Open(path, *sim, &error, format)) << error;
  for (long long c = 0; c < kCyclesBefore + kCyclesAfter; ++c) {
    if (c == kCyclesBefore) testing_support::LoadWhileRecording(&sim, &w, "e-prototype-line");
    sim->Step();
    w.WriteCycle(*sim);
    if (q) q->push_back(sim->reading().q);
    if (c == 10) w.WriteEvent(sim->time(), EventKind::kDrag, "obstacle 1 to (0.1, 0, 0.3)");
  }
  w.Close();
  return path;
}

struct RecordSpan {
  unsigned char type;
  size_t begin, end;  // bytes [begin, end) of the whole record
};

// The records of a well-formed recording, by walking its layout.
std::vector<RecordSpan> Records(const std::string& bytes) {
  unsigned hlen = 0;
  std::memcpy(&hlen, bytes.data() + 12, 4);
  std::vector<RecordSpan> spans;
  for (size_t i = 16 + hlen; i + 5 <= bytes.size();) {
    unsigned len = 0;
    std::memcpy(&len, bytes.data() + i + 1, 4);
    spans.push_back({static_cast<unsigned char>(bytes[i]), i, i + 5 + len + 4});
    i = spans.back().end;
  }
  return spans;
}

RecordSpan ScenarioRecord(const std::string& bytes) {
  for (const RecordSpan& r : Records(bytes)) {
    if (r.type == 3) return r;
  }
  ADD_FAILURE() << "no scenario record";
  return {0, 0, 0};
}

std::string WriteBytes(const std::string& name, const std::string& bytes) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string WithVersion(std::string bytes, unsigned version) {
  std::memcpy(&bytes[8], &version, 4);
  return bytes;
}

TEST(Recording, ScenarioSwitchToAnotherDofReadsBackEveryCycle) {
  std::vector<VecQ> written;
  const std::string path = RecordTwoScenarios(TempPath("two.trec"), &written);
  const Recording rec = LoadRecording(path);
  EXPECT_FALSE(rec.truncated);
  EXPECT_EQ(rec.header.version, kUncompressedRecordingVersion);
  EXPECT_EQ(rec.header.scenario, "a1-moving-obstacles");  // the header stays the first part's
  EXPECT_EQ(rec.header.dof, 15);
  ASSERT_EQ(rec.scenarios.size(), 2u);
  EXPECT_EQ(rec.scenarios[0].first_cycle, 0u);
  EXPECT_EQ(rec.scenarios[0].time, 0.0);
  EXPECT_EQ(rec.scenarios[0].name, "a1-moving-obstacles");
  EXPECT_EQ(rec.scenarios[0].robot, "paper-sim");
  EXPECT_EQ(rec.scenarios[0].dof, 15);
  EXPECT_EQ(rec.scenarios[0].yaml, rec.header.scenario_yaml);
  EXPECT_EQ(rec.scenarios[1].first_cycle, static_cast<size_t>(kCyclesBefore));
  EXPECT_EQ(rec.scenarios[1].time, 0.0);  // the new simulation starts at t = 0
  EXPECT_EQ(rec.scenarios[1].name, "e-prototype-line");
  EXPECT_EQ(rec.scenarios[1].robot, "prototype");
  EXPECT_EQ(rec.scenarios[1].dof, 9);
  ASSERT_EQ(rec.cycles.size(), written.size());
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    const int dof = i < static_cast<size_t>(kCyclesBefore) ? 15 : 9;
    ASSERT_EQ(rec.cycles[i].q.size(), dof) << "cycle " << i;
    ASSERT_EQ(rec.cycles[i].qdot.size(), dof) << "cycle " << i;
    EXPECT_EQ(rec.cycles[i].q, written[i]) << "cycle " << i;
  }
  EXPECT_EQ(rec.cycles[kCyclesBefore - 1].obstacles.size(), 2u);
  EXPECT_EQ(rec.cycles[kCyclesBefore].obstacles.size(), 1u);

  EXPECT_EQ(rec.ScenarioIndexOf(0), 0u);
  EXPECT_EQ(rec.ScenarioIndexOf(kCyclesBefore - 1), 0u);
  EXPECT_EQ(rec.ScenarioIndexOf(kCyclesBefore), 1u);
  EXPECT_EQ(rec.ScenarioIndexOf(rec.cycles.size() - 1), 1u);
  EXPECT_EQ(rec.ScenarioIndexOf(rec.cycles.size() + 100), 1u);
  EXPECT_EQ(Recording().ScenarioIndexOf(5), 0u);
}

TEST(Recording, FaultsOfARestartedSimulationAreRecorded) {
  // A GUI reset replaces the simulation with a fresh one of the same scenario: its first fault
  // must reach the file although the old simulation had raised more.
  const std::string path = TempPath("restart.trec");
  auto sim = std::make_unique<Simulation>(LoadScenario("a1-moving-obstacles"));
  ASSERT_TRUE(sim->Start(nullptr));
  RecordingWriter w;
  std::string error;
  ASSERT_TRUE(w.Open(path, *sim, &error)) << error;
  for (HoldCause cause : {HoldCause::kOperatorHold, HoldCause::kOverrun}) {
    sim->Hold(cause, "before the reset");
    sim->Rearm();
    sim->Step();
    w.WriteCycle(*sim);
  }
  sim = std::make_unique<Simulation>(LoadScenario("a1-moving-obstacles"));
  ASSERT_TRUE(sim->Start(nullptr));
  w.Restarted(*sim);
  sim->Hold(HoldCause::kPlannerNan, "the reset");
  sim->Step();
  w.WriteCycle(*sim);
  w.Close();
  const Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.events.size(), 3u);
  EXPECT_EQ(rec.events[2].detail, "planner-nan: the reset");
  EXPECT_EQ(rec.events[2].kind, EventKind::kFault);
  EXPECT_EQ(rec.events[2].cycle_index, 2u);
}

TEST(Recording, ParameterChangesReadBackExactlyAndHoldWithinTheirPart) {
  const std::string path = TempPath("params.trec");
  auto sim = std::make_unique<Simulation>(LoadScenario("a1-moving-obstacles"));
  const PlannerParams original = sim->scenario().planner;
  ASSERT_TRUE(sim->Start(nullptr));
  RecordingWriter w;
  std::string error;
  ASSERT_TRUE(w.Open(path, *sim, &error)) << error;
  PlannerParams changed = original;
  changed.rho0 = static_cast<double>(0.0375f);  // a GUI slider's float: 17 digits to read back
  changed.k = 1.0 / 3.0;
  changed.psp_mode = PspMode::kClosest;
  for (int c = 0; c < 30; ++c) {
    if (c == 10) w.WriteParams(sim->time(), changed);
    if (c == 20) {  // a load: the new part runs under its own scenario's parameters
      sim = std::make_unique<Simulation>(LoadScenario("a1-moving-obstacles"));
      ASSERT_TRUE(sim->Start(nullptr));
      w.WriteScenario(*sim);
    }
    sim->Step();
    w.WriteCycle(*sim);
  }
  w.Close();
  const Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.params.size(), 1u);
  EXPECT_EQ(rec.params[0].first_cycle, 10u);
  EXPECT_EQ(rec.params[0].params.rho0, changed.rho0);
  EXPECT_EQ(rec.params[0].params.k, changed.k);
  EXPECT_EQ(DescribeParamChanges(changed, rec.params[0].params), "no change");
  EXPECT_EQ(rec.ParamsAt(9, original).rho0, original.rho0);
  EXPECT_EQ(rec.ParamsAt(10, original).rho0, changed.rho0);
  EXPECT_EQ(rec.ParamsAt(19, original).psp_mode, PspMode::kClosest);
  EXPECT_EQ(rec.ParamsAt(20, original).rho0, original.rho0) << "a change outlived its part";
}

TEST(Recording, ScenarioIndexOfSkipsPartsWithoutCycles) {
  Recording rec;
  rec.scenarios.resize(4);
  rec.scenarios[1].first_cycle = 10;
  rec.scenarios[2].first_cycle = 10;  // loaded twice while paused: part 1 ran no cycle
  rec.scenarios[3].first_cycle = 30;
  EXPECT_EQ(rec.ScenarioIndexOf(9), 0u);
  EXPECT_EQ(rec.ScenarioIndexOf(10), 2u);
  EXPECT_EQ(rec.ScenarioIndexOf(29), 2u);
  EXPECT_EQ(rec.ScenarioIndexOf(30), 3u);
}

TEST(Recording, EventsKnowHowManyCyclesPrecedeThem) {
  const Recording rec = LoadRecording(RecordTwoScenarios(TempPath("ev.trec")));
  ASSERT_EQ(rec.events.size(), 2u);
  EXPECT_EQ(rec.events[0].kind, EventKind::kDrag);
  EXPECT_EQ(rec.events[0].cycle_index, 11u);  // written after the 11th cycle
  EXPECT_EQ(rec.events[1].kind, EventKind::kLoad);
  EXPECT_EQ(rec.events[1].cycle_index, static_cast<size_t>(kCyclesBefore));
  EXPECT_EQ(rec.events[1].cycle_index, rec.scenarios[1].first_cycle);
}

TEST(Recording, CycleOfTheWrongDofIsAClearError) {
  // Without its scenario record, the prototype's cycles claim to be paper-sim's.
  const std::string bytes = Slurp(RecordTwoScenarios(TempPath("nodof.trec")));
  const RecordSpan sr = ScenarioRecord(bytes);
  const std::string path =
      WriteBytes("no-scenario-record.trec", bytes.substr(0, sr.begin) + bytes.substr(sr.end));
  try {
    LoadRecording(path);
    FAIL() << "a 9-actuator cycle accepted under a 15-actuator scenario";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("record "), std::string::npos) << what;
    EXPECT_NE(what.find("at byte " + std::to_string(sr.begin)), std::string::npos) << what;
    EXPECT_NE(what.find("9 actuators"), std::string::npos) << what;
    EXPECT_NE(what.find("a1-moving-obstacles"), std::string::npos) << what;
  }
}

TEST(Recording, TruncatedInsideTheScenarioRecordKeepsTheCyclesBeforeIt) {
  const std::string bytes = Slurp(RecordTwoScenarios(TempPath("cutsc.trec")));
  const RecordSpan sr = ScenarioRecord(bytes);
  for (size_t cut : {sr.begin + 3, (sr.begin + sr.end) / 2, sr.end - 1}) {
    const Recording rec = LoadRecording(WriteBytes("cut-scenario.trec", bytes.substr(0, cut)));
    EXPECT_TRUE(rec.truncated) << cut;
    EXPECT_EQ(rec.cycles.size(), static_cast<size_t>(kCyclesBefore)) << cut;
    EXPECT_EQ(rec.scenarios.size(), 1u) << cut;
    ASSERT_EQ(rec.events.size(), 2u) << cut;  // the drag and the load before it
    EXPECT_EQ(rec.events[1].kind, EventKind::kLoad);
  }
  // Cut right after it: the new scenario is known, none of its cycles.
  const Recording rec = LoadRecording(WriteBytes("cut-after.trec", bytes.substr(0, sr.end + 2)));
  EXPECT_TRUE(rec.truncated);
  ASSERT_EQ(rec.scenarios.size(), 2u);
  EXPECT_EQ(rec.scenarios[1].first_cycle, rec.cycles.size());
}

TEST(Recording, CorruptScenarioRecordIsRejected) {
  std::string bytes = Slurp(RecordTwoScenarios(TempPath("badsc.trec")));
  const RecordSpan sr = ScenarioRecord(bytes);
  bytes[(sr.begin + sr.end) / 2] ^= 0x5A;
  try {
    LoadRecording(WriteBytes("bad-scenario.trec", bytes));
    FAIL() << "corrupt scenario record accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

TEST(Recording, ReadsVersion1Files) {
  // Version 1 had the same layout without scenario records.
  const std::string v2 = Slurp(Record(0.2, TempPath("v2.trec")));
  const Recording now = LoadRecording(TempPath("v2.trec"));
  const Recording old = LoadRecording(WriteBytes("v1.trec", WithVersion(v2, 1)));
  EXPECT_EQ(old.header.version, 1u);
  EXPECT_EQ(old.header.scenario, "a1-moving-obstacles");
  ASSERT_EQ(old.scenarios.size(), 1u);
  EXPECT_EQ(old.scenarios[0].dof, 15);
  EXPECT_EQ(old.scenarios[0].yaml, now.header.scenario_yaml);
  ASSERT_EQ(old.cycles.size(), now.cycles.size());
  for (size_t i = 0; i < old.cycles.size(); ++i) EXPECT_EQ(old.cycles[i].q, now.cycles[i].q);
  ASSERT_EQ(old.events.size(), 1u);
  EXPECT_EQ(old.events[0].cycle_index, 11u);

  // Version 1 knows no scenario records, and later versions are refused by name.
  const std::string two = Slurp(RecordTwoScenarios(TempPath("v1two.trec")));
  EXPECT_THROW(LoadRecording(WriteBytes("v1-with-scenario.trec", WithVersion(two, 1))),
               ConfigError);
  try {
    LoadRecording(WriteBytes("v4.trec", WithVersion(v2, kRecordingVersion + 1)));
    FAIL() << "a future version accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("version 4"), std::string::npos) << e.what();
  }
}

void ExpectSameScenario(const Scenario& got, const Scenario& want) {
  EXPECT_EQ(got.name, want.name);
  EXPECT_EQ(got.robot.name, want.robot.name);
  EXPECT_EQ(got.robot.dof(), want.robot.dof());
  EXPECT_EQ(got.planner.method, want.planner.method);
  EXPECT_DOUBLE_EQ(got.planner.k, want.planner.k);
  EXPECT_DOUBLE_EQ(got.planner.eta, want.planner.eta);
  EXPECT_DOUBLE_EQ(got.planner.rho0, want.planner.rho0);
  EXPECT_DOUBLE_EQ(got.planner.sigma, want.planner.sigma);
  EXPECT_DOUBLE_EQ(got.planner.mu, want.planner.mu);
  EXPECT_EQ(got.planner.psp_per_segment, want.planner.psp_per_segment);
  EXPECT_DOUBLE_EQ(got.sim.dt, want.sim.dt);
  EXPECT_DOUBLE_EQ(got.sim.tracker_noise, want.sim.tracker_noise);
  EXPECT_LT((got.initial_q - want.initial_q).norm(), 1e-9);
  EXPECT_LT((got.target.position - want.target.position).norm(), 1e-9);
  ASSERT_EQ(got.obstacles.size(), want.obstacles.size());
  for (size_t b = 0; b < got.obstacles.size(); ++b) {
    EXPECT_LT((got.obstacles[b].center - want.obstacles[b].center).norm(), 1e-12);
    EXPECT_LT((got.obstacles[b].velocity - want.obstacles[b].velocity).norm(), 1e-12);
    const SphereShape& got_sphere = std::get<SphereShape>(got.obstacles[b].shape);
    const SphereShape& want_sphere = std::get<SphereShape>(want.obstacles[b].shape);
    EXPECT_DOUBLE_EQ(got_sphere.radius, want_sphere.radius);
    EXPECT_EQ(got_sphere.draw_mesh, want_sphere.draw_mesh);
  }
}

TEST(Recording, RecordedScenariosLoadBack) {
  const Recording rec = LoadRecording(RecordTwoScenarios(TempPath("load.trec")));
  ASSERT_EQ(rec.scenarios.size(), 2u);
  const Scenario a = LoadRecordedScenario(rec.scenarios[0]);
  const Scenario e = LoadRecordedScenario(rec.scenarios[1]);
  ExpectSameScenario(a, LoadScenario("a1-moving-obstacles"));
  ExpectSameScenario(e, LoadScenario("e-prototype-line"));
  EXPECT_EQ(e.file, "");
}

TEST(Recording, RecordedScenarioThatDoesNotLoadNamesItself) {
  RecordedScenario s;
  s.name = "lost";
  s.dof = 15;
  s.yaml = "name: lost\nrobot: no-such-robot\ntarget: {position: [0, 0, 0.3]}\n";
  try {
    LoadRecordedScenario(s);
    FAIL() << "a scenario with a missing robot loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("recorded scenario 'lost'"), std::string::npos)
        << e.what();
  }
  s.yaml = "name: [unclosed\n";
  EXPECT_THROW(LoadRecordedScenario(s), ConfigError);
  // A robot whose file changed since the recording: the dof no longer fits its cycles.
  s.yaml = ScenarioToYaml(LoadScenario("e-prototype-line"));
  try {
    LoadRecordedScenario(s);
    FAIL() << "a 9-actuator robot accepted for a 15-actuator part";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("actuators"), std::string::npos) << e.what();
  }
}

TEST(Crc32, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const unsigned char*>(s), 9), 0xCBF43926u);
}

}  // namespace
}  // namespace tendril

namespace tendril {
namespace {

// One record as RecordingWriter frames it: type, length, payload, CRC of the payload.
std::string Framed(unsigned char type, const std::string& payload) {
  std::string r(1, static_cast<char>(type));
  const unsigned len = static_cast<unsigned>(payload.size());
  const unsigned crc = Crc32(reinterpret_cast<const unsigned char*>(payload.data()), len);
  r.append(reinterpret_cast<const char*>(&len), 4);
  r += payload;
  r.append(reinterpret_cast<const char*>(&crc), 4);
  return r;
}

template <typename T>
void Append(std::string* s, T v) {
  s->append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Runs `sc` to its end, recording every cycle into `path` (version 3) and calling
// `after(sim, writer, cycle)` after each; returns the cycles run.
long long RecordRun(
    const Scenario& sc, const std::string& path,
    const std::function<void(const Simulation&, RecordingWriter*, long long)>& after) {
  Simulation sim(sc);
  EXPECT_TRUE(sim.Start(nullptr));
  RecordingWriter w;
  std::string error;
  EXPECT_TRUE(w.Open(path, sim, &error)) << error;
  for (long long c = 0; c < sim.TotalCycles(); ++c) {
    sim.Step();
    w.WriteCycle(sim);
    after(sim, &w, c);
  }
  w.Close();
  return sim.TotalCycles();
}

// Device link counts (docs/DEVICES.md, Timing) read back with the cycles they follow; files
// without them (every simulated run) load with none.
TEST(Recording, DeviceLinkCountsReadBackAfterTheirCycle) {
  Scenario sc = LoadScenario("e-prototype-line");
  sc.sim.duration = 0.05;
  const std::string path = TempPath("link.trec");
  RecordedLink link;
  link.stats.drive_late_replies = 107;
  link.stats.drive_lost_replies = 1;
  link.stats.drive_missed_exchanges = 3;
  link.stats.drive_retried_exchanges = 104;
  link.stats.tracker_late_replies = 2;
  link.stats.tracker_lost_replies = 5;
  link.stats.tracker_frames = 812;
  link.stats.motor_commands = 2400;
  link.stats.drive_max_state_age_ms = 74.5;
  link.stats.drive_state_age_ms = 21.25;
  link.stats.tracker_age_ms = -1;
  link.stats.drive_host_stalls = 2;
  link.stats.tracker_host_stalls = 1;
  const long long cycles =
      RecordRun(sc, path, [&](const Simulation& sim, RecordingWriter* w, long long c) {
        if (c != 19) return;
        link.time = sim.time();
        w->WriteLink(link);
      });
  const Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.links.size(), 1u);
  const RecordedLink& got = rec.links[0];
  EXPECT_EQ(got.cycle_index, 20u);
  EXPECT_DOUBLE_EQ(got.time, link.time);
  EXPECT_EQ(got.stats.drive_late_replies, 107u);
  EXPECT_EQ(got.stats.drive_lost_replies, 1u);
  EXPECT_EQ(got.stats.drive_missed_exchanges, 3u);
  EXPECT_EQ(got.stats.drive_retried_exchanges, 104u);
  EXPECT_EQ(got.stats.tracker_late_replies, 2u);
  EXPECT_EQ(got.stats.tracker_lost_replies, 5u);
  EXPECT_EQ(got.stats.tracker_frames, 812u);
  EXPECT_EQ(got.stats.motor_commands, 2400u);
  EXPECT_DOUBLE_EQ(got.stats.drive_max_state_age_ms, 74.5);
  EXPECT_DOUBLE_EQ(got.stats.drive_state_age_ms, 21.25);
  EXPECT_DOUBLE_EQ(got.stats.tracker_age_ms, -1);
  EXPECT_EQ(got.stats.drive_host_stalls, 2u);
  EXPECT_EQ(got.stats.tracker_host_stalls, 1u);
  EXPECT_EQ(rec.cycles.size(), static_cast<size_t>(cycles));

  EXPECT_TRUE(LoadRecording(Record(0.05, TempPath("nolink.trec"))).links.empty());
}

TEST(Recording, TheMeasuredCoilAxisReadsBackWithItsCycle) {
  // The realistic plant's tracker measures the coil's axis (record type 12, with the frame's
  // time); the kinematic plant of the paper's scenarios measures none and writes none.
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.robot = LoadRobotModel("paper-sim-realistic");
  sc.sim.duration = 0.2;
  const std::string path = TempPath("axis.trec");
  std::vector<Vec3> written;
  std::vector<double> frame_time;
  std::vector<bool> measured;
  RecordRun(sc, path, [&](const Simulation& sim, RecordingWriter*, long long) {
    measured.push_back(sim.reading().tip_axis_measured);
    written.push_back(sim.reading().tip_axis);
    frame_time.push_back(sim.reading().tip_time_s);
  });
  const Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.cycles.size(), measured.size());
  size_t with_axis = 0;
  for (size_t c = 0; c < rec.cycles.size(); ++c) {
    EXPECT_EQ(rec.cycles[c].tip_axis_measured, measured[c]) << c;
    if (!measured[c]) continue;
    ++with_axis;
    EXPECT_EQ(rec.cycles[c].tip_axis, written[c]) << c;
    EXPECT_EQ(rec.cycles[c].tip_frame_time, frame_time[c]) << c;
    EXPECT_NEAR(rec.cycles[c].tip_axis.norm(), 1, 1e-9);
  }
  EXPECT_GT(with_axis, 5u);
  for (const RecordedCycle& c : LoadRecording(Record(0.05, TempPath("noaxis.trec"))).cycles) {
    EXPECT_FALSE(c.tip_axis_measured);
  }
}

TEST(Recording, LinkRecordsWithMoreValuesLoadAndBrokenOnesAreRefused) {
  const std::string base = Slurp(Record(0.02, TempPath("linkx.trec")));
  // A later build's record with two values more: the known ones are read, the rest skipped.
  std::string longer;
  Append<double>(&longer, 0.5);
  Append<unsigned short>(&longer, 15);
  for (int i = 0; i < 15; ++i) Append<double>(&longer, 10.0 + i);
  const Recording rec = LoadRecording(WriteBytes("linklong.trec", base + Framed(6, longer)));
  ASSERT_EQ(rec.links.size(), 1u);
  EXPECT_EQ(rec.links[0].stats.drive_late_replies, 10u);
  EXPECT_EQ(rec.links[0].stats.motor_commands, 17u);
  EXPECT_DOUBLE_EQ(rec.links[0].stats.tracker_age_ms, 20.0);
  EXPECT_EQ(rec.links[0].stats.tracker_host_stalls, 22u);
  // An earlier build's record, without the host stalls (11 values): read, the stalls 0.
  std::string older;
  Append<double>(&older, 0.5);
  Append<unsigned short>(&older, 11);
  for (int i = 0; i < 11; ++i) Append<double>(&older, 10.0 + i);
  const Recording old = LoadRecording(WriteBytes("linkold.trec", base + Framed(6, older)));
  ASSERT_EQ(old.links.size(), 1u);
  EXPECT_DOUBLE_EQ(old.links[0].stats.tracker_age_ms, 20.0);
  EXPECT_EQ(old.links[0].stats.drive_host_stalls, 0u);
  EXPECT_EQ(old.links[0].stats.tracker_host_stalls, 0u);
  // A count that is not a number, or fewer bytes than it says: malformed, named as such.
  std::string nan;
  Append<double>(&nan, 0.5);
  Append<unsigned short>(&nan, 1);
  Append<double>(&nan, std::nan(""));
  EXPECT_THROW(LoadRecording(WriteBytes("linknan.trec", base + Framed(6, nan))), ConfigError);
  std::string cut;
  Append<double>(&cut, 0.5);
  Append<unsigned short>(&cut, 4);
  Append<double>(&cut, 1.0);
  try {
    LoadRecording(WriteBytes("linkcut.trec", base + Framed(6, cut)));
    FAIL() << "a cut link record accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("malformed (type 6)"), std::string::npos) << e.what();
  }
}

// Guide records (types 9 and 10): a path of another dof than its part's, a carrot before any
// cycle or of another dof, and a cut one are malformed, named by type; an empty path (none in
// effect) is fine. Unguided runs have none (their files are as before).
TEST(Recording, GuideRecordsOfTheWrongShapeAreRefused) {
  const std::string base = Slurp(Record(0.02, TempPath("guide.trec")));
  EXPECT_TRUE(LoadRecording(TempPath("guide.trec")).guide_paths.empty());
  EXPECT_TRUE(LoadRecording(TempPath("guide.trec")).carrots.empty());
  auto path_record = [](int n, int dof) {
    std::string p;
    Append<double>(&p, 0.5);
    Append<unsigned short>(&p, static_cast<unsigned short>(n));
    Append<unsigned short>(&p, static_cast<unsigned short>(dof));
    for (int i = 0; i < n * (dof + 3); ++i) Append<double>(&p, 0.001 * i);
    return p;
  };
  const Recording ok = LoadRecording(WriteBytes(
      "guideok.trec", base + Framed(9, path_record(2, 15)) + Framed(9, path_record(0, 0))));
  ASSERT_EQ(ok.guide_paths.size(), 2u);
  ASSERT_EQ(ok.guide_paths[0].waypoints.size(), 2u);
  EXPECT_EQ(ok.guide_paths[0].waypoints[1][14], 0.001 * 29);
  EXPECT_EQ(ok.guide_paths[0].tip_curve[1][2], 0.001 * 35);
  EXPECT_TRUE(ok.guide_paths[1].waypoints.empty());
  auto refused = [&](const std::string& name, const std::string& bytes, int type) {
    try {
      LoadRecording(WriteBytes(name, bytes));
      ADD_FAILURE() << name << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("malformed (type " + std::to_string(type) + ")"),
                std::string::npos)
          << e.what();
    }
  };
  refused("guidedof.trec", base + Framed(9, path_record(2, 9)), 9);
  std::string cut = path_record(2, 15);
  cut.resize(cut.size() - 8);
  refused("guidecut.trec", base + Framed(9, cut), 9);
  auto carrot_record = [](int dof) {
    std::string c;
    Append<double>(&c, 0.5);
    Append<unsigned short>(&c, static_cast<unsigned short>(dof));
    for (int i = 0; i < 3 + dof; ++i) Append<double>(&c, 0.01 * i);
    Append<unsigned char>(&c, 1);
    for (int i = 0; i < 3; ++i) Append<double>(&c, 0.2 + 0.1 * i);  // the goal's tip
    return c;
  };
  const Recording with_carrot =
      LoadRecording(WriteBytes("carrotok.trec", base + Framed(10, carrot_record(15))));
  ASSERT_EQ(with_carrot.carrots.size(), 1u);
  EXPECT_EQ(with_carrot.carrots[0].cycle, with_carrot.cycles.size() - 1);
  EXPECT_TRUE(with_carrot.carrots[0].carrot.at_end);
  EXPECT_EQ(with_carrot.carrots[0].carrot.q[0], 0.03);
  EXPECT_EQ(with_carrot.carrots[0].carrot.goal_tip[2], 0.4);
  ASSERT_NE(with_carrot.CarrotAt(with_carrot.cycles.size() - 1), nullptr);
  EXPECT_EQ(with_carrot.CarrotAt(0), nullptr);
  refused("carrotdof.trec", base + Framed(10, carrot_record(9)), 10);
  std::string short_carrot = carrot_record(15);
  short_carrot.resize(short_carrot.size() - 8);  // the goal's tip cut short
  refused("carrotcut.trec", base + Framed(10, short_carrot), 10);
}

}  // namespace
}  // namespace tendril
