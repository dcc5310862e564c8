// The worker's recording moved to another file after a failure (docs/CONVENTIONS.md,
// Recordings: failures): the new file is a recording of its own that starts with the live
// world, replays to the obstacle and re-plans to the bit. Labelled "threaded" with the worker's
// other tests.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include "app/worker/planner_worker.h"
#include "core/record/recorded_world.h"
#include "core/record/recording.h"
#include "core/record/replay_verify.h"
#include "tests/app/worker_wait.h"
#include "tests/temp_dir.h"

namespace tendril::app {
namespace {

using namespace std::chrono_literals;
using SnapPtr = std::shared_ptr<const Snapshot>;

std::vector<Scenario> Parts(const Recording& rec) {
  std::vector<Scenario> parts;
  for (const RecordedScenario& p : rec.scenarios) parts.push_back(LoadRecordedScenario(p));
  return parts;
}

TEST(PlannerWorkerRecording, GoesOnInAnotherFileThatReplaysOnItsOwn) {
  // A mesh (tube-reach's) and a box the scenario does not have: the live world is not the file's.
  Scenario sc = LoadScenario("tube-reach");
  const testing_support::TempDir tmp("record-again");
  const std::string doomed = tmp.path() + "/doomed";
  std::filesystem::create_directories(doomed);
  WorkerOptions o;
  o.record_path = doomed + "/session.trec";
  PlannerWorker worker(sc, o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  SnapPtr s = WaitFor(worker, [](const Snapshot& x) { return x.time_s > 0.05; });

  // The operator adds a box and changes a parameter; then the recording's folder goes.
  std::vector<WorldObstacle> obs = s->obstacles;
  WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.03, 0.02, 0.01)}, Vec3(0.12, 0.12, 0.15));
  box.rpy = Vec3(0, 0.3, 0.2);
  obs.push_back(box);
  PlannerParams params = s->params;
  params.k *= 1.5;
  uint64_t id = worker.Submit([&](WorkerCommand* c) {
    c->obstacles = obs;
    c->params = params;
  });
  WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= id; });
  std::filesystem::remove_all(doomed);
  s = WaitFor(
      worker, [](const Snapshot& x) { return x.recording_failure[0] != 0; }, 10000ms);
  ASSERT_NE(s->recording_failure[0], 0) << "the removed folder was not noticed";
  EXPECT_EQ(std::string(s->recording_path), o.record_path);

  // A path in a folder that is not there: refused, the banner names the new path.
  const std::string nowhere = tmp.path() + "/gone/again.trec";
  id = worker.Submit([&](WorkerCommand* c) { c->record_to = nowhere; });
  s = WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= id; });
  EXPECT_NE(std::string(s->recording_failure).find(nowhere), std::string::npos)
      << s->recording_failure;

  // Another file: the banner clears and the run goes on into it.
  const std::string again = tmp.path() + "/session-2.trec";
  id = worker.Submit([&](WorkerCommand* c) { c->record_to = again; });
  s = WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= id; });
  EXPECT_EQ(s->recording_failure[0], 0) << s->recording_failure;
  EXPECT_EQ(std::string(s->recording_path), again);
  const double switched_at = s->time_s;
  const std::vector<WorldObstacle> live = s->obstacles;
  // A drag after the switch: the new file follows the world on.
  obs = live;
  obs[1].center += Vec3(0.004, 0, 0);
  id = worker.Submit([&](WorkerCommand* c) { c->obstacles = obs; });
  s = WaitFor(worker, [&](const Snapshot& x) {
    return x.applied_command >= id && x.time_s > switched_at + 0.2;
  });
  const SnapPtr last = s;
  worker.Stop();
  ASSERT_TRUE(std::filesystem::exists(again));

  const Recording rec = LoadRecording(again);
  ASSERT_FALSE(rec.truncated) << rec.warning;
  ASSERT_GE(rec.cycles.size(), 150u);
  // Cycles from the switch on, the first right after it.
  EXPECT_GT(rec.cycles[0].time, 0.05);
  EXPECT_LE(rec.cycles[0].time, switched_at + 1e-9);
  EXPECT_GE(rec.cycles.back().time, last->time_s - 0.05);
  // The header is the live world: its parameters, its obstacles of every kind.
  const std::vector<Scenario> parts = Parts(rec);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].planner.k, params.k);
  ASSERT_EQ(parts[0].obstacles.size(), 2u);
  EXPECT_EQ(parts[0].obstacles[1].kind(), ObstacleKind::kBox);
  // The first event says where it continues from, before any cycle.
  ASSERT_FALSE(rec.events.empty());
  EXPECT_EQ(rec.events[0].kind, EventKind::kRecording);
  EXPECT_EQ(rec.events[0].cycle_index, 0u);
  EXPECT_NE(rec.events[0].detail.find("recording to " + again), std::string::npos)
      << rec.events[0].detail;
  EXPECT_NE(rec.events[0].detail.find(o.record_path), std::string::npos) << rec.events[0].detail;
  // Its first cycle's world is the world the snapshot showed at the switch (every kind, by id).
  RecordedWorld replay;
  const std::vector<WorldObstacle> drawn = replay.At(rec, 0, parts[0]);
  ASSERT_EQ(drawn.size(), live.size());
  for (size_t b = 0; b < drawn.size(); ++b) {
    EXPECT_EQ(drawn[b].id, live[b].id);
    ASSERT_EQ(drawn[b].kind(), live[b].kind());
    EXPECT_LT((drawn[b].center - live[b].center).norm(), 1e-12) << "obstacle " << b;
    if (const auto* mesh = std::get_if<MeshShape>(&drawn[b].shape)) {
      ASSERT_TRUE(mesh->triangles);
    }
  }
  EXPECT_TRUE(replay.warning().empty()) << replay.warning();
  // ... and its last the dragged box where it was dropped.
  const std::vector<WorldObstacle> end = replay.At(rec, rec.cycles.size() - 1, parts[0]);
  ASSERT_EQ(end.size(), 2u);
  EXPECT_LT((end[1].center - obs[1].center).norm(), 1e-12);

  // It re-plans to the bit on its own; verify knows it began mid-run.
  const VerifyResult v = VerifyRecording(rec, parts);
  EXPECT_EQ(v.cycles, static_cast<long long>(rec.cycles.size()));
  EXPECT_EQ(v.mismatches, 0) << v.first_detail << " at cycle " << v.first_mismatch;
  EXPECT_EQ(v.unverified, 0) << v.unverified_detail << " at cycle " << v.first_unverified;
  EXPECT_DOUBLE_EQ(v.started_at_s, rec.cycles[0].time);
}

TEST(PlannerWorkerRecording, AFileFromTheRunsStartIsNotMidRun) {
  const testing_support::TempDir tmp("record-start");
  WorkerOptions o;
  o.record_path = tmp.path() + "/start.trec";
  PlannerWorker worker(LoadScenario("a1-moving-obstacles"), o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  WaitFor(worker, [](const Snapshot& x) { return x.cycle >= 100; });
  worker.Stop();
  const Recording rec = LoadRecording(o.record_path);
  ASSERT_FALSE(rec.cycles.empty());
  EXPECT_EQ(rec.cycles[0].time, 0.0);
  const VerifyResult v = VerifyRecording(rec, Parts(rec));
  EXPECT_EQ(v.started_at_s, -1);
  EXPECT_EQ(v.mismatches, 0) << v.first_detail;
  EXPECT_EQ(v.unverified, 0);
}

}  // namespace
}  // namespace tendril::app
