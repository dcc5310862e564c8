// Version 3 recordings (docs/CONVENTIONS.md, Recordings: blocks): the records of version 2 in
// zstd blocks. Round trip against the uncompressed file, a cut at every byte of the last
// blocks, corrupt blocks, old files, and the size against the uncompressed format.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "core/base/config_error.h"
#include "core/estimate/observer_estimator.h"
#include "core/record/block_codec.h"
#include "core/record/recording.h"
#include "tests/core/load_while_recording.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void Spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// `seconds` of `sc` into `path`, with a drag event, a parameter change and (when `load` is
// set) a load of e-prototype-line half way, as the worker writes them.
std::string Record(const Scenario& sc, double seconds, const std::string& path,
                   RecordingFormat format, bool load = false) {
  auto sim = std::make_unique<Simulation>(sc);
  if (sc.sim.estimate == EstimateMode::kObserver) {
    sim->SetEstimator(MakeStateEstimator(sc.sim.estimate, sim->robot()));
  }
  EXPECT_TRUE(sim->Start(nullptr));
  RecordingWriter w;
  std::string error;
  EXPECT_TRUE(w.Open(path, *sim, &error, format)) << error;
  const long long cycles = static_cast<long long>(seconds / sc.sim.dt + 0.5);
  for (long long c = 0; c < cycles; ++c) {
    if (load && c == cycles / 2) testing_support::LoadWhileRecording(&sim, &w, "e-prototype-line");
    sim->Step();
    w.WriteCycle(*sim);
    if (c == 10) w.WriteEvent(sim->time(), EventKind::kDrag, "obstacle 1 to (0.1, 0, 0.3)");
    if (c == 40) w.WriteParams(sim->time(), sim->params());
  }
  w.Close();
  EXPECT_FALSE(w.failed()) << w.failure();
  return path;
}

size_t HeaderEnd(const std::string& bytes) {
  unsigned hlen = 0;
  std::memcpy(&hlen, bytes.data() + 12, 4);
  return 16 + hlen;
}

struct Block {
  size_t begin, end;  // in the file
  unsigned cycles;
};

// The blocks of a well-formed version 3 file, by their headers.
std::vector<Block> Blocks(const std::string& bytes) {
  std::vector<Block> blocks;
  for (size_t i = HeaderEnd(bytes); i + record::kBlockHeaderBytes <= bytes.size();) {
    unsigned z = 0, cycles = 0;
    std::memcpy(&z, bytes.data() + i + 4, 4);
    std::memcpy(&cycles, bytes.data() + i + 12, 4);
    blocks.push_back({i, i + record::kBlockHeaderBytes + z, cycles});
    i = blocks.back().end;
  }
  return blocks;
}

// The records of a version 3 file, decoded block by block and joined.
std::string DecodedRecords(const std::string& bytes) {
  record::BlockDecoder decoder;
  std::string out;
  for (const Block& b : Blocks(bytes)) {
    std::vector<unsigned char> raw;
    size_t size = 0;
    std::string why;
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + b.begin;
    EXPECT_EQ(decoder.Decode(p, bytes.size() - b.begin, &raw, &size, &why),
              record::BlockStatus::kOk)
        << why;
    out.append(raw.begin(), raw.end());
  }
  return out;
}

void ExpectSameCycles(const Recording& got, const Recording& want, size_t n) {
  ASSERT_GE(got.cycles.size(), n);
  ASSERT_GE(want.cycles.size(), n);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(got.cycles[i].time, want.cycles[i].time) << i;
    ASSERT_EQ(got.cycles[i].q, want.cycles[i].q) << i;
    ASSERT_EQ(got.cycles[i].qdot, want.cycles[i].qdot) << i;
    ASSERT_EQ(got.cycles[i].min_rho, want.cycles[i].min_rho) << i;
  }
}

