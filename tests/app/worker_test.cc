// The planner worker with a scripted producer of commands and consumer of snapshots. Labelled
// "threaded": scripts/test.sh runs it under ThreadSanitizer as well.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <thread>

#include "app/worker/planner_worker.h"
#include "core/alloc/alloc_counter.h"
#include "core/geometry/arc.h"
#include "core/guide/reach_task.h"
#include "core/loop/reach_run.h"
#include "core/loop/run_metrics.h"
#include "core/loop/simulated_plant.h"
#include "core/record/recorded_world.h"
#include "core/record/recording.h"
#include "core/world/obstacle_files.h"
#include "core/world/world.h"
#include "tests/app/worker_wait.h"
#include "tests/temp_dir.h"

namespace tendril::app {
namespace {

using namespace std::chrono_literals;
using SnapPtr = std::shared_ptr<const Snapshot>;

Scenario A1() { return LoadScenario("a1-moving-obstacles"); }

// A snapshot is self-consistent: every per-item vector matches the robot and the world.
void ExpectConsistent(const Snapshot& s) {
  ASSERT_NE(s.scenario, nullptr);
  const RobotModel& robot = s.scenario->robot;
  EXPECT_EQ(s.q.size(), robot.dof());
  EXPECT_EQ(static_cast<int>(s.backbone.size()), s.samples_per_segment * robot.num_segments() + 1);
  EXPECT_EQ(static_cast<int>(s.segment_ends.size()), robot.num_segments());
  EXPECT_EQ(s.obstacles.size(), s.obstacle_clearance.size());
  EXPECT_EQ(static_cast<int>(s.tendon_strain.size()), 3 * robot.num_segments());
  EXPECT_NEAR((s.backbone.back() - s.segment_ends.back().translation()).norm(), 0, 1e-9);
}

TEST(TargetMotionTest, LineGoesBackAndForth) {
  TargetMotion m;
  m.mode = TargetMode::kLine;
  m.position = Vec3(0, 0, 0.3);
  m.end = Vec3(0.1, 0, 0.3);
  m.speed = 0.05;
  EXPECT_NEAR((m.At(1.0) - Vec3(0.05, 0, 0.3)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.At(2.0) - m.end).norm(), 0, 1e-12);
  EXPECT_NEAR((m.At(3.0) - Vec3(0.05, 0, 0.3)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.At(4.0) - m.position).norm(), 0, 1e-12);
}

TEST(TargetMotionTest, AVelocityStopsAfterItsDuration) {
  TargetMotion m;
  m.mode = TargetMode::kVelocity;
  m.position = Vec3(0, 0, 0.3);
  m.velocity = Vec3(0.002, 0, 0);
  EXPECT_NEAR((m.At(10.0) - Vec3(0.02, 0, 0.3)).norm(), 0, 1e-12);  // none: on and on
  m.duration = 0.1;                                                 // an interface twist's ttl
  EXPECT_NEAR((m.At(0.05) - Vec3(0.0001, 0, 0.3)).norm(), 0, 1e-12);
  for (double t : {0.1, 0.35, 10.0}) {
    EXPECT_NEAR((m.At(t) - Vec3(0.0002, 0, 0.3)).norm(), 0, 1e-12) << t;
  }
}

TEST(TargetMotionTest, CircleKeepsRadiusInPlane) {
  TargetMotion m;
  m.mode = TargetMode::kCircle;
  m.position = Vec3(0.02, 0.01, 0.3);
  m.axis = Vec3(0, 0, 2);
  m.radius = 0.03;
  m.speed = 0.06;  // 2 rad/s
  for (double t : {0.0, 0.4, 1.3, 2.9}) {
    const Vec3 d = m.At(t) - m.position;
    EXPECT_NEAR(d.norm(), 0.03, 1e-12);
    EXPECT_NEAR(d.z(), 0, 1e-12);
  }
  // Quarter turn after pi/4 s at 2 rad/s.
  EXPECT_NEAR((m.At(0) - m.position).dot(m.At(M_PI / 4) - m.position), 0, 1e-12);
}

TEST(PlannerWorkerTest, RunsAtRateAndPublishesConsistentSnapshots) {
  WorkerOptions opt;
  opt.rate_hz = 1000;
  PlannerWorker worker(A1(), opt);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;

  // Consumer: reads as fast as it can; sequence and time never go back.
  std::atomic<bool> done{false};
  int snapshots = 0;
  uint64_t last_seq = 0;
  double last_time = -1;
  bool ordered = true;
  std::thread consumer([&] {
    while (!done.load()) {
      const SnapPtr s = worker.Latest();
      if (s->seq < last_seq || s->time_s < last_time) ordered = false;
      if (s->seq != last_seq) ++snapshots;
      last_seq = s->seq;
      last_time = s->time_s;
      std::this_thread::sleep_for(200us);
    }
  });
  const SnapPtr s = WaitFor(worker, [](const Snapshot& s) { return s.time_s >= 0.6; });
  done = true;
  consumer.join();
  worker.Stop();

  std::printf(
      "worker: %.1f Hz achieved, cycle %.1f us (p99 %.0f), period error p99 %.0f us "
      "max %.0f us, %lld overruns\n",
      s->timing.achieved_hz, s->timing.cycle_us, s->timing.cycle_p99_us,
      s->timing.period_error_p99_us, s->timing.period_error_max_us, s->timing.overruns);
  EXPECT_TRUE(ordered);
  EXPECT_GT(snapshots, 20);
  ExpectConsistent(*s);
  EXPECT_EQ(s->obstacles.size(), 2u);
  EXPECT_EQ(static_cast<int>(s->psps.size()), 9);
  EXPECT_GT(s->timing.loops, 500);
  EXPECT_GT(s->timing.achieved_hz, 300);  // loose: a shared machine, maybe under a sanitizer
  EXPECT_GT(s->timing.period_error_p99_us, 0);
  EXPECT_LT(s->tip_error, 0.01);
  EXPECT_FALSE(s->holding);
}

TEST(PlannerWorkerTest, DroppedObstacleIsWhereTheUiPutItAndThePlannerReacts) {
  WorkerOptions opt;
  PlannerWorker worker(A1(), opt);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  const SnapPtr before = WaitFor(worker, [](const Snapshot& s) { return s.time_s > 0.05; });

  // Producer: drag obstacle 0 in small steps until it sits 8 mm beside the tip, then stop it.
  const Vec3 drop = before->tip + Vec3(0.0, 0.018, 0.0);
  const Vec3 start = before->obstacles[0].center;
  uint64_t last = 0;
  for (int i = 1; i <= 20; ++i) {
    std::vector<WorldObstacle> obs = before->obstacles;
    obs[0].center = start + (drop - start) * (i / 20.0);
    obs[0].velocity = Vec3::Zero();
    last = worker.Submit([&](WorkerCommand* c) { c->obstacles = obs; });
    std::this_thread::sleep_for(2ms);
  }
  const SnapPtr applied =
      WaitFor(worker, [&](const Snapshot& s) { return s.applied_command >= last; });
  ASSERT_GE(applied->applied_command, last);
  EXPECT_NEAR((applied->obstacles[0].center - drop).norm(), 0, 1e-12);
  EXPECT_EQ(applied->obstacles[1].center, applied->obstacles[1].center);  // untouched, finite

  // The planner pushes the tip away from the obstacle: repulsions active, clearance grows.
  const SnapPtr later =
      WaitFor(worker, [&](const Snapshot& s) { return s.time_s > applied->time_s + 0.5; });
  worker.Stop();
  EXPECT_GT(later->active_repulsions, 0);
  EXPECT_GT(later->obstacle_clearance[0], applied->obstacle_clearance[0]);
  EXPECT_GT((later->tip - before->tip).norm(), 1e-4);
  ExpectConsistent(*later);
}

// Obstacles by the world's index in a mixed scene: deleting the capsule between two spheres
// removes the capsule (not the last obstacle), and the snapshot lists each where it is.
TEST(PlannerWorkerTest, DeletingAnObstacleInAMixedSceneRemovesThatOne) {
  Scenario sc = A1();
  ASSERT_GE(sc.obstacles.size(), 2u);
  const WorldObstacle capsule =  // far from the arm
      WorldObstacle::Of(CapsuleShape{Vec3(0, 0, 0), Vec3(0, 0, 0.05), 0.01}, Vec3(0.3, 0.3, 0.1));
  sc.obstacles.insert(sc.obstacles.begin() + 1, capsule);
  PlannerWorker worker(sc, WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  const SnapPtr before = WaitFor(worker, [](const Snapshot& s) { return s.time_s > 0.02; });
  ASSERT_EQ(before->obstacles.size(), sc.obstacles.size());
  EXPECT_EQ(before->obstacles[1].kind(), ObstacleKind::kCapsule);
  EXPECT_EQ(before->obstacles[1].center, capsule.center);

  std::vector<WorldObstacle> obs = before->obstacles;
  obs.erase(obs.begin() + 1);
  const uint64_t id = worker.Submit([&](WorkerCommand* c) { c->obstacles = obs; });
  const SnapPtr after = WaitFor(worker, [&](const Snapshot& s) { return s.applied_command >= id; });
  worker.Stop();
  ASSERT_EQ(after->obstacles.size(), obs.size());
  for (size_t i = 0; i < obs.size(); ++i) {
    ASSERT_EQ(after->obstacles[i].kind(), ObstacleKind::kSphere) << i;
    EXPECT_EQ(std::get<SphereShape>(after->obstacles[i].shape).radius,
              std::get<SphereShape>(obs[i].shape).radius)
        << i;
  }
  ExpectConsistent(*after);
}

// The body's exact distance to every scene obstacle of `obstacles` at time t, by a scene of
// its own: what the snapshot's clearance must say.
std::vector<double> ExactClearances(const Snapshot& s, bool broad_phase = false) {
  const RobotModel& robot = s.scenario->robot;
  KinematicsWorkspace kin;
  UpdateKinematics(robot, s.q, &kin);
  const std::unique_ptr<GeometryScene> scene = SceneOfObstacles(s.obstacles, s.time_s);
  std::vector<double> out;
  GeometryScratch scratch;
  for (int id = 0; scene && id < scene->size(); ++id) {
    double best = 1e9;
    for (int seg = 0; seg < robot.num_segments(); ++seg) {
      GeometryHit hit;
      const Arc arc = SegmentArc(kin, seg, robot.segments[seg].body_radius);
      if (scene->ArcObstacleDistance(arc, id, 1e9, &scratch, &hit, broad_phase)) {
        best = std::min(best, hit.distance);
      }
    }
    out.push_back(best);
  }
  return out;
}

// The arm stands inside tube-reach's tube: its clearance is the distance to the tube's wall
// (positive), not to the ball around the tube (the arm is inside that: negative). A tube moved
// while paused is measured where it now is.
TEST(PlannerWorkerTest, ClearanceToAMeshIsItsExactDistance) {
  WorkerOptions opt;
  opt.paused = true;
  PlannerWorker worker(LoadScenario("tube-reach"), opt);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  // Measured off the cycle (while paused, the state of every snapshot is the same).
  SnapPtr s = WaitFor(worker, [](const Snapshot& s) { return s.clearance_seq > 0; });
  ASSERT_GT(s->clearance_seq, 0u);
  ASSERT_EQ(s->obstacles.size(), 1u);
  ASSERT_EQ(s->obstacles[0].kind(), ObstacleKind::kMesh);
  KinematicsWorkspace kin;
  UpdateKinematics(s->scenario->robot, s->q, &kin);
  const double ball =
      BodyObstacleDistance(s->scenario->robot, kin, s->obstacles[0].PlanningSphere(s->time_s))
          .surface;
  EXPECT_LT(ball, 0);
  EXPECT_GT(s->obstacle_clearance[0], 0.005);
  EXPECT_NEAR(s->obstacle_clearance[0], ExactClearances(*s)[0], 1e-6);
  EXPECT_EQ(s->min_clearance, s->obstacle_clearance[0]);

  std::vector<WorldObstacle> obs = s->obstacles;
  obs[0].center += Vec3(0.01, 0, 0);  // toward the arm on one side, 1 cm
  const uint64_t n = worker.Submit([&](WorkerCommand* c) { c->obstacles = obs; });
  const SnapPtr applied =
      WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= n; });
  // Measured in the state of a snapshot from after the move.
  const SnapPtr moved =
      WaitFor(worker, [&](const Snapshot& x) { return x.clearance_seq >= applied->seq; });
  ASSERT_GE(moved->clearance_seq, applied->seq);
  worker.Stop();
  ASSERT_EQ(moved->cycle, s->cycle);  // still paused
  EXPECT_LT(moved->obstacle_clearance[0], s->obstacle_clearance[0] - 0.005);
  EXPECT_NEAR(moved->obstacle_clearance[0], ExactClearances(*moved)[0], 1e-6);
}

// Every snapshot's clearance to a scene obstacle is the exact distance for the arm and the
// obstacles of the snapshot it names (clearance_seq: measured off the cycle, a few milliseconds
// earlier), while the arm reaches into tube-reach's tube, the operator drags the tube (a mesh)
// back and forth and a box stands beside the arm (docs/ARCHITECTURE.md, Threads).
TEST(PlannerWorkerTest, SceneClearanceIsExactForTheSnapshotItNamesWhileArmAndObstacleMove) {
  Scenario sc = LoadScenario("tube-reach");
  sc.obstacles.push_back(
      WorldObstacle::Of(BoxShape{Vec3(0.03, 0.03, 0.03)}, Vec3(-0.07, 0.0, 0.25)));
  PlannerWorker worker(sc, WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  worker.Submit([](WorkerCommand* c) { c->speed = 4.0; });
  // From t = 1 s the target moves up the tube's axis: the arm moves.
  const SnapPtr first = WaitFor(
      worker, [](const Snapshot& s) { return s.time_s >= 1.5; }, 60000ms);
  ASSERT_GE(first->time_s, 1.5);
  std::map<uint64_t, SnapPtr> seen;  // every snapshot seen, by number
  const Vec3 c0 = first->obstacles[0].center;
  for (int i = 0; i < 240; ++i) {
    if (i % 3 == 0) {
      const int k = i / 3;  // the tube up to 4 mm along x and back
      std::vector<WorldObstacle> obs = first->obstacles;
      obs[0].center = c0 + Vec3(1e-4 * (k < 40 ? k : 80 - k), 0, 0);
      obs[0].dragged = true;
      worker.Submit([&](WorkerCommand* c) {
        c->obstacles = obs;
        c->drag = true;
      });
    }
    std::this_thread::sleep_for(1ms);
    const SnapPtr s = worker.Latest();
    seen[s->seq] = s;
  }
  worker.Stop();
  int checked = 0;
  uint64_t lag = 0;
  std::map<uint64_t, int> measured;  // clearance_seq -> snapshots carrying it
  double lo = 1e9, hi = -1e9;
  for (const auto& [seq, s] : seen) {
    ASSERT_EQ(s->obstacles.size(), 2u);
    if (s->clearance_seq == 0) continue;
    ASSERT_LE(s->clearance_seq, seq);
    lag = std::max(lag, seq - s->clearance_seq);
    ++measured[s->clearance_seq];
    EXPECT_EQ(s->min_clearance, std::min(s->obstacle_clearance[0], s->obstacle_clearance[1]));
    const auto of = seen.find(s->clearance_seq);
    if (of == seen.end()) continue;  // the measured snapshot was not among those polled
    const std::vector<double> exact = ExactClearances(*of->second, /*broad_phase=*/true);
    ASSERT_EQ(exact.size(), 2u);
    for (int b = 0; b < 2; ++b) {
      EXPECT_NEAR(s->obstacle_clearance[b], exact[b], 1e-6) << "snapshot " << seq << " " << b;
    }
    lo = std::min(lo, s->obstacle_clearance[0]);
    hi = std::max(hi, s->obstacle_clearance[0]);
    ++checked;
  }
  std::printf("%zu snapshots, %d checked, %zu measurements, lag up to %llu snapshots\n",
              seen.size(), checked, measured.size(), static_cast<unsigned long long>(lag));
  EXPECT_GT(checked, 10);
  EXPECT_GT(measured.size(), 5u);  // refreshed all along
  EXPECT_GT(hi - lo, 1e-4);        // the tube's clearance did change along the way
  EXPECT_GT((seen.rbegin()->second->tip - first->tip).norm(), 1e-4);  // and the arm moved
}

// A mesh's scale edited in the Controls panel (the GUI loads its file again at the new scale,
// GuiPanels::DrawMeshScale) reaches the planner like a box's size: through the obstacle set of
// a command. tube-reach's tube at 1.1 widens by 4.5 mm around the arm; the snapshot says so.
TEST(PlannerWorkerTest, AMeshScaleEditReachesTheWorldAndItsClearance) {
  WorkerOptions opt;
  opt.paused = true;
  PlannerWorker worker(LoadScenario("tube-reach"), opt);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  const SnapPtr s = WaitFor(worker, [](const Snapshot& s) { return s.clearance_seq > 0; });
  ASSERT_EQ(s->obstacles.size(), 1u);
  ASSERT_GT(s->clearance_seq, 0u);
  std::vector<WorldObstacle> obs = s->obstacles;
  MeshShape& tube = std::get<MeshShape>(obs[0].shape);
  tube.scale = 1.1;
  tube.triangles = LoadTriangleMesh(tube.file, 1.1);
  const uint64_t n = worker.Submit([&](WorkerCommand* c) { c->obstacles = obs; });
  // A measurement in the new scene layout: of the rescaled tube.
  const SnapPtr after = WaitFor(
      worker, [&](const Snapshot& x) { return x.applied_command >= n && x.clearance_seq > 0; });
  worker.Stop();
  ASSERT_GE(after->applied_command, n);
  ASSERT_GT(after->clearance_seq, 0u);
  EXPECT_EQ(std::get<MeshShape>(after->obstacles[0].shape).scale, 1.1);
  EXPECT_EQ(std::get<MeshShape>(after->obstacles[0].shape).triangles, tube.triangles);
  EXPECT_EQ(MeshScaleOf(after->scenario->obstacles[0]), 1.1);  // what a save writes
  EXPECT_NEAR(after->obstacle_clearance[0], ExactClearances(*after, true)[0], 1e-6);
  EXPECT_GT(after->obstacle_clearance[0], s->obstacle_clearance[0] + 0.003);
}

// `sim: {estimate: observer}` works in the GUI's worker as in `tendril run`: the planner plans on
// the observer, and the snapshot carries its report and its backbone; without it, the model.
TEST(PlannerWorkerTest, PlansOnTheScenariosEstimator) {
  for (EstimateMode mode : {EstimateMode::kModel, EstimateMode::kObserver}) {
    Scenario sc = A1();
    sc.sim.estimate = mode;
    PlannerWorker worker(sc, WorkerOptions());
    std::string error;
    ASSERT_TRUE(worker.Start(&error)) << error;
    const SnapPtr s = WaitFor(worker, [](const Snapshot& s) { return s.time_s > 0.05; });
    worker.Stop();
    EXPECT_STREQ(s->estimate.mode, EstimateModeName(mode));
    if (mode == EstimateMode::kObserver) {
      EXPECT_GT(s->estimate.sigma, 0.0);
      ASSERT_EQ(s->estimated_backbone.size(), s->backbone.size());
      // The ideal plant: the observer's belief is the encoders' body to well under a millimetre.
      EXPECT_LT((s->estimated_backbone.back() - s->backbone.back()).norm(), 1e-3);
    } else {
      EXPECT_EQ(s->estimate.sigma, 0.0);
      EXPECT_TRUE(s->estimated_backbone.empty());
    }
    ExpectConsistent(*s);
  }
}

// A moving obstacle the operator holds stays put while the simulation runs; dropped, it moves
// on at its velocity from the drop; a reset starts the world as edited (from t = 0).
TEST(PlannerWorkerTest, HeldObstacleStaysAndMovesOnFromTheDrop) {
  WorkerOptions opt;
  opt.paused = true;
  PlannerWorker worker(A1(), opt);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  uint64_t n = worker.Submit([](WorkerCommand* c) { c->steps = 100; });
  SnapPtr s = WaitFor(worker, [&](const Snapshot& s) { return s.cycle >= 100; });
  ASSERT_EQ(s->cycle, 100);

  const Vec3 v(0.0, 0.02, 0.0);
  const Vec3 held = s->tip + Vec3(0.05, 0, 0);
  std::vector<WorldObstacle> obs = s->obstacles;
  obs[0].center = held;
  obs[0].velocity = v;
  obs[0].dragged = true;
  n = worker.Submit([&](WorkerCommand* c) {
    c->obstacles = obs;
    c->drag = true;
    c->steps = 50;
  });
  s = WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= n && x.cycle >= 150; });
  ASSERT_EQ(s->cycle, 150);
  EXPECT_EQ(s->obstacles[0].center, held);  // 50 ms later, still in the operator's hand
  EXPECT_EQ(s->obstacles[0].motion(), ObstacleMotion::kDragged);

