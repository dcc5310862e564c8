// `tendril bench --reach` as a user runs it (docs/CONVENTIONS.md, Global guide: reach
// benchmark): argument errors exit 2 with a message, a shard writes its JSON lines, and the
// merge of the shards prints their table.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/e2e/tendril_process.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

using cli_testing::Result;

Result Tendril(const std::string& args) { return cli_testing::RunTendril(args); }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliBenchReach, BadArgumentsExitTwoWithAMessage) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  struct Case {
    const char* args;
    const char* message;
  } cases[] = {
      {"bench --reach 0", "--reach must be in 1..1000000"},
      {"bench --reach 3 --shard 3/2", "--shard must be I/K"},
      {"bench --reach 3 --shard 0/2", "--shard must be I/K"},
      {"bench --reach 3 --shard 1/", "--shard must be I/K"},
      {"bench --reach 3 --shard x", "--shard must be I/K"},
      {"bench --reach 3 --seed -1", "--seed must be >= 0"},
      {"bench --shard 1/2", "--shard, --task, --mode and --save-scenario belong to --reach N"},
      {"bench --task 2", "--shard, --task, --mode and --save-scenario belong to --reach N"},
      {"bench --reach 3 --task 4", "--task must be in 1..3, got 4"},
      {"bench --reach 3 --task 2 --shard 1/2", "--task and --shard exclude each other"},
      {"bench --reach 3 --save-scenario x.yaml", "--save-scenario needs --task K"},
      {"bench --reach 3 --mode fast", "--mode must be one of pf-paper"},
      {"bench --reach 3 --json /nonexistent-dir/x.jsonl", "cannot write"},
      {"bench --reach-merge /nonexistent-file", "cannot read"},
  };
  for (const Case& c : cases) {
    const Result r = Tendril(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
  const std::string bad = tmp_dir.File("bad.jsonl");
  std::ofstream(bad) << "{\"task\":1,\"mode\":\"pf-paper\"}\n";
  const Result r = Tendril("bench --reach-merge " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.jsonl:1: missing or bad \"reached\""), std::string::npos) << r.out;
}

TEST(CliBenchReach, AShardWritesItsTasksAndMergesWithOthersIntoOneTable) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string a = tmp_dir.File("reach1.jsonl");
  const Result s1 = Tendril("bench --reach 3 --seed 7 --shard 1/2 --json " + a);
  ASSERT_EQ(s1.code, 0) << s1.out;
  // Shard 1/2 of 3 tasks is task 2 alone (k % 2 == 0): one line per mode.
  EXPECT_NE(s1.out.find("task 2 (1/1 of shard 1/2)"), std::string::npos) << s1.out;
  EXPECT_NE(s1.out.find("| guided-wholebody | "), std::string::npos) << s1.out;
  const std::string la = Read(a);
  EXPECT_EQ(std::count(la.begin(), la.end(), '\n'), 6) << la;
  EXPECT_NE(la.find("{\"task\":2,\"mode\":\"pf-paper\""), std::string::npos) << la;
  EXPECT_NE(la.find("{\"task\":2,\"mode\":\"guided-wholebody\""), std::string::npos) << la;
  EXPECT_EQ(la.find("\"task\":1,"), std::string::npos) << la;
  // Shard 2/2 as another machine would have written it (two tasks of one mode).
  const std::string b = tmp_dir.File("reach2.jsonl");
  std::ofstream(b) << "{\"task\":1,\"mode\":\"hardlimit\",\"reached\":true,\"contact\":false,"
                      "\"final_error_mm\":1.5,\"time_to_reach_s\":2,\"plan_ms\":[]}\n"
                      "{\"task\":3,\"mode\":\"hardlimit\",\"reached\":false,\"contact\":true,"
                      "\"final_error_mm\":40,\"time_to_reach_s\":-1,\"plan_ms\":[]}\n";
  const Result merged = Tendril("bench --reach-merge " + a + " " + b);
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_NE(merged.out.find("8 task runs from 2 files"), std::string::npos) << merged.out;
  EXPECT_NE(merged.out.find("| guided-wholebody | "), std::string::npos) << merged.out;
  // hardlimit: this shard's task 2 and the other's 1 and 3.
  EXPECT_NE(merged.out.find("| hardlimit | "), std::string::npos) << merged.out;
  const size_t row = merged.out.find("| hardlimit | ");
  EXPECT_NE(merged.out.find(" / 3 | ", row), std::string::npos) << merged.out;
}

// One task of one mode, to study it: its outcome on stderr, and as a scenario that `run` runs
// again to the same final error.
TEST(CliBenchReach, OneTaskRunsAloneAndIsSavedAsAScenario) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string f = tmp_dir.File("reach_task.yaml");
  const Result r = Tendril(
      "bench --reach 3 --seed 7 --task 2 --mode guided-wholebody --json - "
      "--save-scenario " +
      f);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("task 2 guided-wholebody: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("{\"task\":2,\"mode\":\"guided-wholebody\""), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"mode\":\"pf-paper\""), std::string::npos) << r.out;
  const size_t at = r.out.find("\"final_error_mm\":");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double bench_mm = std::stod(r.out.substr(at + 17));
  const Result run = Tendril("run --scenario " + f);
  ASSERT_EQ(run.code, 0) << run.out;
  const size_t e = run.out.find("\"final_tip_error_m\": ");
  ASSERT_NE(e, std::string::npos) << run.out;
  EXPECT_NEAR(std::stod(run.out.substr(e + 21)) * 1e3, bench_mm, 1e-6) << run.out;
}

}  // namespace
}  // namespace tendril
