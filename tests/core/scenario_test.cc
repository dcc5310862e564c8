// The paper's scenarios hold their outcomes, and bad scenario files are refused with
// "file:line: what is wrong" before anything runs.
#include "core/world/scenario.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/base/config_error.h"
#include "core/loop/simulation.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

RunMetrics RunToEnd(const std::string& name, PlannerMethod method, Simulation** keep = nullptr) {
  Scenario sc = LoadScenario(name);
  sc.planner.method = method;
  static std::unique_ptr<Simulation> last;
  last = std::make_unique<Simulation>(sc);
  EXPECT_TRUE(last->Start(nullptr));
  for (long long c = 0; c < last->TotalCycles(); ++c) last->Step();
  if (keep) *keep = last.get();
  return last->metrics();
}

TEST(PaperScenarios, A1DodgesTwoObstaclesAndReturnsToTheTarget) {
  const RunMetrics m = RunToEnd("a1-moving-obstacles", PlannerMethod::kPotentialField);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.min_clearance, 0);
  EXPECT_GT(m.max_tip_error, 0.003);    // the obstacles did push the arm
  EXPECT_LT(m.final_tip_error, 0.001);  // and it came back
  EXPECT_LT(m.max_strain, 1);
}

TEST(PaperScenarios, A2BaseGivesWayWhileTheTipHolds) {
  const RunMetrics m = RunToEnd("a2-base-obstacle", PlannerMethod::kPotentialField);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.base_travel, 0.003);
  EXPECT_LT(m.max_tip_error, 0.02);
  EXPECT_LT(m.final_tip_error, 0.002);
}

TEST(PaperScenarios, BBaseTakesOverWhenTendonsNearTheirLimits) {
  Simulation* sim = nullptr;
  const RunMetrics pf = RunToEnd("b-moving-target", PlannerMethod::kPotentialField, &sim);
  EXPECT_GT(pf.base_travel, 0.05);
  EXPECT_LT(pf.final_tip_error, 0.005);
  EXPECT_EQ(pf.limit_violations, 0);
  EXPECT_LT(pf.max_strain, 1);
  const RunMetrics hard = RunToEnd("b-moving-target", PlannerMethod::kHardLimit);
  EXPECT_GT(hard.limit_violations, 0);                       // the hard clamp rides the limit
  EXPECT_GT(hard.TendonJerkRms(), 10 * pf.TendonJerkRms());  // and is not smooth
}

TEST(PaperScenarios, EPrototypeTracksTheLine) {
  const RunMetrics m = RunToEnd("e-prototype-line", PlannerMethod::kPotentialField);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_LT(m.final_tip_error, 0.02);  // k = 0.1 lags 1 cm at 1 mm/s
  EXPECT_LT(m.max_strain, 1);
}

TEST(Scenario, DeterministicForAGivenSeed) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.sim.tracker_noise = 0.0005;
  sc.sim.duration = 2;
  Simulation a(sc), b(sc);
  ASSERT_TRUE(a.Start(nullptr) && b.Start(nullptr));
  for (long long c = 0; c < a.TotalCycles(); ++c) {
    a.Step();
    b.Step();
  }
  EXPECT_EQ(a.reading().q, b.reading().q);
  sc.sim.seed = 2;
  Simulation other(sc);
  ASSERT_TRUE(other.Start(nullptr));
  for (long long c = 0; c < other.TotalCycles(); ++c) other.Step();
  EXPECT_NE(a.reading().q, other.reading().q);
}

TEST(Scenario, SaveAndLoadRoundTrip) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const Scenario sc = LoadScenario("b-moving-target");
  const std::string path = tmp_dir.File("roundtrip.yaml");
  std::ofstream(path) << ScenarioToYaml(sc);
  const Scenario back = LoadScenario(path);
  EXPECT_EQ(back.name, sc.name);
  EXPECT_LT((back.initial_q - sc.initial_q).norm(), 1e-12);
  EXPECT_LT((back.target.At(50) - sc.target.At(50)).norm(), 1e-9);
  ASSERT_EQ(back.obstacles.size(), sc.obstacles.size());
  EXPECT_LT((back.obstacles[1].center - sc.obstacles[1].center).norm(), 1e-12);
  EXPECT_EQ(back.planner.mu, sc.planner.mu);
}

