// The command line as a user runs it: exit codes, JSON keys, error messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/e2e/tendril_process.h"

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
  const std::string csv = ::testing::TempDir() + "/run.csv";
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
  const std::string path = ::testing::TempDir() + "/broken.yaml";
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
