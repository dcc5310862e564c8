// The excitation plan and the actuator script it runs through (docs/CALIBRATION.md, An
// excitation plan): the plan's scenario moves each tendon alone, keeps every length inside the
// limits and every motor within the tendon speed, on the paper's arm and on a slow one; bad
// scripts are refused with the row and tendon named.
#include "core/calibrate/excitation_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/base/config_error.h"
#include "core/loop/simulation.h"
#include "core/model/tendon_routing.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

// Runs the plan's scenario on the model plant; per pattern label the largest |pull| of every
// tendon (from the encoders' lengths through the robot's routing), and the run's extremes.
struct PlanRun {
  std::map<std::string, VecQ> peak;  // label -> per tendon max |pull| [m]
  double max_speed = 0;              // largest commanded tendon speed [m/s]
  double max_strain = 0;
  long long limit_violations = 0;
  bool held = false;
};

PlanRun RunPlan(const Scenario& sc) {
  Simulation sim(sc);
  std::string error;
  EXPECT_TRUE(sim.Start(&error)) << error;
  PlanRun out;
  const int n = 3 * sc.robot.num_segments();
  const std::vector<TendonRoute> routes = RoutingOrDefault(sc.robot);
  VecQ pulls;
  while (sim.time() < sc.script.duration()) {
    const std::string& label = sc.script.LabelAt(sim.time());
    sim.Step();
    PullsFromLengths(sc.robot, routes, sim.reading().q, &pulls);
    auto it = out.peak.emplace(label, VecQ::Zero(n)).first;
    it->second = it->second.cwiseMax(pulls.cwiseAbs());
    out.max_speed = std::max(out.max_speed, sim.commanded_qdot().tail(n).cwiseAbs().maxCoeff());
    out.held = out.held || sim.holding();
  }
  out.max_strain = sim.metrics().max_strain;
  out.limit_violations = sim.metrics().limit_violations;
  sim.Stop();
  return out;
}

// paper-sim's plan at 4 mm and 3 s per pattern (raised for the speed limit).
ExcitationPlanOptions SmallPlanOptions() {
  ExcitationPlanOptions o;
  o.pattern_seconds = 3;
  o.amplitude = 0.004;
  return o;
}

TEST(ExcitationPlan, EachTendonMovesAloneWithinTheLimits) {
  const RobotModel robot = LoadRobotModel("paper-sim");
  const ExcitationPlan plan = MakeExcitationPlan(robot, "paper-sim", SmallPlanOptions());
  EXPECT_EQ(plan.patterns, 9 + 3 + 3 + 6);
  const Scenario sc = LoadScenarioFromYaml(plan.yaml, "plan");
  ASSERT_FALSE(sc.script.empty());
  EXPECT_NEAR(sc.script.duration(), plan.duration, 1e-9);
  const PlanRun run = RunPlan(sc);
  EXPECT_FALSE(run.held);
  for (int t = 0; t < 9; ++t) {
    const std::string label = "tendon-" + std::to_string(t + 1);
    ASSERT_TRUE(run.peak.count(label)) << label;
    const VecQ& p = run.peak.at(label);
    EXPECT_GT(p[t], 0.9 * plan.amplitude) << label << " did not move its tendon";
    for (int u = 0; u < 9; ++u) {
      if (u != t) {
        EXPECT_LT(p[u], 0.05e-3) << label << " moved tendon " << u + 1;
      }
    }
  }
  for (int s = 0; s < 3; ++s) {  // a circle moves exactly its own segment's three tendons
    const VecQ& p = run.peak.at("circle-s" + std::to_string(s + 1));
    for (int u = 0; u < 9; ++u) {
      if (u / 3 == s) {
        EXPECT_GT(p[u], 0.5 * plan.amplitude);
      } else {
        EXPECT_LT(p[u], 0.05e-3);
      }
    }
  }
  EXPECT_LE(run.max_speed, robot.limits.tendon_speed + 1e-12);
  EXPECT_EQ(run.limit_violations, 0);
  EXPECT_LT(run.max_strain, robot.segments[0].max_strain);  // |l - L| / L inside the band
}

TEST(ExcitationPlan, EachRowIsLabelledWithTheMotionThatStartsFromIt) {
  const ExcitationPlanOptions o = SmallPlanOptions();
  const ExcitationPlan plan = MakeExcitationPlan(LoadRobotModel("paper-sim"), "paper-sim", o);
  const Scenario sc = LoadScenarioFromYaml(plan.yaml, "plan");
  const std::vector<ExcitationPattern> patterns = ExcitationPatterns("train", 3, plan.amplitude);
  const int per = static_cast<int>(std::lround(plan.pattern_seconds / o.period));
  ASSERT_EQ(sc.script.pulls.size(), patterns.size() * per + 1);
  // Row p * per + k is pattern p at k / per (pulls to the writer's 1e-6 mm), and its label is
  // that of the motion from it to the next row: pattern p for k < per, the next one at k = per.
  for (size_t p = 0; p < patterns.size(); ++p) {
    for (int k = 0; k < per; ++k) {
      const size_t row = p * per + k;
      VecQ want = VecQ::Zero(9);
      patterns[p].add(static_cast<double>(k) / per, &want);
      EXPECT_LT((sc.script.pulls[row] - want).cwiseAbs().maxCoeff(), 1e-9) << row;
      EXPECT_EQ(sc.script.labels[row], patterns[p].label) << row;
      EXPECT_EQ(sc.script.LabelAt((static_cast<double>(row) + 0.5) * o.period), patterns[p].label)
          << row;
    }
  }
  EXPECT_EQ(sc.script.labels.front(), "tendon-1");  // the straight arm, tendon 1 about to move
  EXPECT_EQ(sc.script.labels.back(), "");           // the end: nothing starts from it
  EXPECT_EQ(sc.script.LabelAt(plan.duration + 0.5), "");
  EXPECT_EQ(sc.script.pulls.back().cwiseAbs().maxCoeff(), 0.0);
}

