// `--set KEY=VALUE` through the real binary (docs/USER_GUIDE.md, Quick sweeps): on run, bench,
// screenshot and gui, repeatable, validated as the file's keys are, errors naming the --set,
// exit 2.
#include <gtest/gtest.h>

#include "tests/e2e/tendril_process.h"

namespace tendril {
namespace {

using cli_testing::Result;
using cli_testing::RunTendril;

TEST(CliSet, RunTakesEverySetInOrder) {
  const Result r = RunTendril(
      "run --scenario a1-moving-obstacles --set sim.duration=5 --set planner.method=hardlimit "
      "--set sim.duration=0.25");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"cycles\": 250,"), std::string::npos) << r.out;  // the later one won
  EXPECT_NE(r.out.find("\"planner\": \"hardlimit\""), std::string::npos) << r.out;
}

TEST(CliSet, ASetChangesTheRun) {
  // The target 2 cm off the start's tip: a tenth of the attraction gain is 2 s behind.
  const std::string base =
      "run --scenario a1-moving-obstacles --set sim.duration=2 --set 'target.at_tip=false' "
      "--set 'target.position=[0.045, 0.012, 0.3587]'";
  const Result with = RunTendril(base + " --set planner.k=0.5");
  ASSERT_EQ(with.code, 0) << with.out;
  const Result plain = RunTendril(base);
  ASSERT_EQ(plain.code, 0) << plain.out;
  auto field = [](const std::string& out, const std::string& key) {
    const size_t at = out.find("\"" + key + "\": ");
    return at == std::string::npos ? std::string("?") : out.substr(at, out.find(',', at) - at);
  };
  auto number = [&field](const std::string& out) {
    const std::string f = field(out, "final_tip_error_m");
    return f == "?" ? -1.0 : std::stod(f.substr(f.find(':') + 1));
  };
  EXPECT_GT(number(plain.out), 0);
  EXPECT_GT(number(with.out), 2 * number(plain.out)) << with.out << plain.out;
}

TEST(CliSet, BadSetsExitTwoNamingTheSet) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"run --scenario a1-moving-obstacles --set planner.sigma=-1",
       "tendril run: --set planner.sigma=-1: 'sigma' must be >= 0, got -1"},
      {"run --scenario a1-moving-obstacles --set planner.sigmaa=1",
       "tendril run: --set planner.sigmaa=1: unknown key 'sigmaa' in planner: did you mean "
       "'sigma'?"},
      {"run --scenario a1-moving-obstacles --set sim.duration",
       "tendril run: --set sim.duration: expected KEY=VALUE"},
      {"bench --scenario a1-moving-obstacles --set sim.dt=1",
       "--set sim.dt=1: 'dt' must be in (0, 0.1] s"},
      {"screenshot --scenario a1-moving-obstacles --out x.png --set obstacles.1.radius=-1",
       "--set obstacles.1.radius=-1: obstacle 'radius' must be >= 0"},
      {"screenshot --out x.png --set sim.duration=1",
       "--set sets scenario keys: it needs "
       "--scenario"},
      {"gui --scenario a1-moving-obstacles --set planner.psp_per_segment=99",
       "tendril gui: --set planner.psp_per_segment=99: 'psp_per_segment' must be in 1..10"},
  };
  for (const Case& c : cases) {
    const Result r = RunTendril(c.args, "env -u DISPLAY ");
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(CliSet, BenchAndScreenshotUseTheSetScenario) {
  // The screenshot's time is checked against the duration the --set gave.
  Result r =
      RunTendril("screenshot --scenario a1-moving-obstacles --set sim.duration=2 --time 3 --out " +
                     ::testing::TempDir() + "/never.png",
                 "env -u DISPLAY ");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("duration [0, 2"), std::string::npos) << r.out;
  r = RunTendril(
      "bench --scenario a1-moving-obstacles --set sim.duration=0.5 --cycles 100 "
      "--repeats 1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"scenario\": \"a1-moving-obstacles\""), std::string::npos) << r.out;
}

}  // namespace
}  // namespace tendril
