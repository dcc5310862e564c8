// Recordings: round trip, truncation, foreign files, determinism.
#include "core/recording.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "core/config_error.h"

namespace tendril {
namespace {

std::string Record(double duration, const std::string& path) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.sim.duration = duration;
  sc.sim.tracker_noise = 0.0002;
  Simulation sim(sc);
  EXPECT_TRUE(sim.Start(nullptr));
  RecordingWriter w;
  std::string error;
  EXPECT_TRUE(w.Open(path, sim, &error)) << error;
  for (long long c = 0; c < sim.TotalCycles(); ++c) {
    sim.Step();
    w.WriteCycle(sim);
    if (c == 10) w.WriteEvent(sim.time(), "drag", "obstacle 1 to (0.1, 0, 0.3)");
  }
  w.Close();
  return path;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Recording, RoundTripsEveryCycle) {
  const std::string path = Record(0.5, ::testing::TempDir() + "/a.trec");
  const Recording rec = LoadRecording(path);
  EXPECT_FALSE(rec.truncated);
  EXPECT_EQ(rec.header.robot, "paper-sim");
  EXPECT_EQ(rec.header.scenario, "a1-moving-obstacles");
  EXPECT_EQ(rec.header.dof, 15);
  ASSERT_EQ(rec.cycles.size(), 500u);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_EQ(rec.events[0].kind, "drag");
  EXPECT_EQ(rec.cycles[0].obstacles.size(), 2u);
  EXPECT_NEAR(rec.cycles[499].time, 0.499, 1e-12);
  // The header carries the scenario as a loadable file.
  const std::string yaml = ::testing::TempDir() + "/from_rec.yaml";
  std::ofstream(yaml) << rec.header.scenario_yaml;
  EXPECT_EQ(LoadScenario(yaml).name, "a1-moving-obstacles");
}

TEST(Recording, TruncatedFileReadsUpToItsLastWholeCycle) {
  const std::string path = Record(0.2, ::testing::TempDir() + "/b.trec");
  const std::string bytes = Slurp(path);
  const Recording full = LoadRecording(path);
  for (size_t cut : {bytes.size() - 1, bytes.size() - 7, bytes.size() / 2}) {
    const std::string cut_path = ::testing::TempDir() + "/cut.trec";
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
  const std::string foreign = ::testing::TempDir() + "/foreign.trec";
  std::ofstream(foreign) << "name: not a recording\n";
  EXPECT_THROW(LoadRecording(foreign), ConfigError);
  EXPECT_THROW(LoadRecording(::testing::TempDir() + "/does-not-exist.trec"), ConfigError);
  const std::string path = Record(0.1, ::testing::TempDir() + "/c.trec");
  std::string bytes = Slurp(path);
  bytes[bytes.size() / 2] ^= 0x5A;  // flip bits in the middle of a record
  const std::string bad = ::testing::TempDir() + "/flipped.trec";
  std::ofstream(bad, std::ios::binary) << bytes;
  try {
    LoadRecording(bad);
    FAIL() << "corrupt record accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

TEST(Recording, SameScenarioAndSeedGiveBitIdenticalFiles) {
  const std::string a = Record(1.0, ::testing::TempDir() + "/d1.trec");
  const std::string b = Record(1.0, ::testing::TempDir() + "/d2.trec");
  EXPECT_EQ(Slurp(a), Slurp(b));
}

TEST(Crc32, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const unsigned char*>(s), 9), 0xCBF43926u);
}

}  // namespace
}  // namespace tendril
