// The command line as a user runs it: exit codes, JSON keys, error messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/e2e/tendril_process.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

using cli_testing::Result;

// Runs the tendril binary with `args`; stderr is folded into the output.
Result Tendril(const std::string& args) { return cli_testing::RunTendril(args); }

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(Tendril("--version").code, 0);
  for (const char* sub : {"fk", "run"}) {
    const Result r = Tendril(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos);
  }
}

// `bench --wake-latency S` (docs/ARCHITECTURE.md, Threads: the machine's share): durations that
// cannot be run are refused with exit 2; a short run reports the loop's wakes, whatever the
// host's latency (no timing is asserted).
TEST(Cli, BenchWakeLatency) {
  for (const char* bad : {"0", "-1", "1e12", "nan", "x"}) {
    const Result r = Tendril(std::string("bench --wake-latency ") + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
  }
  EXPECT_NE(Tendril("bench --wake-latency 1e12").out.find("0.1 to 3600 seconds"),
            std::string::npos);
  const Result r = Tendril("bench --wake-latency 0.3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"period_error_p99_us\"", "\"late_max_us\"", "\"realtime\"", "\"wakes_over_2ms_late\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  }
  // About 300 wakes of 1 ms; a host that stalls for most of the run still wakes some.
  const size_t at = r.out.find("\"loops\": ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const long long loops = std::stoll(r.out.substr(at + 9));
  EXPECT_GT(loops, 30) << r.out;
  EXPECT_LE(loops, 301) << r.out;
}

TEST(Cli, FkPrintsTheStraightArm) {
  const Result r = Tendril("fk --robot paper-sim");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"segments\"", "\"tip\"", "\"segment_ends\"", "\"jacobian_tip\"",
                          "\"tendon_radius_m\": 0.0134"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
  EXPECT_NE(r.out.find("\"tip\": [0,0,0.36]"), std::string::npos) << r.out;
}

TEST(Cli, FkRejectsBadQ) {
  Result r = Tendril("fk --robot paper-sim --q 1,2,3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("15 actuators"), std::string::npos) << r.out;
  r = Tendril("fk --robot paper-sim --q 0,0,0,0,0,0,nan,0.12,0.12,0.12,0.12,0.12,0.12,0.12,0.12");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("not a finite number"), std::string::npos) << r.out;
  EXPECT_EQ(Tendril("fk --robot nowhere").code, 2);
  EXPECT_EQ(Tendril("fk --bogus").code, 2);
}

TEST(Cli, RunPrintsTheSummaryKeys) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string csv = tmp_dir.File("run.csv");
  const Result r = Tendril("run --scenario a1-moving-obstacles --duration 1 --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"scenario", "planner", "cycles", "min_clearance_m", "collisions", "final_tip_error_m",
        "max_tip_error_m", "max_tendon_strain", "limit_violations", "tendon_jerk_rms",
        "base_travel_m", "cycle_time_us", "median", "p99", "max", "min_backbone_distance_m",
        "local_minimum_events"}) {
    EXPECT_NE(r.out.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
  EXPECT_NE(r.out.find("\"cycles\": 1000"), std::string::npos);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time,base_x", 0), 0u);
  EXPECT_NE(header.find("obs2_body_m"), std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 1000);
}

TEST(Cli, RunRefusesBadInputWithExitCodeTwo) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string path = tmp_dir.File("broken.yaml");
  std::ofstream(path) << "name: x\nrobot: paper-sim\ntarget: {at_tip: true}\nsim: {dt: -1}\n";
  Result r = Tendril("run --scenario " + path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("broken.yaml:4:"), std::string::npos) << r.out;
  r = Tendril("run --scenario a1-moving-obstacles --planner magic");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Tendril("run").code, 2);
}

}  // namespace
}  // namespace tendril