// The compressed file holds exactly the uncompressed one's records: its decoded blocks are the
// version 2 body byte for byte, and it loads to the same recording.
TEST(RecordingBlocks, HoldTheUncompressedRecordsByteForByte) {
  testing_support::TempDir dir("blocks");
  const Scenario sc = LoadScenario("a1-moving-obstacles");
  const std::string plain =
      Slurp(Record(sc, 1.3, dir.File("v2.trec"), RecordingFormat::kUncompressed, true));
  const std::string z =
      Slurp(Record(sc, 1.3, dir.File("v3.trec"), RecordingFormat::kCompressed, true));
  EXPECT_EQ(HeaderEnd(z), HeaderEnd(plain));
  EXPECT_EQ(z.substr(16, HeaderEnd(z) - 16), plain.substr(16, HeaderEnd(plain) - 16));
  EXPECT_TRUE(DecodedRecords(z) == plain.substr(HeaderEnd(plain)));
  // Blocks of 250 cycles, the last one what is left at close.
  const std::vector<Block> blocks = Blocks(z);
  ASSERT_EQ(blocks.size(), 6u);
  for (size_t b = 0; b + 1 < blocks.size(); ++b) EXPECT_EQ(blocks[b].cycles, 250u);
  EXPECT_EQ(blocks.back().cycles, 50u);
  EXPECT_EQ(blocks.back().end, z.size());

  const Recording a = LoadRecording(dir.File("v3.trec"));
  const Recording b = LoadRecording(dir.File("v2.trec"));
  EXPECT_EQ(a.header.version, kRecordingVersion);
  EXPECT_EQ(b.header.version, kUncompressedRecordingVersion);
  EXPECT_FALSE(a.truncated);
  EXPECT_EQ(a.corrupt_block_at, -1);
  EXPECT_TRUE(a.warning.empty()) << a.warning;
  ASSERT_EQ(a.cycles.size(), 1300u);
  ExpectSameCycles(a, b, 1300);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].detail, b.events[i].detail);
    EXPECT_EQ(a.events[i].cycle_index, b.events[i].cycle_index);
  }
  ASSERT_EQ(a.scenarios.size(), 2u);
  EXPECT_EQ(a.scenarios[1].first_cycle, 650u);
  EXPECT_EQ(a.scenarios[1].dof, 9);
  EXPECT_EQ(a.params.size(), 1u);
}

// A guided run (a carrot every cycle, guide paths) and one planned on the backbone observer (an
// estimate every cycle): their records column by column too, and back exactly. (The guide's
// events carry its planning time, so two guided runs differ in those bytes: the values are
// compared.)
TEST(RecordingBlocks, CarrotsAndEstimatesRoundTripExactly) {
  testing_support::TempDir dir("blocks-guided");
  Scenario observed = LoadScenario("a1-moving-obstacles");
  observed.sim.estimate = EstimateMode::kObserver;
  for (const Scenario& sc : {LoadScenario("wholebody-demo"), observed}) {
    const std::string v2 = dir.File(sc.name + ".v2.trec"), v3 = dir.File(sc.name + ".v3.trec");
    const std::string plain = Slurp(Record(sc, 0.6, v2, RecordingFormat::kUncompressed));
    const std::string z = Slurp(Record(sc, 0.6, v3, RecordingFormat::kCompressed));
    const Recording a = LoadRecording(v3), b = LoadRecording(v2);
    ExpectSameCycles(a, b, 600);
    ASSERT_EQ(a.carrots.size(), b.carrots.size()) << sc.name;
    for (size_t i = 0; i < a.carrots.size(); ++i) {
      EXPECT_EQ(a.carrots[i].cycle, b.carrots[i].cycle);
      EXPECT_EQ(a.carrots[i].carrot.q, b.carrots[i].carrot.q);
      EXPECT_EQ(a.carrots[i].carrot.tip, b.carrots[i].carrot.tip);
      EXPECT_EQ(a.carrots[i].carrot.goal_tip, b.carrots[i].carrot.goal_tip);
    }
    ASSERT_EQ(a.estimates.size(), b.estimates.size()) << sc.name;
    for (size_t i = 0; i < a.estimates.size(); ++i) {
      EXPECT_EQ(a.estimates[i].q, b.estimates[i].q);
      EXPECT_EQ(a.estimates[i].innovation, b.estimates[i].innovation);
      EXPECT_EQ(a.estimates[i].sigma, b.estimates[i].sigma);
    }
    EXPECT_GE(a.carrots.size() + a.estimates.size(), 500u) << sc.name;  // most cycles
    EXPECT_EQ(a.guide_paths.size(), b.guide_paths.size()) << sc.name;
    EXPECT_LT(z.size() * 5, plain.size()) << sc.name;
  }
}