// Every parameter a scenario file can set survives saving (recordings carry scenarios this way).
TEST(Scenario, SaveKeepsEveryPlannerParameter) {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  PlannerParams& p = sc.planner;
  p.method = PlannerMethod::kNullSpace;
  p.k = 2.5;
  p.eta = 4e-7;
  p.rho0 = 0.03;
  p.sigma = 0.02;
  p.mu = 0.25;
  p.zeta = 0.2;
  p.psp_per_segment = 5;
  p.damping = 0.02;
  p.damping_threshold = 0.07;
  p.distance_from = DistanceFrom::kSurface;
  p.psp_mode = PspMode::kClosest;
  p.slowdown_clearance = 0.004;
  p.slowdown_min_scale = 0.2;
  p.escape = EscapeMode::kCirculate;
  p.escape_speed = 0.02;
  const Scenario back = LoadScenarioFromYaml(ScenarioToYaml(sc), "saved");
  EXPECT_EQ(DescribeParamChanges(p, back.planner), "no change");
}

// Writes `body` to a temporary scenario and returns the ConfigError message ("" if none).
std::string LoadError(const std::string& body) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string path = tmp_dir.File("bad.yaml");
  std::ofstream(path) << body;
  try {
    LoadScenario(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kGood =
    "name: t\nrobot: paper-sim\nsim: {dt: 0.001, duration: 1}\n"
    "initial: {tendons: [[0.12, 0.12, 0.12], [0.12, 0.12, 0.12], [0.12, 0.12, 0.12]]}\n"
    "target: {at_tip: true}\nobstacles:\n  - {center: [0.1, 0, 0.3], radius: 0.01}\n";

TEST(ScenarioValidation, AcceptsAGoodFile) { EXPECT_EQ(LoadError(kGood), ""); }

struct BadCase {
  std::string from, to;  // replacement applied to kGood
  std::string line, message;
};

TEST(ScenarioValidation, RejectsBadFilesWithFileLineAndWhat) {
  const std::vector<BadCase> cases = {
      {"name: t\n", "name: [t\n", "", "malformed YAML"},
      {"robot: paper-sim", "robot: no-such-arm", ":2:", "no-such-arm"},
      {"[0.12, 0.12, 0.12], [0.12, 0.12, 0.12]]}", "[0.12, 0.12, 0.12]]}",
       ":4:", "must list 3 segments"},
      {"[[0.12, 0.12, 0.12],", "[[0.12, 0.12],", ":4:", "must have 3 entries"},
      {"[[0.12, 0.12, 0.12],", "[[0.05, 0.12, 0.12],", ":4:", "outside"},
      {"[[0.12, 0.12, 0.12],", "[[.nan, 0.12, 0.12],", ":4:", "finite"},
      {"center: [0.1, 0, 0.3]", "center: [0.1, .inf, 0.3]", ":7:", "finite"},
      {"radius: 0.01", "radius: -0.01", ":7:", "radius"},
      {"dt: 0.001", "dt: 0", ":3:", "'dt'"},
      {"dt: 0.001", "dt: -1", ":3:", "'dt'"},
      {"duration: 1", "duration: abc", ":3:", "must be a number"},
      {"target: {at_tip: true}", "target: {}", ":5:", "exactly one"},
      {"name: t\n", "name: t\nplanner: {method: magic}\n", ":2:", "unknown planner method"},
      {"name: t\n", "name: t\nplanner: {k: 1, kk: 2}\n", ":2:", "unknown key 'kk'"},
      // Found by fuzzing: a non-scalar key used to escape as an uncaught yaml-cpp exception.
      {"name: t\n", "name: t\n[a, b]: 1\n", ":2:", "must be plain names"},
      {"name: t\n", "name: t\nplanner: {[k]: 1}\n", ":2:", "must be plain names"},
  };
  for (const BadCase& c : cases) {
    std::string body = kGood;
    const size_t at = body.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    body.replace(at, c.from.size(), c.to);
    const std::string err = LoadError(body);
    EXPECT_NE(err.find("bad.yaml" + c.line), std::string::npos) << c.to << " -> " << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.to << " -> " << err;
  }
}

TEST(ScenarioValidation, UnknownScenarioNameListsTheShippedOnes) {
  try {
    LoadScenario("no-such-scenario");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a1-moving-obstacles"), std::string::npos);
  }
}

}  // namespace
}  // namespace tendril
