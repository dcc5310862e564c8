// Re-running the planner on a recording reproduces it to the bit, through parameter changes
// and restarts, and a recording that was not made so does not pass.
#include "core/record/replay_verify.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "core/guide/reach_task.h"
#include "core/loop/reach_run.h"
#include "core/loop/simulation.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

// 1.5 s of B (the target moving away): a parameter change at 0.5 s, a reset at 1.0 s (a new
// simulation, as the GUI's Reset makes), each written the way the GUI's worker writes them.
Recording RecordSession(const std::string& path, bool record_params = true) {
  Scenario sc = LoadScenario("b-moving-target");
  auto sim = std::make_unique<Simulation>(sc);
  EXPECT_TRUE(sim->Start(nullptr));
  RecordingWriter w;
  std::string error;
  EXPECT_TRUE(w.Open(path, *sim, &error)) << error;
  for (int c = 0; c < 1500; ++c) {
    if (c == 500) {
      sim->params().k = 2.0;  // the operator softens the attraction
      w.WriteEvent(sim->time(), EventKind::kParam, "k 5 -> 2");
      if (record_params) w.WriteParams(sim->time(), sim->params());
    }
    if (c == 1000) {
      Scenario again = sim->scenario();
      again.planner = sim->params();
      sim = std::make_unique<Simulation>(again);
      EXPECT_TRUE(sim->Start(nullptr));
      w.WriteEvent(sim->time(), EventKind::kReset, again.name);
      w.Restarted(*sim);
    }
    sim->Step();
    w.WriteCycle(*sim);
  }
  w.Close();
  return LoadRecording(path);
}

std::vector<Scenario> Parts(const Recording& rec) {
  std::vector<Scenario> parts;
  for (const RecordedScenario& s : rec.scenarios) parts.push_back(LoadRecordedScenario(s));
  return parts;
}

TEST(ReplayVerify, ARecordedSessionReproducesToTheBit) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const Recording rec = RecordSession(tmp_dir.File("verify.trec"));
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.cycles, 1500);
  EXPECT_EQ(r.mismatches, 0) << "first at cycle " << r.first_mismatch << ": " << r.first_detail;
  EXPECT_EQ(r.max_qdot_error, 0.0);
}

TEST(ReplayVerify, ATamperedCycleIsFound) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  Recording rec = RecordSession(tmp_dir.File("verify_tamper.trec"));
  rec.cycles[700].q[TendonIndex(1, 2)] += 1e-9;  // a nanometre on one tendon
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.first_mismatch, 700);
  EXPECT_GE(r.mismatches, 1);
}

TEST(ReplayVerify, WithoutTheParametersTheChangedPartDoesNotReproduce) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const Recording rec =
      RecordSession(tmp_dir.File("verify_noparams.trec"), /*record_params=*/false);
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.first_mismatch, 500);  // the cycles before the change still match
}

// A guided headless run: the reach benchmark's trap task (seed 1, task 3: the whole-body mode
// alone stalls there) with `guide: global`, 2.5 s, and a reset at 1.5 s as the GUI makes one.
// `paths` gets the path in effect at every cycle (null: none), as the Simulation had it.
struct GuidedRun {
  Recording rec;
  std::vector<const GuidePath*> paths;
  std::vector<std::shared_ptr<const GuidePath>> keep;  // so that no address is reused
  long long carrots = 0;                               // cycles that followed a carrot
};
GuidedRun RecordGuided(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + std::to_string(::getpid());
  const Scenario base = ReachBaseScenario();
  Scenario sc =
      ReachTaskScenario(base, GenerateReachTask(base.robot, base.planner, base.initial_q, 1000003));
  SetReachMode(ReachMode::kGuided, &sc.planner);
  GuidedRun run;
  auto sim = std::make_unique<Simulation>(sc);
  EXPECT_TRUE(sim->Start(nullptr));
  RecordingWriter w;
  std::string error;
  EXPECT_TRUE(w.Open(path, *sim, &error)) << error;
  for (int c = 0; c < 2500; ++c) {
    if (c == 1500) {
      sim = std::make_unique<Simulation>(sc);
      EXPECT_TRUE(sim->Start(nullptr));
      w.WriteEvent(sim->time(), EventKind::kReset, sc.name);
      w.Restarted(*sim);
    }
    sim->Step();
    w.WriteCycle(*sim);
    run.keep.push_back(sim->guide_path());
    run.paths.push_back(run.keep.back().get());
    run.carrots += sim->guide_carrot() != nullptr;
  }
  w.Close();
  run.rec = LoadRecording(path);
  std::remove(path.c_str());
  return run;
}

TEST(ReplayVerify, AGuidedRunReproducesToTheBitWithItsCarrots) {
  const GuidedRun run = RecordGuided("guided.trec");
  const Recording& rec = run.rec;
  ASSERT_EQ(rec.cycles.size(), 2500u);
  // The guide planned and was followed in both halves; every carrot is in the file.
  ASSERT_GT(run.carrots, 1000);
  EXPECT_EQ(static_cast<long long>(rec.carrots.size()), run.carrots);
  EXPECT_NE(run.paths[1499], nullptr);
  EXPECT_NE(run.paths[2499], nullptr);
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.cycles, 2500);
  EXPECT_EQ(r.mismatches, 0) << "first at cycle " << r.first_mismatch << ": " << r.first_detail;
  EXPECT_EQ(r.max_qdot_error, 0.0);
}

TEST(ReplayVerify, WithoutItsCarrotsAGuidedRunDoesNotReproduce) {
  GuidedRun run = RecordGuided("guided_nocarrot.trec");
  ASSERT_FALSE(run.rec.carrots.empty());
  const size_t first_carrot = run.rec.carrots.front().cycle;
  run.rec.carrots.clear();  // as a file written before carrots were recorded
  const VerifyResult r = VerifyRecording(run.rec, Parts(run.rec));
  EXPECT_EQ(r.first_mismatch, static_cast<long long>(first_carrot));
  EXPECT_NE(r.first_detail.find("without carrot records"), std::string::npos) << r.first_detail;
}

// The replay draws the path that was in effect at each cycle: the recorded paths read back with
// every waypoint and tip exact, none before the first plan nor after the reset until a new one.
TEST(ReplayVerify, TheGuidePathInEffectReadsBackAtEveryCycle) {
  const GuidedRun run = RecordGuided("guided_paths.trec");
  const Recording& rec = run.rec;
  ASSERT_GE(rec.guide_paths.size(), 3u);  // a path, none after the reset, a new path
  EXPECT_EQ(run.paths[0], nullptr);
  EXPECT_EQ(run.paths[1500], nullptr);  // the new simulation has none yet
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    const RecordedGuidePath* g = rec.GuidePathAt(i);
    const GuidePath* p = run.paths[i];
    ASSERT_EQ(g != nullptr, p != nullptr) << "cycle " << i;
    if (!p) continue;
    ASSERT_EQ(g->waypoints.size(), p->waypoints.size()) << "cycle " << i;
    for (size_t k = 0; k < p->waypoints.size(); ++k) {
      ASSERT_EQ(g->waypoints[k], p->waypoints[k]) << "cycle " << i << " waypoint " << k;
      ASSERT_EQ(g->tip_curve[k], p->tip_curve[k]) << "cycle " << i << " waypoint " << k;
    }
  }
}

}  // namespace
}  // namespace tendril
