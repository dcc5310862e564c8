// State estimation in the loop (docs/USER_GUIDE.md, A plant that is not the model, and Homing and
// the backbone observer): the robot file's plant_model makes `sim` a plant that is not the
// planner's model and the run's metrics use its true body; the backbone observer, when the
// planner plans on it, is closer to the true body than the model alone; a persistent
// disagreement between tracker and model latches HOLD ("model-mismatch").
#include <gtest/gtest.h>

#include <memory>

#include "core/alloc/alloc_counter.h"
#include "core/base/config_error.h"
#include "core/estimate/observer_estimator.h"
#include "core/loop/realistic_plant.h"
#include "core/loop/run_metrics.h"
#include "core/loop/simulated_plant.h"
#include "core/loop/simulation.h"
#include "core/record/recording.h"
#include "core/record/replay_verify.h"
#include "core/world/scenario.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

// A scenario on the same arm with the plant_model of the `*-realistic` robot file.
Scenario Realistic(const std::string& scenario, const std::string& robot) {
  Scenario sc = LoadScenario(scenario);
  sc.robot = LoadRobotModel(robot);
  sc.robot_name = robot;
  return sc;
}

TEST(EstimateLoop, RealisticSimDiffersFromModelAndMetricsUseTheTrueBody) {
  const Scenario ideal_sc = LoadScenario("a1-moving-obstacles");
  Simulation ideal(ideal_sc);
  std::string error;
  ASSERT_TRUE(ideal.Start(&error)) << error;
  EXPECT_STREQ(ideal.plant().Name(), "sim");
  EXPECT_EQ(ideal.plant().true_body(), nullptr);
  // An ideal plant keeps the file's at_tip target.
  EXPECT_EQ((ideal.target() - ideal_sc.target.position).norm(), 0.0);

  const Scenario sc = Realistic("a1-moving-obstacles", "paper-sim-realistic");
  Simulation sim(sc);
  ASSERT_TRUE(sim.Start(&error)) << error;
  ASSERT_STREQ(sim.plant().Name(), "realistic");
  const TrueBody* truth = sim.plant().true_body();
  ASSERT_NE(truth, nullptr);
  // The true tip sags a few mm away from the constant-curvature tip of the same motors.
  const double model_vs_true = (TipPosition(sc.robot, sim.reading().q) - truth->tip()).norm();
  EXPECT_GT(model_vs_true, 0.001);
  EXPECT_LT(model_vs_true, 0.010);
  // at_tip: the target starts at the tip the plant measured, not at the model's.
  EXPECT_LT((sim.target() - truth->tip()).norm(), 1e-12);
  EXPECT_NEAR((sim.target() - sc.target.position).norm(), model_vs_true, 1e-9);

  for (int i = 0; i < 300; ++i) sim.Step();
  const RunMetrics& m = sim.metrics();
  // Tip error on the true tip, not on the model's tip of the read state.
  EXPECT_NEAR(m.final_tip_error, (truth->tip() - sim.target()).norm(), 1e-12);
  const Vec3 model_tip = TipPosition(sc.robot, sim.reading().q);
  EXPECT_GT(std::abs((model_tip - sim.target()).norm() - m.final_tip_error), 0.0005);
  // Clearance on the true body (the last cycle's distance can only be >= the run's minimum, and
  // the model's body is measurably elsewhere).
  const Obstacle& ob = sim.obstacles()[0];
  const double true_d = BodyObstacleDistance(sc.robot, *truth, ob).surface;
  const double model_d = BodyObstacleDistance(sc.robot, sim.kinematics(), ob).surface;
  EXPECT_LE(m.min_clearance, true_d + 1e-12);
  EXPECT_GT(std::abs(true_d - model_d), 1e-4);
}