  obs[0].dragged = false;  // the drop
  n = worker.Submit([&](WorkerCommand* c) {
    c->obstacles = obs;
    c->steps = 50;
  });
  s = WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= n && x.cycle >= 200; });
  ASSERT_EQ(s->cycle, 200);
  EXPECT_NEAR((s->obstacles[0].center - (held + 0.05 * v)).norm(), 0, 1e-12);
  EXPECT_EQ(s->obstacles[0].motion(), ObstacleMotion::kConstantVelocity);

  // Reset: the edited obstacle is where its edited motion puts it at t = 0.
  n = worker.Submit([](WorkerCommand* c) { c->reset = true; });
  s = WaitFor(worker, [&](const Snapshot& s) { return s.applied_command >= n; });
  worker.Stop();
  ASSERT_EQ(s->cycle, 0);
  EXPECT_NEAR((s->obstacles[0].center - (held - 0.15 * v)).norm(), 0, 1e-12);
  EXPECT_EQ(s->scenario->obstacles[0].center, s->obstacles[0].center);
}

TEST(PlannerWorkerTest, PauseStepResetAndSpeed) {
  WorkerOptions opt;
  opt.paused = true;
  PlannerWorker worker(A1(), opt);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(worker.Latest()->cycle, 0);
  EXPECT_TRUE(worker.Latest()->paused);

  worker.Submit([](WorkerCommand* c) { c->steps = 5; });
  SnapPtr s = WaitFor(worker, [](const Snapshot& s) { return s.cycle >= 5; });
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(worker.Latest()->cycle, 5);

  // Double speed: two simulation steps per loop on average, counted from the first snapshot
  // with the new speed (the paused loops before it ran no steps).
  const uint64_t fast = worker.Submit([](WorkerCommand* c) {
    c->paused = false;
    c->speed = 2.0;
  });
  const SnapPtr s0 = WaitFor(worker, [&](const Snapshot& s) { return s.applied_command >= fast; });
  s = WaitFor(worker, [](const Snapshot& s) { return s.cycle > 400; });
  EXPECT_GT(static_cast<double>(s->cycle - s0->cycle) / (s->timing.loops - s0->timing.loops), 1.5);
  EXPECT_DOUBLE_EQ(s->speed, 2.0);

  const uint64_t n = worker.Submit([](WorkerCommand* c) {
    c->reset = true;
    c->paused = true;
  });
  s = WaitFor(worker, [&](const Snapshot& s) { return s.applied_command >= n; });
  worker.Stop();
  EXPECT_EQ(s->cycle, 0);
  EXPECT_TRUE(s->paused);
  EXPECT_EQ(s->q, s->scenario->initial_q);
}

