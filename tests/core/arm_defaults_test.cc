// The planner's defaults reach on arms of any size (docs/CONVENTIONS.md, Scenario and robot
// files: presets): a fixed-seed sample of random reachable static targets on random arms of
// 1-5 segments of 50-250 mm, each run with the arm preset and no tuned key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "core/base/config_error.h"
#include "core/loop/arm_reach.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

TEST(ArmDefaults, RandomReachableTargetsOnArmsOfOneToFiveSegmentsAreReached) {
  constexpr int kPerSize = 8;
  int reached = 0, total = 0;
  for (int segments = 1; segments <= 5; ++segments) {
    for (int k = 1; k <= kPerSize; ++k) {
      const Scenario sc = ArmReachScenario(segments, 7000 + k);
      const ReachOutcome o = RunReach(sc);
      ++total;
      reached += o.reached;
      if (!o.reached) {
        std::printf("missed: %s, final error %.1f mm\n", sc.name.c_str(), 1e3 * o.final_error);
      }
    }
  }
  // >= 95 % within 5 mm (kReachTolerance).
  EXPECT_GE(reached * 100, 95 * total) << reached << " of " << total << " reached";
}

// The paper's Table I on the same tasks holds the tip off the target (eq. 15's equilibrium):
// the sample tells the two apart, so the test above measures the defaults.
TEST(ArmDefaults, TheTableIParametersMissMostOfTheSameTargets) {
  ArmReachOptions paper;
  paper.preset = PlannerPreset::kPaper;
  int reached = 0, total = 0;
  for (int segments = 1; segments <= 5; ++segments) {
    for (int k = 1; k <= 2; ++k) {
      reached += RunReach(ArmReachScenario(segments, 7000 + k, paper)).reached;
      ++total;
    }
  }
  EXPECT_LT(reached * 2, total) << reached << " of " << total;
}

// A scenario file without a planner block, or naming only the method, gets the arm preset;
// `preset: paper` gives Table I exactly.
TEST(ArmDefaults, AFileWithoutPlannerKeysGetsTheArmPresetAndPresetPaperTheTable) {
  const std::string head =
      "name: t\nrobot: paper-sim\nsim: {duration: 1}\ntarget: {at_tip: true}\n";
  const RobotModel robot = LoadRobotModel("paper-sim");
  const PlannerParams arm = PresetParams(PlannerPreset::kArm, robot);
  for (const std::string planner : {"", "planner: {method: pf}\n"}) {
    const Scenario sc = LoadScenarioFromYaml(head + planner, "t.yaml");
    EXPECT_EQ(PlannerParamsToYaml(sc.planner), PlannerParamsToYaml(arm)) << planner;
  }
  EXPECT_EQ(arm.mu, 0.25);
  EXPECT_EQ(arm.limit_nullspace_below, 0.8);
  const Scenario paper = LoadScenarioFromYaml(head + "planner: {preset: paper}\n", "t.yaml");
  EXPECT_EQ(PlannerParamsToYaml(paper.planner), PlannerParamsToYaml(PlannerParams{}));
  try {
    LoadScenarioFromYaml(head + "planner: {preset: table1}\n", "t.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "t.yaml:5: 'preset' must be arm or paper, got 'table1'");
  }
}

// sigma scales with (zeta L)^2, so the limit field's gain 2 sigma / (zeta L)^2 of eq. 11 on the
// stiffest segment is Table I's on every arm.
TEST(ArmDefaults, TheLimitGainOfTheStiffestSegmentIsTableIsOnEveryArm) {
  const double paper_gain = 2 * kPaperSigma / (kPaperStrainSpan * kPaperStrainSpan);
  for (int segments = 1; segments <= 5; ++segments) {
    const Scenario sc = ArmReachScenario(segments, 1);
    double span = 1;
    for (const SegmentSpec& s : sc.robot.segments)
      span = std::min(span, s.max_strain * s.normal_length);
    EXPECT_NEAR(2 * sc.planner.sigma / (span * span), paper_gain, 1e-9 * paper_gain);
  }
  EXPECT_EQ(PresetParams(PlannerPreset::kArm, LoadRobotModel("paper-sim")).sigma, kPaperSigma);
}

// The shipped files a recording carries keep Table I: a file written for the user names the
// preset, so reading it back gives the same parameters.
TEST(ArmDefaults, AWrittenFileReadsBackToTheSameParameters) {
  Scenario sc = LoadScenario("wholebody-demo");
  sc.planner.limit_nullspace_below = 0;  // explicit: not the guide's companion
  const Scenario back = LoadScenarioFromYaml(ScenarioToYaml(sc), "saved.yaml");
  EXPECT_EQ(PlannerParamsToYaml(back.planner), PlannerParamsToYaml(sc.planner));
  EXPECT_EQ(ScenarioToYaml(sc).find("planner: {preset: paper, "),
            ScenarioToYaml(sc).find("planner:"));
}

}  // namespace
}  // namespace tendril