// Worst distance of the planner's belief from the true body (every PSP) after `settle` s of a
// `seconds` run of `sc` on a realistic plant with the Aurora's 40 Hz, 10 ms late, 0.3 mm frames;
// the observer (when `observer_model`) runs on a robot file calibrated with errors.
double WorstBeliefError(const Scenario& sc, const RobotModel* observer_model, double seconds,
                        double settle) {
  RealisticPlant::Options o;
  o.tracker_period = 0.025;
  o.tracker_latency = 0.010;
  o.tracker_noise = 0.0003;
  o.seed = 3;
  Simulation sim(sc, std::make_unique<RealisticPlant>(sc.robot, sc.initial_q, o));
  if (observer_model) sim.SetEstimator(std::make_unique<ObserverEstimator>(*observer_model));
  std::string error;
  EXPECT_TRUE(sim.Start(&error)) << error;
  double worst = 0;
  const int cycles = static_cast<int>(seconds / sc.sim.dt);
  for (int i = 0; i < cycles; ++i) {
    sim.Step();
    if (sim.time() < settle) continue;
    const BeliefError e = BeliefErrorAgainst(sc.robot, sim.kinematics(), *sim.plant().true_body());
    worst = std::max(worst, e.backbone);
  }
  EXPECT_FALSE(sim.holding()) << (sim.faults().empty() ? "" : sim.faults().back().detail);
  return worst;
}

TEST(EstimateLoop, ObserverInTheLoopIsCloserToTheTrueBodyThanTheModel) {
  const Scenario sc = Realistic("a1-moving-obstacles", "paper-sim-realistic");
  // The observer's robot file is not the plant: EA +30 %, EI +20 %, mass -20 %, play -20 %.
  RobotModel calibrated = sc.robot;
  calibrated.plant_model.tendon_stiffness *= 1.3;
  calibrated.plant_model.bending_stiffness *= 1.2;
  calibrated.plant_model.mass_per_length *= 0.8;
  calibrated.plant_model.backlash *= 0.8;
  const double model = WorstBeliefError(sc, nullptr, 3.0, 0.5);
  const double observer = WorstBeliefError(sc, &calibrated, 3.0, 0.5);
  std::printf(
      "[ belief   ] a1 on the realistic plant, worst PSP error: model %.2f mm, observer "
      "%.2f mm\n",
      model * 1e3, observer * 1e3);
  EXPECT_GT(model, 0.003);
  EXPECT_LT(observer, 0.003);
  EXPECT_LT(observer, 0.5 * model);
}

TEST(EstimateLoop, CyclesWithTheObserverOnTheRealisticPlantAllocateNothing) {
  const Scenario sc = Realistic("a1-moving-obstacles", "paper-sim-realistic");
  Simulation sim(sc);
  sim.SetEstimator(MakeStateEstimator(EstimateMode::kObserver, sim.robot()));
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  for (int i = 0; i < 50; ++i) sim.Step();  // warm-up
  const long long before = ThreadAllocationCount();
  for (int i = 0; i < 200; ++i) sim.Step();
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
}

// A plant whose tracker is registered wrong: every frame `bias` away from the arm.
class BiasedTracker : public Plant {
 public:
  BiasedTracker(std::unique_ptr<Plant> inner, const Vec3& bias)
      : inner_(std::move(inner)), bias_(bias) {}
  const char* Name() const override { return "biased"; }
  bool Start(std::string* error) override { return inner_->Start(error); }
  void Stop() override { inner_->Stop(); }
  PlantStatus Read(PlantReading* r) override {
    const PlantStatus st = inner_->Read(r);
    r->tip += bias_;
    return st;
  }
  PlantStatus Command(const VecQ& qdot, double dt) override { return inner_->Command(qdot, dt); }

 private:
  std::unique_ptr<Plant> inner_;
  Vec3 bias_;
};