TEST(PlannerWorkerTest, HoldStopsMotionUntilRearmed) {
  PlannerWorker worker(A1(), WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  // Move the target so that the arm is moving when HOLD comes.
  const SnapPtr s0 = WaitFor(worker, [](const Snapshot& s) { return s.time_s > 0.02; });
  TargetMotion t;
  t.mode = TargetMode::kStatic;
  t.position = s0->target + Vec3(0.03, 0, 0);
  worker.Submit([&](WorkerCommand* c) { c->target = t; });
  WaitFor(worker, [&](const Snapshot& s) { return s.time_s > s0->time_s + 0.2; });

  worker.Submit([](WorkerCommand* c) { c->hold = true; });
  const SnapPtr held = WaitFor(worker, [](const Snapshot& s) { return s.holding; });
  ASSERT_TRUE(held->holding);
  ASSERT_FALSE(held->events.empty());
  EXPECT_EQ(held->events.back().cause, HoldCause::kOperatorHold);
  EXPECT_STREQ(held->events.back().name(), "operator-hold");
  // Velocities ramp to zero (0.5 m/s^2 from at most 0.02 m/s: 40 ms); then q stays put.
  const SnapPtr a =
      WaitFor(worker, [&](const Snapshot& s) { return s.time_s > held->time_s + 0.1; });
  const SnapPtr b = WaitFor(worker, [&](const Snapshot& s) { return s.time_s > a->time_s + 0.1; });
  EXPECT_LT((a->q - b->q).norm(), 1e-9);

  worker.Submit([](WorkerCommand* c) { c->rearm = true; });
  const SnapPtr armed = WaitFor(worker, [](const Snapshot& s) { return !s.holding; });
  const SnapPtr moving =
      WaitFor(worker, [&](const Snapshot& s) { return s.time_s > armed->time_s + 0.1; });
  worker.Stop();
  EXPECT_FALSE(moving->holding);
  EXPECT_EQ(moving->events.back().kind, EventKind::kRearm);
  EXPECT_GT((moving->q - b->q).norm(), 1e-6);
}

// A plant that holds by itself and takes `polls` polls to re-arm, or refuses.
class SlowRearmPlant : public SimulatedPlant {
 public:
  SlowRearmPlant(const RobotModel& m, const VecQ& q, int polls, bool refuse)
      : SimulatedPlant(m, q), polls_(polls), refuse_(refuse) {}
  bool held() const override { return held_; }
  void RequestRearm() override {
    ++requests;
    left_ = polls_;
  }
  RearmProgress PollRearm(std::string* error) override {
    ++polled;
    if (left_-- > 0) return RearmProgress::kPending;
    if (refuse_) {
      *error = "no valid frame";
      return RearmProgress::kRefused;
    }
    held_ = false;
    return RearmProgress::kDone;
  }
  int requests = 0, polled = 0;

 private:
  int polls_, left_ = 0;
  bool refuse_;
  bool held_ = true;
};

// Re-arm is one request polled between cycles (app/plant/rearm.h): the simulation stays held
// and keeps stepping while the plant works on it; it leaves HOLD only once the plant is done.
TEST(RearmTest, ARequestIsPolledBetweenCyclesUntilThePlantIsDone) {
  const Scenario sc = A1();
  auto owned = std::make_unique<SlowRearmPlant>(sc.robot, sc.initial_q, 5, false);
  SlowRearmPlant* plant = owned.get();
  Simulation sim(sc, std::move(owned));
  ASSERT_TRUE(sim.Start(nullptr));
  sim.Hold(HoldCause::kDriveFault, "drive 2 fault");
  Rearm rearm;
  rearm.Request(&sim);
  rearm.Request(&sim);  // a second press while pending asks nothing new
  EXPECT_EQ(plant->requests, 1);
  int cycles = 0;
  Rearm::State state = Rearm::State::kPending;
  while (state == Rearm::State::kPending && cycles < 100) {
    EXPECT_TRUE(sim.holding());
    sim.Step();
    ++cycles;
    state = rearm.Poll(&sim);
  }
  EXPECT_EQ(state, Rearm::State::kDone);
  EXPECT_EQ(cycles, 6);  // five pending polls, then done: one poll per cycle
  EXPECT_FALSE(sim.holding());
  EXPECT_FALSE(rearm.pending());
  EXPECT_EQ(rearm.message(), "motion re-armed by the operator");
  EXPECT_EQ(rearm.Poll(&sim), Rearm::State::kIdle);

  // Refused: still held, the reason in the message; a plant that is not held is not asked.
  auto refusing = std::make_unique<SlowRearmPlant>(sc.robot, sc.initial_q, 1, true);
  SlowRearmPlant* r = refusing.get();
  Simulation held(sc, std::move(refusing));
  ASSERT_TRUE(held.Start(nullptr));
  held.Hold(HoldCause::kTrackerLost, "no frames");
  rearm.Request(&held);
  EXPECT_EQ(rearm.Poll(&held), Rearm::State::kPending);
  EXPECT_EQ(rearm.Poll(&held), Rearm::State::kRefused);
  EXPECT_TRUE(held.holding());
  EXPECT_EQ(rearm.message(), "refused by the devices: no valid frame");
  EXPECT_EQ(r->polled, 2);

  Simulation plain(sc);  // the simulated plant never holds by itself
  ASSERT_TRUE(plain.Start(nullptr));
  rearm.Request(&plain);
  EXPECT_EQ(rearm.Poll(&plain), Rearm::State::kNothing);
  plain.Hold(HoldCause::kOperatorHold, "stop");
  rearm.Request(&plain);
  EXPECT_EQ(rearm.Poll(&plain), Rearm::State::kDone);
  EXPECT_FALSE(plain.holding());
}

TEST(PlannerWorkerTest, ConcurrentProducersAndConsumersStopCleanly) {
  PlannerWorker worker(A1(), WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  std::atomic<bool> done{false};
  // Two producers edit parameters, the target and the obstacles; two consumers read.
  auto producer = [&](int id) {
    int i = 0;
    while (!done.load()) {
      const SnapPtr s = worker.Latest();
      worker.Submit([&](WorkerCommand* c) {
        PlannerParams p = s->params;
        p.k = 4.0 + (i % 3);
        c->params = p;
        TargetMotion t;
        t.mode = id == 0 ? TargetMode::kCircle : TargetMode::kLine;
        t.position = s->target;
        t.end = s->target + Vec3(0.01, 0, 0);
        c->target = t;
        std::vector<WorldObstacle> obs = s->obstacles;
        if (!obs.empty()) *RadiusOf(&obs[0].shape) = 0.008 + 0.001 * (i % 4);
        c->obstacles = obs;
        c->speed = 0.5 + (i % 3) * 0.5;
      });
      ++i;
      std::this_thread::sleep_for(300us);
    }
  };
  double sum = 0;
  auto consumer = [&](double* out) {
    while (!done.load()) {
      const SnapPtr s = worker.Latest();
      ExpectConsistent(*s);
      for (const Vec3& p : s->backbone) *out += p.z();
      std::this_thread::sleep_for(500us);
    }
  };
  double sum2 = 0;
  std::thread p0(producer, 0), p1(producer, 1), c0(consumer, &sum), c1(consumer, &sum2);
  std::this_thread::sleep_for(400ms);
  worker.Stop();  // stops while the others still run
  std::this_thread::sleep_for(20ms);
  done = true;
  p0.join();
  p1.join();
  c0.join();
  c1.join();
  EXPECT_GT(sum + sum2, 0);
  EXPECT_FALSE(worker.running());
}

}  // namespace
}  // namespace tendril::app

