// Recordings that fail loudly (docs/CONVENTIONS.md, Recordings: failures): a file size limit
// (RLIMIT_FSIZE, SIGXFSZ ignored, in a child process) stands in for a full disk; the writer
// cuts the file back to its last whole record, says why and how many cycles it holds, and the
// run goes on. A folder removed under a recording is found at the next flush.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/record/block_codec.h"
#include "core/record/recording.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

struct ChildResult {
  int failed = -1;
  long long cycles_run = 0, cycles_in_file = 0;
  char reason[200] = "";
  char message[400] = "";
};

// Records a1-moving-obstacles for `cycles` cycles under a file size limit of `limit_bytes`, in a
// child process (the limit is the process's); ring_bytes > 0: through the background writer.
ChildResult RecordUnderSizeLimit(const std::string& path, long long limit_bytes, long long cycles,
                                 size_t ring_bytes, RecordingFormat format) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{static_cast<rlim_t>(limit_bytes), static_cast<rlim_t>(limit_bytes)};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    ChildResult r;
    Scenario sc = LoadScenario("a1-moving-obstacles");
    Simulation sim(sc);
    if (!sim.Start(nullptr)) ::_exit(2);
    RecordingWriter w;
    std::string error;
    if (!w.Open(path, sim, &error, format)) ::_exit(3);
    if (ring_bytes > 0) w.StartBackgroundWrites(ring_bytes, 0.002);
    for (long long c = 0; c < cycles; ++c) {
      sim.Step();
      w.WriteCycle(sim);
      r.cycles_run = c + 1;
    }
    w.Close();
    r.failed = w.failed() ? 1 : 0;
    r.cycles_in_file = w.cycles_in_file();
    std::snprintf(r.reason, sizeof r.reason, "%s", w.failure().c_str());
    std::snprintf(r.message, sizeof r.message, "%s",
                  DescribeRecordingFailure(w.sink(), r.cycles_run).c_str());
    if (::write(fds[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) ::_exit(4);
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildResult r;
  EXPECT_EQ(::read(fds[0], &r, sizeof r), static_cast<ssize_t>(sizeof r));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  return r;
}

// Compressed (version 3), the file ends at its last whole block: a smaller limit for as many
// cycles.
void ExpectCutAtTheLastWholeRecord(size_t ring_bytes,
                                   RecordingFormat format = RecordingFormat::kUncompressed) {
  testing_support::TempDir dir("recording-failure");
  const std::string path = dir.File("full.trec");
  const long long limit = format == RecordingFormat::kCompressed ? 12 * 1024 : 200 * 1024;
  const ChildResult r = RecordUnderSizeLimit(path, limit, 3000, ring_bytes, format);
  ASSERT_EQ(r.failed, 1) << "a recording past the file size limit did not fail";
  EXPECT_EQ(r.cycles_run, 3000) << "the run stopped with its recording";
  EXPECT_STREQ(r.reason, std::strerror(EFBIG));
  // Every whole record reads back, and nothing after them: no truncated tail, and exactly the
  // cycles the writer said.
  const Recording rec = LoadRecording(path);
  EXPECT_FALSE(rec.truncated) << rec.warning;
  EXPECT_EQ(static_cast<long long>(rec.cycles.size()), r.cycles_in_file);
  EXPECT_GT(r.cycles_in_file, 100);
  if (format == RecordingFormat::kCompressed) {
    EXPECT_EQ(r.cycles_in_file % record::kBlockCycles, 0) << "not at a block's end";
  }
  EXPECT_LT(r.cycles_in_file, 3000);
  EXPECT_LE(static_cast<long long>(std::filesystem::file_size(path)), limit);
  // Each cycle is the one of its index: none lost or doubled before the cut.
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    ASSERT_NEAR(rec.cycles[i].time, static_cast<double>(i) * rec.header.dt, 1e-9) << i;
  }
  const std::string want = "recording " + path + ": " + std::strerror(EFBIG) + " after 3000 " +
                           "cycles (" + path + " holds cycles 0-" +
                           std::to_string(r.cycles_in_file - 1) + ")";
  EXPECT_EQ(std::string(r.message), want);
}

TEST(RecordingFailure, FileSizeLimitCutsAtTheLastWholeRecord) { ExpectCutAtTheLastWholeRecord(0); }

TEST(RecordingFailure, FileSizeLimitCutsAtTheLastWholeRecordBackgroundWrites) {
  ExpectCutAtTheLastWholeRecord(1 << 20);
}

TEST(RecordingFailure, FileSizeLimitCutsAtTheLastWholeBlock) {
  ExpectCutAtTheLastWholeRecord(0, RecordingFormat::kCompressed);
}

TEST(RecordingFailure, FileSizeLimitCutsAtTheLastWholeBlockBackgroundWrites) {
  ExpectCutAtTheLastWholeRecord(1 << 20, RecordingFormat::kCompressed);
}

TEST(RecordingFailure, HeaderThatDoesNotFitFailsOpen) {
  testing_support::TempDir dir("recording-failure");
  const std::string path = dir.File("tiny.trec");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64, 64};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    Simulation sim(LoadScenario("a1-moving-obstacles"));
    RecordingWriter w;
    std::string error;
    const char ok = w.Open(path, sim, &error) ? 1 : 0;
    char msg[256] = "";
    std::snprintf(msg, sizeof msg, "%c%s", ok ? '1' : '0', error.c_str());
    if (::write(fds[1], msg, sizeof msg) != static_cast<ssize_t>(sizeof msg)) ::_exit(4);
    ::_exit(0);
  }
  ::close(fds[1]);
  char msg[256] = "";
  ASSERT_EQ(::read(fds[0], msg, sizeof msg), static_cast<ssize_t>(sizeof msg));
  ::close(fds[0]);
  ::waitpid(pid, nullptr, 0);
  EXPECT_EQ(msg[0], '0') << "the header did not fit, yet Open succeeded";
  EXPECT_NE(std::string(msg + 1).find("cannot write the recording's header"), std::string::npos)
      << msg + 1;
}

TEST(RecordingFailure, RemovedFolderIsFoundAtTheNextFlush) {
  testing_support::TempDir dir("recording-failure");
  const std::string sub = dir.File("gone");
  std::filesystem::create_directories(sub);
  const std::string path = sub + "/r.trec";
  Simulation sim(LoadScenario("a1-moving-obstacles"));
  ASSERT_TRUE(sim.Start(nullptr));
  RecordingWriter w;
  std::string error;
  ASSERT_TRUE(w.Open(path, sim, &error)) << error;
  for (int c = 0; c < 150; ++c) {
    sim.Step();
    w.WriteCycle(sim);
  }
  std::filesystem::remove_all(sub);
  for (int c = 0; c < 100; ++c) {
    sim.Step();
    w.WriteCycle(sim);
  }
  EXPECT_TRUE(w.failed());
  EXPECT_NE(w.failure().find("deleted"), std::string::npos) << w.failure();
  w.Close();
}

}  // namespace
}  // namespace tendril