TEST(EstimateLoop, PersistentModelMismatchLatchesHold) {
  const Scenario sc = LoadScenario("e-prototype-line");
  auto run = [&sc](const Vec3& bias, double seconds, Simulation** out) {
    auto plant = std::make_unique<BiasedTracker>(
        std::make_unique<SimulatedPlant>(sc.robot, sc.initial_q), bias);
    auto* sim = new Simulation(sc, std::move(plant));
    sim->SetEstimator(MakeStateEstimator(EstimateMode::kObserver, sim->robot()));
    std::string error;
    EXPECT_TRUE(sim->Start(&error)) << error;
    for (int i = 0; i < static_cast<int>(seconds / sc.sim.dt); ++i) sim->Step();
    *out = sim;
  };
  Simulation* ok = nullptr;
  run(Vec3::Zero(), 1.0, &ok);
  std::unique_ptr<Simulation> ok_holder(ok);
  EXPECT_FALSE(ok->holding());

  Simulation* bad = nullptr;
  run(Vec3(0.03, 0, 0), 0.3, &bad);
  std::unique_ptr<Simulation> bad_holder(bad);
  EXPECT_FALSE(bad->holding()) << "latched before mismatch_time";
  for (int i = 0; i < 400; ++i) bad->Step();
  ASSERT_TRUE(bad->holding());
  ASSERT_FALSE(bad->faults().empty());
  EXPECT_EQ(bad->faults().back().cause, HoldCause::kModelMismatch);
  EXPECT_NE(bad->faults().back().detail.find("mismatch"), std::string::npos)
      << bad->faults().back().detail;
  // Latched: it stays, and after a re-arm it latches again while the disagreement persists.
  for (int i = 0; i < 200; ++i) bad->Step();
  EXPECT_TRUE(bad->holding());
  bad->Rearm();
  bad->Step();
  EXPECT_FALSE(bad->holding());
  for (int i = 0; i < 700; ++i) bad->Step();
  EXPECT_TRUE(bad->holding());
  EXPECT_EQ(bad->faults().size(), 2u);
}

TEST(EstimateLoop, EstimateKeyParsesAndRoundTrips) {
  Scenario sc = LoadScenario("e-prototype-line");
  EXPECT_EQ(sc.sim.estimate, EstimateMode::kModel);
  EXPECT_EQ(ScenarioToYaml(sc).find("estimate"), std::string::npos);
  sc.sim.estimate = EstimateMode::kObserver;
  const std::string text = ScenarioToYaml(sc);
  EXPECT_EQ(LoadScenarioFromYaml(text, "x.yaml").sim.estimate, EstimateMode::kObserver);
  std::string bad = text;
  bad.replace(bad.find("estimate: observer"), 18, "estimate: kalman");
  try {
    LoadScenarioFromYaml(bad, "x.yaml");
    FAIL() << "accepted estimate: kalman";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model or observer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tendril

namespace tendril {
namespace {

// A run that planned on the observer records its estimate with every cycle (record type 8), and
// the replay verifies to the bit on it; without those records the recorded encoders are not what
// the planner saw.
TEST(EstimateLoop, ObserverRunsRecordTheirEstimateAndVerify) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  Scenario sc = Realistic("a1-moving-obstacles", "paper-sim-realistic");
  sc.sim.estimate = EstimateMode::kObserver;
  Simulation sim(sc);
  sim.SetEstimator(MakeStateEstimator(sc.sim.estimate, sim.robot()));
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  const std::string path = tmp_dir.File("observer_run.trec");
  RecordingWriter w;
  ASSERT_TRUE(w.Open(path, sim, &error)) << error;
  for (int c = 0; c < 300; ++c) {
    sim.Step();
    w.WriteCycle(sim);
  }
  w.Close();
  Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.cycles.size(), 300u);
  ASSERT_EQ(rec.estimates.size(), 300u);
  EXPECT_EQ(rec.estimates.back().q, sim.estimator()->estimate());
  EXPECT_GT((rec.estimates.back().q - rec.cycles.back().q).norm(), 1e-5);
  std::vector<Scenario> parts;
  for (const RecordedScenario& s : rec.scenarios) parts.push_back(LoadRecordedScenario(s));
  EXPECT_EQ(parts[0].sim.estimate, EstimateMode::kObserver);
  const VerifyResult ok = VerifyRecording(rec, parts);
  EXPECT_EQ(ok.mismatches, 0) << ok.first_detail;
  rec.estimates.clear();
  EXPECT_GT(VerifyRecording(rec, parts).mismatches, 0);
}

}  // namespace
}  // namespace tendril