namespace tendril::app {
namespace {

// The Plant panel's switch: simulated -> emulated prototype (serial links to the built-in
// emulators) only at rest, HOLD until re-armed, then the planner drives the devices; a
// three-segment robot is refused and keeps its simulated plant.
TEST(PlannerWorkerTest, SwitchesToTheEmulatedPrototypeOnlyAtRest) {
  Scenario sc = LoadScenario("e-prototype-line");
  WorkerOptions o;
  o.paused = true;
  PlannerWorker worker(sc, o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  worker.Submit([](WorkerCommand* c) { c->plant = "emulator"; });
  const SnapPtr sw = WaitFor(worker, [](const Snapshot& s) { return s.plant != "sim"; });
  ASSERT_NE(sw->plant, "sim") << (sw->events.empty() ? "" : sw->events.back().detail);
  EXPECT_TRUE(sw->holding);
  EXPECT_NE(sw->plant_devices.find("/dev/pts/"), std::string::npos);
  TargetMotion away;  // 2 cm off the tip, so that k = 0.1 moves the tendons noticeably
  away.mode = TargetMode::kStatic;
  away.position = sw->tip + Vec3(0.0, 0.02, 0.0);
  worker.Submit([&](WorkerCommand* c) {
    c->paused = false;
    c->rearm = true;
    c->target = away;
  });
  const SnapPtr armed = WaitFor(worker, [](const Snapshot& s) { return !s.holding; });
  ASSERT_FALSE(armed->holding);
  const SnapPtr later = WaitFor(
      worker, [&](const Snapshot& s) { return s.time_s > armed->time_s + 1.0; }, 8000ms);
  EXPECT_GT((later->q - armed->q).norm(), 1e-4) << "no motion through the serial links";
  EXPECT_GT(later->link.tracker_frames, 20u);  // ~40 Hz tracker over more than a second
  EXPECT_GT(later->link.motor_commands, later->link.tracker_frames);
  worker.Stop();

  PlannerWorker three(A1(), o);
  ASSERT_TRUE(three.Start(&error)) << error;
  three.Submit([](WorkerCommand* c) { c->plant = "emulator"; });
  const SnapPtr refused = WaitFor(three, [](const Snapshot& s) {
    return !s.events.empty() && s.events.back().kind == EventKind::kPlant;
  });
  EXPECT_EQ(refused->plant, "sim");
  ASSERT_FALSE(refused->events.empty());
  EXPECT_NE(refused->events.back().detail.find("refused"), std::string::npos);
  three.Stop();
}

// What the Plant panel shows (docs/DEVICES.md, Timing): the device links' counts and ages and,
// while held, the fault that latched the HOLD with its time and how to re-arm; the session's
// recording carries the link counts, the simulated plant's none.
TEST(PlannerWorkerTest, SnapshotsCarryTheLinkAndWhyItHolds) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  Scenario sc = LoadScenario("e-prototype-line");
  WorkerOptions o;
  o.record_path = tmp_dir.File("worker_link.trec");
  PlannerWorker worker(sc, o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  const SnapPtr sim = worker.Latest();
  EXPECT_EQ(sim->link.drive_state_age_ms, -1);  // the simulated plant has no links
  EXPECT_EQ(sim->hold.cause, HoldCause::kNone);
  worker.Submit([](WorkerCommand* c) { c->hold = true; });
  const SnapPtr stopped =
      WaitFor(worker, [](const Snapshot& s) { return s.hold.cause != HoldCause::kNone; });
  ASSERT_TRUE(stopped->holding);
  EXPECT_EQ(stopped->hold.cause, HoldCause::kOperatorHold);
  EXPECT_GE(stopped->hold.detected_s, sim->time_s);
  EXPECT_LE(stopped->hold.detected_s, stopped->time_s);
  EXPECT_NE(std::string(RearmHint(stopped->hold.cause)).find("RE-ARM"), std::string::npos);
  // HOLD ramps to zero; then the switch, which leaves the system held.
  std::this_thread::sleep_for(300ms);
  worker.Submit([](WorkerCommand* c) { c->plant = "emulator"; });
  const SnapPtr sw = WaitFor(
      worker, [](const Snapshot& s) { return s.plant != "sim" && s.link.drive_state_age_ms >= 0; },
      20000ms);
  ASSERT_NE(sw->plant, "sim") << (sw->events.empty() ? "" : sw->events.back().detail);
  EXPECT_TRUE(sw->holding);
  EXPECT_EQ(sw->hold.cause, HoldCause::kPlantSwitch);  // the HOLD's cause, not a fault
  for (const LoggedEvent& e : sw->events) EXPECT_NE(e.cause, HoldCause::kPlantSwitch);
  EXPECT_NE(std::string(sw->hold.detail).find("prototype"), std::string::npos) << sw->hold.detail;
  EXPECT_DOUBLE_EQ(sw->drive_stale_limit_ms, sc.robot.drives.stale_limit * 1e3);
  worker.Submit([](WorkerCommand* c) { c->rearm = true; });
  const SnapPtr armed = WaitFor(
      worker, [](const Snapshot& s) { return !s.holding; }, 20000ms);
  ASSERT_FALSE(armed->holding) << (armed->events.empty() ? "" : armed->events.back().detail);
  EXPECT_EQ(armed->hold.cause, HoldCause::kNone);
  EXPECT_EQ(armed->hold.detected_s, -1);
  const SnapPtr later = WaitFor(
      worker, [&](const Snapshot& s) { return s.time_s > armed->time_s + 1.2; }, 20000ms);
  EXPECT_GT(later->link.tracker_frames, 0u);
  EXPECT_GE(later->link.tracker_age_ms, 0);
  EXPECT_GE(later->link.drive_state_age_ms, 0);
  EXPECT_GT(later->link.drive_max_state_age_ms, 0);
  worker.Stop();

  const Recording rec = LoadRecording(o.record_path);
  // One a simulated second on the device plant and its last counts when it stopped.
  ASSERT_GE(rec.links.size(), 2u);
  EXPECT_GE(rec.links.front().time, sw->time_s);
  const RecordedLink& last = rec.links.back();
  EXPECT_GE(last.stats.tracker_frames, later->link.tracker_frames);
  EXPECT_GE(last.stats.motor_commands, later->link.motor_commands);
  EXPECT_EQ(last.cycle_index, rec.cycles.size());
  for (size_t i = 1; i < rec.links.size(); ++i) {
    EXPECT_GE(rec.links[i].stats.motor_commands, rec.links[i - 1].stats.motor_commands);
  }
}

// A GUI session that loads a robot of another dof mid-way: the recording names the new scenario
// before its first cycle, and every cycle reads back with its own robot's dof.
// A1 run by a recording worker: 50 cycles, then `edit`, then 50 more cycles (of whatever the
// edit made); returns what it recorded.
Recording RecordWorker(const std::string& name, const std::function<void(WorkerCommand*)>& edit) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  WorkerOptions o;
  o.record_path = tmp_dir.File(name);
  PlannerWorker worker(A1(), o);
  std::string error;
  EXPECT_TRUE(worker.Start(&error)) << error;
  WaitFor(worker, [](const Snapshot& s) { return s.cycle >= 50; });
  const uint64_t n = worker.Submit(edit);
  WaitFor(worker, [&](const Snapshot& s) { return s.applied_command >= n && s.cycle >= 50; });
  worker.Stop();
  return LoadRecording(o.record_path);
}

TEST(PlannerWorkerTest, RecordsTheScenarioItLoads) {
  auto next = std::make_shared<const Scenario>(LoadScenario("e-prototype-line"));
  const Recording rec = RecordWorker("worker_load.trec", [&](WorkerCommand* c) { c->load = next; });
  ASSERT_EQ(rec.scenarios.size(), 2u);
  EXPECT_EQ(rec.scenarios[0].name, "a1-moving-obstacles");
  EXPECT_EQ(rec.scenarios[1].name, "e-prototype-line");
  EXPECT_EQ(rec.scenarios[1].dof, 9);
  const size_t first = rec.scenarios[1].first_cycle;
  ASSERT_GE(first, 50u);
  ASSERT_GE(rec.cycles.size(), first + 50);
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    ASSERT_EQ(rec.cycles[i].q.size(), i < first ? 15 : 9) << "cycle " << i;
  }
  // The new simulation starts at t = 0; the old one had run on.
  EXPECT_GT(rec.cycles[first - 1].time, 0.0);
  EXPECT_EQ(rec.cycles[first].time, 0.0);
  EXPECT_EQ(rec.scenarios[1].time, 0.0);
  bool load_event = false;
  for (const RecordedEvent& e : rec.events) {
    if (e.kind != EventKind::kLoad) continue;
    load_event = true;
    EXPECT_EQ(e.cycle_index, first);
    EXPECT_EQ(e.detail, "e-prototype-line");
  }
  EXPECT_TRUE(load_event);
}

TEST(PlannerWorkerTest, RecordsWhatAParameterChangeChanged) {
  PlannerParams p = A1().planner;
  p.rho0 = 0.0375;
  const Recording rec = RecordWorker("worker_param.trec", [&](WorkerCommand* c) { c->params = p; });
  std::string detail;
  for (const RecordedEvent& e : rec.events) {
    if (e.kind == EventKind::kParam) detail = e.detail;
  }
  EXPECT_EQ(detail, "rho0 0.025 -> 0.0375");
  // And the values themselves, from the cycle after the change on.
  ASSERT_EQ(rec.params.size(), 1u);
  EXPECT_EQ(rec.params[0].params.rho0, 0.0375);
  EXPECT_EQ(DescribeParamChanges(p, rec.params[0].params), "no change");
  ASSERT_GT(rec.cycles.size(), rec.params[0].first_cycle);
  EXPECT_EQ(rec.ParamsAt(rec.cycles.size() - 1, A1().planner).rho0, 0.0375);
}

// One worker run of `sc` for CyclesAllocateNothingWhileRecordingAndPublishing: `warm` loops,
// then `loops` counted.
void ExpectCyclesAllocateNothing(const Scenario& sc, const std::string& name, long long warm,
                                 long long loops) {
  SCOPED_TRACE(name);
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  std::atomic<long long> worker_allocations{-1};
  std::atomic<long long> worker_loops{0};
  WorkerOptions o;
  o.record_path = tmp_dir.File("worker_alloc_" + name + ".trec");
  o.after_cycle = [&] {
    worker_allocations.store(ThreadAllocationCount(), std::memory_order_relaxed);
    worker_loops.fetch_add(1, std::memory_order_relaxed);
  };
  PlannerWorker worker(sc, o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;

  std::atomic<bool> stop{false};
  std::atomic<long long> reads{0};
  std::thread reader([&] {
    double sum = 0;
    while (!stop.load()) {
      const SnapPtr s = worker.Latest();
      for (const Vec3& p : s->backbone) sum += p.z();
      sum += s->min_clearance + static_cast<double>(s->events.size());
      reads.fetch_add(1);
      std::this_thread::sleep_for(3ms);
    }
    EXPECT_TRUE(std::isfinite(sum));
  });

  const auto loops_reached = [&](long long n) {
    const auto end = std::chrono::steady_clock::now() + 60s;  // a loaded machine, TSan
    while (worker_loops.load() < n && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(5ms);
    }
    return worker_loops.load() >= n;
  };
  const bool warmed = loops_reached(warm);  // every pooled snapshot filled at least once
  const long long loops0 = worker_loops.load();
  const long long allocations0 = worker_allocations.load();
  const bool measured = warmed && loops_reached(loops0 + loops);
  const long long loops1 = worker_loops.load();
  const long long allocations1 = worker_allocations.load();
  const SnapPtr last = worker.Latest();
  stop.store(true);
  reader.join();
  worker.Stop();
  ASSERT_TRUE(measured);

  EXPECT_EQ(allocations1 - allocations0, 0) << "over " << (loops1 - loops0) << " worker cycles";
  EXPECT_GT(reads.load(), 100);
  // Snapshots went out all along (250 Hz, at least one per loop when loops are slower).
  EXPECT_GT(static_cast<long long>(last->seq), (warm + loops) / 8);
  for (size_t b = 0; b < last->obstacles.size(); ++b) {
    EXPECT_TRUE(std::isfinite(last->obstacle_clearance[b])) << b;
  }
  // The recording was written (by its own thread) and holds every cycle that ran.
  const Recording rec = LoadRecording(o.record_path);
  EXPECT_FALSE(rec.truncated);
  EXPECT_GE(static_cast<long long>(rec.cycles.size()), loops1 - 1);
}

// The real-time path (docs/ARCHITECTURE.md, Threads): once warm, the worker thread allocates
// nothing in its cycles, with a recording being written and a UI-like reader taking every
// snapshot it can and holding each for a few milliseconds (so pooled snapshots are recycled
// while others are held). With a box beside the arm, and in tube-reach's tube: the snapshots'
// exact scene clearances allocate nothing either.
TEST(PlannerWorkerTest, CyclesAllocateNothingWhileRecordingAndPublishing) {
  WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.03, 0.03, 0.03)}, Vec3(0.12, 0.12, 0.15));
  Scenario a1 = A1();
  a1.obstacles.push_back(box);
  ExpectCyclesAllocateNothing(a1, "a1-box", 500, 1500);
  Scenario tube = LoadScenario("tube-reach");
  box.center = Vec3(-0.07, 0.0, 0.25);
  tube.obstacles.push_back(box);
  ExpectCyclesAllocateNothing(tube, "tube-box", 300, 500);  // heavier cycles: fewer
}