// A file cut at any byte (kill -9, a full disk) reads back to its last whole block, says so,
// and keeps every cycle of those blocks as written.
TEST(RecordingBlocks, CutAtEveryByteOfTheLastBlocksReadsToTheLastWholeBlock) {
  testing_support::TempDir dir("blocks-cut");
  Scenario sc = LoadScenario("a1-moving-obstacles");
  const std::string path = Record(sc, 0.6, dir.File("full.trec"), RecordingFormat::kCompressed);
  const std::string bytes = Slurp(path);
  const Recording full = LoadRecording(path);
  const std::vector<Block> blocks = Blocks(bytes);
  ASSERT_EQ(blocks.size(), 3u);  // 250, 250, 100 cycles
  const std::string cut_path = dir.File("cut.trec");
  // From the end of the second block (its last 512 bytes) through the header and body of the
  // last one.
  const size_t from = blocks[1].end - 512;
  size_t whole = 1, checked = 0;  // whole blocks before the cut
  for (size_t cut = from; cut < bytes.size(); ++cut) {
    if (cut == blocks[2].begin) whole = 2;
    Spit(cut_path, bytes.substr(0, cut));
    const Recording rec = LoadRecording(cut_path);
    const size_t kept = 250 * whole;
    ASSERT_EQ(rec.cycles.size(), kept) << "cut at " << cut;
    ASSERT_EQ(rec.truncated, cut != blocks[2].begin) << "cut at " << cut;
    if (rec.truncated) {
      ASSERT_NE(rec.warning.find(std::to_string(kept) + " whole cycles"), std::string::npos)
          << rec.warning;
    }
    ASSERT_EQ(rec.cycles.back().q, full.cycles[kept - 1].q) << "cut at " << cut;
    ++checked;
  }
  EXPECT_EQ(checked, bytes.size() - from);
  // Inside the first block: no cycles, still not an error.
  Spit(cut_path, bytes.substr(0, blocks[0].begin + 30));
  const Recording none = LoadRecording(cut_path);
  EXPECT_TRUE(none.truncated);
  EXPECT_TRUE(none.cycles.empty());
}

// A block that does not decode is named by its offset; the blocks before it are kept.
TEST(RecordingBlocks, CorruptBlockIsReportedWithItsOffsetAndTheCyclesBeforeItKept) {
  testing_support::TempDir dir("blocks-bad");
  const std::string path = Record(LoadScenario("a1-moving-obstacles"), 1.0, dir.File("good.trec"),
                                  RecordingFormat::kCompressed);
  const std::string bytes = Slurp(path);
  const std::vector<Block> blocks = Blocks(bytes);
  ASSERT_EQ(blocks.size(), 4u);
  const Block& bad = blocks[2];
  auto load = [&](const std::string& name, const std::string& damaged) {
    Spit(dir.File(name), damaged);
    return LoadRecording(dir.File(name));
  };
  const std::string at = "the block at byte " + std::to_string(bad.begin);
  // Its raw bytes' checksum (with the header's own checksum made to fit).
  std::string crc = bytes;
  crc[bad.begin + 16] ^= 0x01;
  const unsigned head_crc =
      Crc32(reinterpret_cast<const unsigned char*>(crc.data()) + bad.begin, 20);
  std::memcpy(&crc[bad.begin + 20], &head_crc, 4);
  const Recording a = load("crc.trec", crc);
  EXPECT_EQ(a.corrupt_block_at, static_cast<long long>(bad.begin));
  EXPECT_EQ(a.cycles.size(), 500u);
  EXPECT_FALSE(a.truncated);
  EXPECT_NE(a.warning.find(at + " fails its checksum"), std::string::npos) << a.warning;
  EXPECT_NE(a.warning.find("500 whole cycles"), std::string::npos) << a.warning;
  // Its compressed bytes, and its header.
  for (size_t off : {bad.begin + record::kBlockHeaderBytes + 40, (bad.begin + bad.end) / 2,
                     bad.end - 3, bad.begin + 2, bad.begin + 6}) {
    std::string flipped = bytes;
    flipped[off] ^= 0x5A;
    const Recording r = load("flip.trec", flipped);
    EXPECT_EQ(r.corrupt_block_at, static_cast<long long>(bad.begin)) << off;
    EXPECT_EQ(r.cycles.size(), 500u) << off;
    EXPECT_NE(r.warning.find(at), std::string::npos) << r.warning;
  }
}

