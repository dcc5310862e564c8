// `tendril run --record F` onto a file that cannot grow (a file size limit stands in for a full
// disk): the run goes on to its end, says at once what F holds, and exits 4
// (docs/CONVENTIONS.md, Recordings: failures; core/base/exit_codes.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "core/base/exit_codes.h"
#include "core/record/recording.h"
#include "tests/e2e/tendril_process.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

using cli_testing::Result;
using cli_testing::RunTendril;

TEST(CliRecordFailure, FullDiskIsToldAtOnceAndExitsFour) {
  testing_support::TempDir dir("cli-record-failure");
  const std::string path = dir.File("a1.trec");
  // /bin/sh: SIGXFSZ ignored (so a write past the limit fails with EFBIG instead of killing the
  // process) and a file size limit of 400 blocks (400 KiB with dash): about 1,000 of 20,000 cycles.
  const Result r = RunTendril("run --scenario a1-moving-obstacles --record " + path,
                              "trap '' XFSZ; ulimit -f 400; exec ");
  EXPECT_EQ(r.code, kExitRecordingFailed) << r.out;
  const std::regex told("recording " + path + ": File too large after ([0-9]+) cycles \\(" + path +
                        " holds cycles 0-([0-9]+)\\)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, told)) << r.out;
  const long long last = std::stoll(m[2]);
  EXPECT_GT(last, 100);
  EXPECT_LT(last, 19999);
  // The run went on to its end: the summary counts every cycle.
  EXPECT_NE(r.out.find("\"cycles\": 20000"), std::string::npos) << r.out;
  // F reads back whole, with exactly the cycles the message names.
  const Recording rec = LoadRecording(path);
  EXPECT_FALSE(rec.truncated);
  EXPECT_EQ(static_cast<long long>(rec.cycles.size()), last + 1);
}

}  // namespace
}  // namespace tendril