// A GUI-like session that drags a mesh and a box, recorded: what the replay draws for each
// cycle (RecordedWorld, as `tendril replay` builds its frames) is the session's world, obstacle
// for obstacle by id, pose for pose (docs/CONVENTIONS.md, Recordings: the obstacle table).
TEST(PlannerWorkerTest, ARecordedDragOfAMeshAndABoxReplaysPoseForPose) {
  Scenario sc = LoadScenario("tube-reach");
  ASSERT_EQ(sc.obstacles.size(), 1u);
  ASSERT_EQ(sc.obstacles[0].kind(), ObstacleKind::kMesh);
  WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.03, 0.02, 0.01)}, Vec3(0.12, 0.12, 0.15));
  box.rpy = Vec3(0, 0.3, 0.2);
  sc.obstacles.push_back(box);
  std::string dir = ::testing::TempDir() + "/worker-drag-XXXXXX";
  ASSERT_NE(mkdtemp(dir.data()), nullptr);
  WorkerOptions o;
  o.record_path = dir + "/drag.trec";
  PlannerWorker worker(sc, o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  SnapPtr s = WaitFor(worker, [](const Snapshot& x) { return x.time_s > 0.02; });
  std::vector<SnapPtr> seen;
  for (int step = 0; step < 8; ++step) {
    std::vector<WorldObstacle> obs = s->obstacles;
    WorldObstacle& held = obs[step % 2];  // the mesh, then the box, ...
    held.center += Vec3(0.002, -0.001, 0.0005 * step);
    held.dragged = true;
    const bool drop = step >= 6;
    const uint64_t id = worker.Submit([&](WorkerCommand* c) {
      c->obstacles = obs;
      c->drag = !drop;
    });
    const SnapPtr applied =
        WaitFor(worker, [&](const Snapshot& x) { return x.applied_command >= id; });
    s = WaitFor(worker, [&](const Snapshot& x) { return x.cycle >= applied->cycle + 5; });
    seen.push_back(s);
  }
  worker.Stop();

  const Recording rec = LoadRecording(o.record_path);
  ASSERT_FALSE(rec.tables.empty());
  const Scenario part = LoadRecordedScenario(rec.scenarios[0]);
  RecordedWorld replay;
  for (const SnapPtr& snap : seen) {
    const size_t i = static_cast<size_t>(snap->cycle) - 1;  // the cycle the snapshot shows
    ASSERT_LT(i, rec.cycles.size());
    EXPECT_NEAR(rec.cycles[i].time, snap->time_s, 1.5e-3);
    const std::vector<WorldObstacle> drawn = replay.At(rec, i, part);
    ASSERT_EQ(drawn.size(), snap->obstacles.size());
    for (size_t b = 0; b < drawn.size(); ++b) {
      const WorldObstacle& live = snap->obstacles[b];
      EXPECT_EQ(drawn[b].id, live.id);
      ASSERT_EQ(drawn[b].kind(), live.kind());
      EXPECT_EQ(drawn[b].center, live.center) << "cycle " << i << " obstacle " << b;
      EXPECT_EQ(drawn[b].rpy, live.rpy);
      EXPECT_EQ(drawn[b].Describe(), live.Describe());  // every number of the shape
      if (const auto* mesh = std::get_if<MeshShape>(&live.shape)) {
        const MeshShape& drawn_mesh = std::get<MeshShape>(drawn[b].shape);
        ASSERT_TRUE(drawn_mesh.triangles);
        EXPECT_EQ(drawn_mesh.triangles->num_triangles(), mesh->triangles->num_triangles());
        EXPECT_EQ(drawn_mesh.triangles->box().hi, mesh->triangles->box().hi);
      }
    }
  }
  EXPECT_TRUE(replay.warning().empty()) << replay.warning();
  // The drops are described by kind and size, each obstacle by its id.
  int described = 0;
  for (const RecordedEvent& e : rec.events) {
    if (e.kind != EventKind::kObstacles) continue;
    EXPECT_NE(e.detail.find("#0 mesh"), std::string::npos) << e.detail;
    EXPECT_NE(e.detail.find("#1 box 0.0300 x 0.0200 x 0.0100"), std::string::npos) << e.detail;
    ++described;
  }
  EXPECT_GE(described, 1);
  std::filesystem::remove_all(dir);
}

