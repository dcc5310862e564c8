// `guide: global` works alone (docs/CONVENTIONS.md, Scenario and robot files: the guide's
// companions): it brings the limit field in the null space and escape none unless the file
// sets them, refuses escape by circulation, and reaches as many reach tasks at Table I's mu as
// at 0.25.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "core/base/config_error.h"
#include "core/loop/reach_run.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

const char* kHead = "name: t\nrobot: paper-sim\nsim: {duration: 1}\ntarget: {at_tip: true}\n";

PlannerParams Load(const std::string& planner) {
  return LoadScenarioFromYaml(std::string(kHead) + planner, "t.yaml").planner;
}

TEST(GuideCompanions, TheGuideKeyAloneBringsItsCompanionsInEveryPreset) {
  for (const char* preset : {"", "preset: paper, ", "preset: arm, "}) {
    const PlannerParams p = Load(std::string("planner: {") + preset + "guide: global}\n");
    EXPECT_EQ(p.guide, GuideMode::kGlobal) << preset;
    EXPECT_EQ(p.limit_nullspace_below, 0.8) << preset;
    EXPECT_EQ(p.escape, EscapeMode::kNone) << preset;
  }
  // What the file sets stays.
  const PlannerParams set = Load("planner: {guide: global, limit_nullspace_below: 0.5}\n");
  EXPECT_EQ(set.limit_nullspace_below, 0.5);
  // Without the guide nothing changes: the arm preset circulates, the paper's does not.
  EXPECT_EQ(Load("planner: {method: pf}\n").escape, EscapeMode::kCirculate);
  EXPECT_EQ(Load("planner: {preset: paper}\n").limit_nullspace_below, 0.0);
}

TEST(GuideCompanions, EscapeByCirculationWithTheGuideIsRefusedNamingBothKeys) {
  try {
    Load("planner: {guide: global,\n          escape: circulate}\n");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("t.yaml:5:", 0), 0u) << what;
    EXPECT_NE(what.find("'guide: global'"), std::string::npos) << what;
    EXPECT_NE(what.find("'escape: circulate'"), std::string::npos) << what;
  }
}

// Reach tasks 1..N of seed 1 (`tendril bench --reach N`), guided, at mu.
int ReachedAtMu(double mu, int tasks) {
  int reached = 0;
  const Scenario base = ReachBaseScenario();
  for (int k = 1; k <= tasks; ++k) {
    const std::uint64_t seed = 1000000 + k;
    Scenario sc =
        ReachTaskScenario(base, GenerateReachTask(base.robot, base.planner, base.initial_q, seed));
    SetReachMode(ReachMode::kGuided, &sc.planner);
    sc.planner.mu = mu;
    const ReachOutcome o = RunReach(sc);
    reached += o.reached;
    if (!o.reached) {
      std::printf("mu %g: task %d missed, %.1f mm (plans %d, failures %d%s%s)\n", mu, k,
                  1e3 * o.final_error, o.plans, o.failures, o.guide_message.empty() ? "" : ": ",
                  o.guide_message.c_str());
    }
  }
  return reached;
}

TEST(GuideCompanions, TheGuidedModeReachesAsManyTasksAtTableIsMuAsAtAQuarter) {
  const char* n = std::getenv("TENDRIL_GUIDE_MU_TASKS");  // measuring: more tasks
  const int tasks = n ? std::atoi(n) : 12;
  const int quarter = ReachedAtMu(0.25, tasks);
  const int table1 = ReachedAtMu(2.5, tasks);
  std::printf("reached of %d: mu 0.25 %d, mu 2.5 %d\n", tasks, quarter, table1);
  EXPECT_GE(table1, quarter);
}

}  // namespace
}  // namespace tendril
