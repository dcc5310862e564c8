// Runs say when they miss (docs/CONVENTIONS.md, Command line: run summary): `target_reached`,
// the miss reason and the stderr warning, null where a quantity does not exist, on a user's own
// two-segment arm with the default planner.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/e2e/tendril_process.h"

namespace tendril {
namespace {

using cli_testing::Result;

std::string TempDir() { return cli_testing::MakeTempDir("cli_reach"); }

// A 2-segment arm (80 and 60 mm) on a fixed base and a scenario on it with `target` and
// `extra` lines, the planner block left to the defaults.
std::string Scenario(const std::string& dir, const std::string& name, const std::string& target,
                     const std::string& extra = "") {
  std::ofstream(dir + "/arm2.yaml")
      << "name: arm2\nsegments:\n  - {length: 0.08}\n  - {length: 0.06}\nbase: {locked: all}\n";
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\nrobot: arm2.yaml\nplanner: {method: pf}\n"
                      << "sim: {duration: 10}\ntarget: " << target << "\n"
                      << extra;
  return path;
}

TEST(CliReach, AReachableTargetIsReachedWithTheDefaultsAndSaysSo) {
  const std::string dir = TempDir();
  const Result r = cli_testing::RunTendril("run --scenario " +
                                           Scenario(dir, "near", "{position: [0.03, 0.01, 0.12]}"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"target_reached\": true"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"min_clearance_m\": null"), std::string::npos) << r.out;
}

TEST(CliReach, AMissIsFalseWithItsReasonAndOneWarningLineButExitsZero) {
  const std::string dir = TempDir();
  const Result far = cli_testing::RunTendril("run --scenario " +
                                             Scenario(dir, "far", "{position: [0.0, 0.3, 0.4]}"));
  ASSERT_EQ(far.code, 0) << far.out;
  EXPECT_NE(far.out.find("\"target_reached\": false"), std::string::npos) << far.out;
  EXPECT_NE(far.out.find("tendril run: warning: target not reached"), std::string::npos) << far.out;
  EXPECT_NE(far.out.find("out of reach: the target is 500.0 mm from the fixed base"),
            std::string::npos)
      << far.out;
  // The paper's Table I on the same arm holds the tip off a reachable target (eq. 15).
  std::string paper = Scenario(dir, "paper", "{position: [0.03, 0.01, 0.12]}");
  {
    std::ifstream in(paper);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("{method: pf}"), 12, "{preset: paper}");
    std::ofstream(paper) << text;
  }
  const Result held = cli_testing::RunTendril("run --scenario " + paper);
  EXPECT_NE(held.out.find("\"target_reached\": false"), std::string::npos) << held.out;
  EXPECT_NE(held.out.find("\"miss_reason\": \"limit field:"), std::string::npos) << held.out;
}

TEST(CliReach, AMovingTargetHasNoVerdictAndAnEmptyPointSetNoClearance) {
  const std::string dir = TempDir();
  const Result r = cli_testing::RunTendril(
      "run --duration 2 --scenario " +
      Scenario(dir, "moving", "{position: [0.03, 0.01, 0.12], velocity: [0.001, 0, 0]}",
               "obstacles:\n  - {points: [], radius: 0.01}\n"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"target_reached\": null"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"min_clearance_m\": null"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"min_backbone_distance_m\": null"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("1e+09"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace tendril