TEST(ExcitationPlan, ASlowArmGetsLongerPatternsAndTheSpeedLimitHolds) {
  RobotModel robot = LoadRobotModel("paper-sim");
  robot.limits.tendon_speed = 0.0034;  // the prototype's cap with the position window
  ExcitationPlanOptions o;
  o.amplitude = 0.004;
  o.pattern_seconds = 2;
  const ExcitationPlan plan = MakeExcitationPlan(robot, "paper-sim", o);
  // A (4 pi + pi + pi) / T <= 0.8 v: T >= 27.7 s for 4 mm at 3.4 mm/s.
  EXPECT_GE(plan.pattern_seconds, 0.004 * 6 * M_PI / (0.8 * 0.0034) - 1e-9);
  Scenario sc = LoadScenarioFromYaml(plan.yaml, "plan");
  sc.robot.limits.tendon_speed = 0.0034;
  // The script's own rate is inside the cap, so the run follows it: its lengths stay within
  // 0.3 mm of the script's at every sampled time.
  Simulation sim(sc);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  VecQ ref(sc.robot.dof());
  double worst = 0, fastest = 0;
  while (sim.time() < 60) {
    sim.Step();
    sc.script.At(sim.time(), &ref);
    worst = std::max(worst, (sim.reading().q - ref).tail(9).cwiseAbs().maxCoeff());
    fastest = std::max(fastest, sim.commanded_qdot().tail(9).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.3e-3);
  EXPECT_LE(fastest, 0.0034 + 1e-12);
}

std::string ScriptScenario(const std::string& script, const std::string& obstacles = "[]") {
  return "name: s\nrobot: paper-sim\ntarget: {at_tip: true}\nobstacles: " + obstacles + "\n" +
         script;
}

std::string LoadError(const std::string& text) {
  try {
    LoadScenarioFromYaml(text, "s.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "loaded";
}

TEST(ActuatorScript, BadScriptsAreRefusedWithTheRowAndTendon) {
  const std::string zero = "[0, 0, 0, 0, 0, 0, 0, 0, 0]";
  EXPECT_EQ(
      LoadError(ScriptScenario("script: {period: 0.1, pulls: [" + zero + ", " + zero + "]}\n")),
      "loaded");
  EXPECT_NE(LoadError(ScriptScenario("script: {period: 0.1, pulls: [" + zero + ", [0, 0, 0]]}\n"))
                .find("script row 2"),
            std::string::npos);
  // Tendon l11 pulled 40 mm: beyond its strain band.
  const std::string e = LoadError(ScriptScenario("script: {period: 0.1, pulls: [" + zero +
                                                 ", [40, 0, 0, 0, 0, 0, 0, 0, 0]]}\n"));
  EXPECT_NE(e.find("script row 2: tendon l11 would be"), std::string::npos) << e;
  EXPECT_NE(e.find("s.yaml:"), std::string::npos) << e;
  EXPECT_NE(LoadError(ScriptScenario("script: {period: 0.1, pulls: [" + zero + ", " + zero + "]}\n",
                                     "[{center: [0.05, 0, 0.3], radius: 0.01}]"))
                .find("cannot have obstacles"),
            std::string::npos);
  EXPECT_NE(LoadError(ScriptScenario("script: {period: 0, pulls: [" + zero + ", " + zero + "]}\n"))
                .find("period"),
            std::string::npos);
  EXPECT_NE(
      LoadError(ScriptScenario("script: {period: 0.1, pull: [" + zero + "]}\n")).find("pulls"),
      std::string::npos);
}

TEST(ActuatorScript, ARecordedScenarioKeepsItsScript) {
  const RobotModel robot = LoadRobotModel("paper-sim");
  ExcitationPlanOptions o;
  o.pattern_seconds = 3;
  const Scenario sc = LoadScenarioFromYaml(MakeExcitationPlan(robot, "paper-sim", o).yaml, "p");
  const Scenario back = LoadScenarioFromYaml(ScenarioToYaml(sc, ScenarioText::kRecorded), "r",
                                             ScenarioText::kRecorded);
  ASSERT_EQ(back.script.pulls.size(), sc.script.pulls.size());
  EXPECT_EQ(back.script.period, sc.script.period);
  for (size_t k = 0; k < sc.script.pulls.size(); k += 37) {
    EXPECT_LT((back.script.pulls[k] - sc.script.pulls[k]).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(back.script.labels[k], sc.script.labels[k]);
  }
}

}  // namespace
}  // namespace tendril