// Files written before version 3 still load: one checked in (written by the version 2 writer
// before blocks existed: the fuzz corpus's seed) and one of the uncompressed writer now.
TEST(RecordingBlocks, OldFormatStillLoads) {
  const Recording old = LoadRecording(std::string(TENDRIL_SOURCE_DIR) +
                                      "/tests/fuzz/corpus/recording/a1-3-cycles.trec");
  EXPECT_EQ(old.header.version, 2u);
  EXPECT_EQ(old.header.scenario, "a1-moving-obstacles");
  EXPECT_EQ(old.cycles.size(), 3u);
  EXPECT_FALSE(old.truncated);
  testing_support::TempDir dir("blocks-old");
  const Scenario sc = LoadScenario("a1-moving-obstacles");
  const Recording v2 =
      LoadRecording(Record(sc, 0.3, dir.File("v2.trec"), RecordingFormat::kUncompressed));
  const Recording v3 =
      LoadRecording(Record(sc, 0.3, dir.File("v3.trec"), RecordingFormat::kCompressed));
  EXPECT_EQ(v2.header.version, 2u);
  ASSERT_EQ(v2.cycles.size(), 300u);
  ExpectSameCycles(v3, v2, 300);
  // The first cycles match the checked-in file's (the same scenario, planner and seed).
  for (size_t i = 0; i < old.cycles.size(); ++i) EXPECT_EQ(old.cycles[i].q, v3.cycles[i].q) << i;
}

// A GUI-like session, compressed, is at least 5 times smaller than uncompressed: the paper's
// moving spheres, and a box and a mesh moving through the arm's space (an obstacle table
// every cycle).
TEST(RecordingBlocks, AtLeastFiveTimesSmallerThanUncompressed) {
  testing_support::TempDir dir("blocks-size");
  std::ofstream(dir.File("tetra.obj"))
      << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const Scenario kinds = LoadScenarioFromYaml(
      "name: kinds\nrobot: paper-sim\nsim: {dt: 0.001, duration: 3.0}\n"
      "target: {position: [0.05, 0.02, 0.28]}\nobstacles:\n"
      "  - {center: [0.06, 0.0, 0.25], radius: 0.01, velocity: [0, 0.01, 0]}\n"
      "  - {box: {size: [0.02, 0.03, 0.04]}, pose: [0.07, 0.03, 0.2, 0, 0.4, 0.2], velocity: "
      "[-0.02, 0, 0]}\n"
      "  - {mesh: tetra.obj, scale: 0.03, pose: [-0.06, 0.02, 0.25, 0.3, 0, 0], velocity: "
      "[0.01, 0, 0.005]}\n",
      dir.File("kinds.yaml"));
  for (const Scenario& sc : {LoadScenario("a1-moving-obstacles"), kinds}) {
    const std::string v2 = dir.File(sc.name + ".v2.trec"), v3 = dir.File(sc.name + ".v3.trec");
    const double plain =
        static_cast<double>(Slurp(Record(sc, 3.0, v2, RecordingFormat::kUncompressed)).size());
    const double z =
        static_cast<double>(Slurp(Record(sc, 3.0, v3, RecordingFormat::kCompressed)).size());
    EXPECT_GE(plain / z, 5.0) << sc.name << ": " << plain << " bytes uncompressed, " << z
                              << " compressed";
    std::printf("%s, 3 s: %.0f bytes uncompressed, %.0f compressed (%.1fx)\n", sc.name.c_str(),
                plain, z, plain / z);
    if (sc.name == "kinds") {
      EXPECT_FALSE(LoadRecording(v3).tables.empty());
    }
    ExpectSameCycles(LoadRecording(v3), LoadRecording(v2), 3000);
  }
}

// Whatever the bytes of a block, a reader never crashes, never reads outside them and never
// allocates what a length alone asks for: impossible sizes are corrupt.
TEST(RecordingBlocks, ImpossibleBlockSizesAreCorruptNotAllocations) {
  testing_support::TempDir dir("blocks-size-bad");
  const std::string bytes = Slurp(Record(LoadScenario("a1-moving-obstacles"), 0.3,
                                         dir.File("ok.trec"), RecordingFormat::kCompressed));
  const Block first = Blocks(bytes)[0];
  std::string huge = bytes;
  const unsigned raw = 0xFFFFFFF0u;
  std::memcpy(&huge[first.begin + 8], &raw, 4);
  const unsigned head_crc =
      Crc32(reinterpret_cast<const unsigned char*>(huge.data()) + first.begin, 20);
  std::memcpy(&huge[first.begin + 20], &head_crc, 4);
  Spit(dir.File("huge.trec"), huge);
  const Recording r = LoadRecording(dir.File("huge.trec"));
  EXPECT_EQ(r.corrupt_block_at, static_cast<long long>(first.begin));
  EXPECT_NE(r.warning.find("impossible block size"), std::string::npos) << r.warning;
  EXPECT_TRUE(r.cycles.empty());
}

}  // namespace
}  // namespace tendril