// A reach-benchmark task (as tests/core/guide_loop_test.cc) in guided mode, for the worker.
Scenario GuidedTask(std::uint64_t seed) {
  const Scenario base = ReachBaseScenario();
  Scenario sc =
      ReachTaskScenario(base, GenerateReachTask(base.robot, base.planner, base.initial_q, seed));
  SetReachMode(ReachMode::kGuided, &sc.planner);
  return sc;
}

// With guide: global the worker plans on its guide thread (docs/CONVENTIONS.md, Global guide: in
// the loop) and the arm reaches a target that the reactive planner alone does not (the trap task).
TEST(PlannerWorkerGuide, PlansOnItsGuideThreadAndReaches) {
  PlannerWorker worker(GuidedTask(1000003), WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  worker.Submit([](WorkerCommand* c) { c->speed = 4.0; });
  const SnapPtr s = WaitFor(
      worker, [](const Snapshot& s) { return s.guide.following && s.tip_error < kReachTolerance; },
      300000ms);
  worker.Stop();
  std::printf("guided worker: %d plans, last %.1f ms, reached at %.1f s: %s\n", s->guide.plans,
              s->guide.last_plan_ms, s->time_s, s->guide.message);
  EXPECT_TRUE(s->guide.active);
  EXPECT_TRUE(s->guide.following);
  EXPECT_GE(s->guide.plans, 1);
  EXPECT_GT(s->guide.tip_points, 1);
  EXPECT_LE(s->guide.tip_points, GuideView::kMaxTipPoints);
  // Ghost arms of the path, the last at its goal: where the tip curve ends.
  ASSERT_GT(s->guide.ghosts, 0);
  EXPECT_LT((TipPosition(s->scenario->robot, s->guide.ghost_q[s->guide.ghosts - 1]) -
             s->guide.tip_curve[s->guide.tip_points - 1])
                .norm(),
            1e-9);
  EXPECT_LT(s->tip_error, kReachTolerance);
  EXPECT_EQ(s->collisions, 0);
}

// An obstacle the operator drops onto the path makes the worker plan again.
TEST(PlannerWorkerGuide, ReplansWhenAnObstacleIsDroppedOntoThePath) {
  PlannerWorker worker(GuidedTask(1000002), WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  const SnapPtr first = WaitFor(
      worker, [](const Snapshot& s) { return s.guide.following; }, 300000ms);
  ASSERT_TRUE(first->guide.following);
  // Onto the tip's way, halfway along the path, away from the arm and the target.
  int k = first->guide.tip_points / 2;
  for (; k < first->guide.tip_points; ++k) {
    const Vec3& p = first->guide.tip_curve[k];
    if ((p - first->tip).norm() > 0.03 && (p - first->target).norm() > 0.03) break;
  }
  ASSERT_LT(k, first->guide.tip_points);
  std::vector<WorldObstacle> obs = first->obstacles;
  ASSERT_FALSE(obs.empty());
  obs[0].center = first->guide.tip_curve[k];
  obs[0].velocity = Vec3::Zero();
  const uint64_t moved = worker.Submit([&](WorkerCommand* c) { c->obstacles = obs; });
  const SnapPtr after = WaitFor(
      worker,
      [&](const Snapshot& s) {
        return s.applied_command >= moved && s.guide.plans > first->guide.plans &&
               s.guide.path_seq != first->guide.path_seq && s.guide.following;
      },
      300000ms);
  worker.Stop();
  std::printf("replan: %d -> %d plans: %s\n", first->guide.plans, after->guide.plans,
              after->guide.message);
  EXPECT_GT(after->guide.plans, first->guide.plans);
  EXPECT_NE(after->guide.path_seq, first->guide.path_seq);
  EXPECT_TRUE(after->guide.following);
}

// The GUI's default scenario has the guide on: the worker's guide thread plans and the arm
// reaches a target placed behind the demo's static obstacle (the end of the scenario's target
// line, straight behind obstacle 2 as seen from the start), clear of every obstacle.
TEST(PlannerWorkerGuide, DefaultScenarioReachesATargetBehindAnObstacle) {
  const Scenario demo = LoadScenario("wholebody-demo");
  ASSERT_EQ(demo.planner.guide, GuideMode::kGlobal);
  ASSERT_TRUE(demo.target.has_end);
  ASSERT_EQ(demo.obstacles.size(), 2u);
  const Vec3 tip0 = TipPosition(demo.robot, demo.initial_q);
  const Vec3 behind = demo.target.end;
  const Vec3 obstacle = demo.obstacles[1].center;  // static, between the start and `behind`
  ASSERT_LT((obstacle - tip0).cross(behind - tip0).norm() / (behind - tip0).norm(), 1e-3);
  ASSERT_LT((obstacle - tip0).norm(), (behind - tip0).norm());
  PlannerWorker worker(demo, WorkerOptions());
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  TargetMotion still;
  still.mode = TargetMode::kStatic;
  still.position = behind;
  const uint64_t placed = worker.Submit([&](WorkerCommand* c) {
    c->target = still;
    c->speed = 4.0;
  });
  const SnapPtr s = WaitFor(
      worker,
      [&](const Snapshot& s) {
        return s.applied_command >= placed && s.guide.following && s.tip_error < kReachTolerance;
      },
      300000ms);
  worker.Stop();
  std::printf(
      "demo, target behind obstacle 2: %d plans (%d failed), tip error %.2f mm at %.1f s, "
      "run clearance %.1f mm: %s\n",
      s->guide.plans, s->guide.failures, s->tip_error * 1e3, s->time_s, s->run_min_clearance * 1e3,
      s->guide.message);
  EXPECT_GE(s->guide.plans, 1);
  EXPECT_TRUE(s->guide.following);
  EXPECT_LT(s->tip_error, kReachTolerance);
  EXPECT_LT((s->target - behind).norm(), 1e-12);
  EXPECT_EQ(s->collisions, 0);
  EXPECT_GT(s->run_min_clearance, 0.0);
}

// Not a check (no timed assertions): the loop's timing over 20 s headless, with a recording
// and a reader, for docs/USER_GUIDE.md's Threads paragraph. Run it with
//   tendril_worker_tests --gtest_also_run_disabled_tests --gtest_filter=*Timing*
TEST(PlannerWorkerTiming, DISABLED_TwentySecondsHeadless) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  WorkerOptions o;
  o.record_path = tmp_dir.File("worker_timing.trec");
  o.realtime_priority = 10;  // as `tendril gui` asks (best effort)
  PlannerWorker worker(A1(), o);
  std::string error;
  ASSERT_TRUE(worker.Start(&error)) << error;
  const auto end = std::chrono::steady_clock::now() + 20s;
  double sum = 0;
  while (std::chrono::steady_clock::now() < end) {
    const SnapPtr s = worker.Latest();
    for (const Vec3& p : s->backbone) sum += p.z();
    std::this_thread::sleep_for(16ms);  // a 60 Hz UI
  }
  const WorkerTiming t = worker.Latest()->timing;
  worker.Stop();
  std::printf(
      "loops %lld achieved %.1f Hz period error p50 %.0f us p99 %.0f us max %.0f us "
      "overruns %lld cycle p99 %.0f us realtime %d memory locked %d (%g)\n",
      t.loops, t.achieved_hz, t.period_error_p50_us, t.period_error_p99_us, t.period_error_max_us,
      t.overruns, t.cycle_p99_us, t.realtime, t.memory_locked, sum);
}

}  // namespace
}  // namespace tendril::app
