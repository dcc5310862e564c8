// Re-running the planner on a recording reproduces it to the bit, through parameter changes
// and restarts, and a recording that was not made so does not pass.
#include "core/record/replay_verify.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/loop/simulation.h"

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
      w.WriteEvent(sim->time(), "param", "k 5 -> 2");
      if (record_params) w.WriteParams(sim->time(), sim->params());
    }
    if (c == 1000) {
      Scenario again = sim->scenario();
      again.planner = sim->params();
      sim = std::make_unique<Simulation>(again);
      EXPECT_TRUE(sim->Start(nullptr));
      w.WriteEvent(sim->time(), "reset", again.name);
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
  const Recording rec = RecordSession(::testing::TempDir() + "/verify.trec");
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.cycles, 1500);
  EXPECT_EQ(r.mismatches, 0) << "first at cycle " << r.first_mismatch << ": " << r.first_detail;
  EXPECT_EQ(r.max_qdot_error, 0.0);
}

TEST(ReplayVerify, ATamperedCycleIsFound) {
  Recording rec = RecordSession(::testing::TempDir() + "/verify_tamper.trec");
  rec.cycles[700].q[TendonIndex(1, 2)] += 1e-9;  // a nanometre on one tendon
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.first_mismatch, 700);
  EXPECT_GE(r.mismatches, 1);
}

TEST(ReplayVerify, WithoutTheParametersTheChangedPartDoesNotReproduce) {
  const Recording rec =
      RecordSession(::testing::TempDir() + "/verify_noparams.trec", /*record_params=*/false);
  const VerifyResult r = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(r.first_mismatch, 500);  // the cycles before the change still match
}

}  // namespace
}  // namespace tendril
