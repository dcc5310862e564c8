// PlannerWorker's snapshots (docs/ARCHITECTURE.md, Threads): a pooled Snapshot filled in place,
// part by part. Every container keeps the capacity of the snapshot this slot carried before,
// so that a publication without a change of robot, world size or events allocates nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "app/worker/planner_worker.h"
#include "core/guide/ghost_waypoints.h"
#include "core/loop/run_metrics.h"

namespace tendril::app {

namespace {

// The guide's ghost arms (GuideView::ghost_q) of the path in effect, copied only when it changes
// (FillGuide has set path_seq and following).
void FillGuideGhosts(const Simulation& sim, GuideView* g) {
  if (g->ghost_seq == g->path_seq) return;  // the ghosts of this path are in place
  g->ghost_seq = g->path_seq;
  g->ghosts = 0;
  const std::shared_ptr<const GuidePath> path = sim.guide_path();
  if (!g->following || !path) return;
  int index[GuideView::kMaxGhosts];
  g->ghosts =
      GhostWaypoints(static_cast<int>(path->waypoints.size()), GuideView::kMaxGhosts, index);
  for (int k = 0; k < g->ghosts; ++k) {
    g->ghost_q[k] = path->waypoints[index[k]];  // fixed capacity: no allocation
  }
}

}  // namespace

std::shared_ptr<const Snapshot> PlannerWorker::MakeSnapshot(uint64_t seq) {
  Snapshot* s = pool_.Acquire();
  if (!s) return nullptr;
  FillSnapshot(seq, s);
  return pool_.Share(s);
}

void PlannerWorker::FillSnapshot(uint64_t seq, Snapshot* s) {
  s->seq = seq;
  FillState(s);
  FillWorld(s);
  FillDiagnostics(s);
  FillPlant(s);
  FillStatus(s);
  FillGuide(s);
  FillGuideGhosts(*sim_, &s->guide);
}

void PlannerWorker::FillState(Snapshot* s) {
  const Simulation& sim = *sim_;
  const RobotModel& robot = sim.robot();
  s->applied_command = applied_command_;
  s->time_s = sim.time();
  s->cycle = sim.cycle();
  s->scenario = LiveScenario();
  s->params = sim.params();

  // Kinematics of the state the planner saw this cycle.
  s->q = sim.reading().q;
  KinematicsWorkspace& kin = snapshot_kin_;
  UpdateKinematics(robot, s->q, &kin);
  s->tip = sim.reading().tip_measured ? sim.reading().tip
                                      : PointPosition(kin, kin.num_segments - 1, 1.0);
  s->target = target_motion_.mode == TargetMode::kScenario
                  ? sim.world().TargetAt(sim.time())
                  : target_motion_.At(sim.time() - target_motion_start_);
  s->target_motion = target_motion_;
  s->samples_per_segment = options_.samples_per_segment;
  SampleBackbone(kin, options_.samples_per_segment, &s->backbone);
  s->estimated_backbone.clear();  // keeps its capacity
  if (const StateEstimator* e = sim.estimator()) {
    SampleBackbone(e->kinematics(), options_.samples_per_segment, &s->estimated_backbone);
  }
  s->segment_ends.clear();
  for (int i = 0; i < robot.num_segments(); ++i) s->segment_ends.push_back(PointFrame(kin, i, 1.0));
  const PlannerOutput& out = sim.planner_output();
  s->psps.assign(out.psps.begin(), out.psps.begin() + out.num_psps);
}

void PlannerWorker::FillWorld(Snapshot* s) {
  // The world at the snapshot's time (also while paused, when the simulation does not update
  // it), and the body's clearance to each obstacle (Fig. 6b). Obstacles the plant tracks itself
  // are where the planner last saw them. Resized, not rebuilt: the mesh names keep their storage.
  const Simulation& sim = *sim_;
  const World& world = sim.world();
  const int n = world.num_obstacles();
  const int tracked = world.num_measured();
  s->min_clearance = RunMetrics::kNotMeasured;
  s->obstacles.resize(n);
  s->obstacle_clearance.resize(n);
  s->obstacle_direction.assign(n, Vec3::Zero());  // within the capacity but after an add
  // The planner's spheres are the sphere-kind obstacles in order (World::spheres): obstacle b
  // is sphere `sphere` of them, and only the first `tracked` spheres are measured (the one rule,
  // World::Advance's).
  int sphere = 0;
  for (int b = 0; b < n; ++b) {
    WorldObstacle& st = s->obstacles[b];
    const WorldObstacle& src = world.obstacles()[b];
    st = src;  // copy-assigned into the slot: the mesh name reuses its storage
    st.center = src.At(sim.time());
    st.time = sim.time();
    if (src.kind() == ObstacleKind::kSphere) {
      if (sphere < tracked && sphere < static_cast<int>(sim.obstacles().size())) {
        st.center = sim.obstacles()[sphere].center;
      }
      ++sphere;
    }
    if (src.kind() != ObstacleKind::kSphere) continue;  // below, from the scene
    const double c =
        BodyObstacleDistance(sim.robot(), snapshot_kin_, st.PlanningSphere(sim.time())).surface;
    s->obstacle_clearance[b] = c;
    s->min_clearance = std::min(s->min_clearance, c);
  }
  FillSceneClearance(s);
}

void PlannerWorker::FillSceneClearance(Snapshot* s) {
  // Every other kind: the exact distance of the world's GeometryScene, as the planner and the
  // metrics measure it, not the distance to the ball around it. Searching it costs hundreds of
  // microseconds with the arm inside tube-reach's tube, so it is measured on the clearance
  // thread (clearance_thread.h): this snapshot carries the last measurement of the same scene
  // layout and hands its own state over for the next one. No allocation but after an edit.
  const World& world = sim_->world();
  const GeometryScene* scene = world.scene();
  clearance_thread_.TryTakeResult(&scene_clearance_);
  const bool current = scene && scene_clearance_.layout == scene->layout() &&
                       scene_clearance_.clearance.size() == s->obstacles.size();
  s->clearance_seq = current ? scene_clearance_.seq : 0;
  for (int id = 0; scene && id < scene->size(); ++id) {
    const int b = world.SceneObstacle(id);
    double c = current ? scene_clearance_.clearance[b] : std::nan("");
    if (current && static_cast<size_t>(b) < scene_clearance_.direction.size()) {
      s->obstacle_direction[b] = scene_clearance_.direction[b];
    }
    if (std::isinf(c)) {  // farther than kClearanceFar: the ball around it says enough
      c = BodyObstacleDistance(sim_->robot(), snapshot_kin_,
                               s->obstacles[b].PlanningSphere(s->time_s))
              .surface;
    }
    s->obstacle_clearance[b] = c;
    if (!std::isnan(c)) s->min_clearance = std::min(s->min_clearance, c);
  }
  if (!scene) return;
  const uint64_t layout = scene->layout();
  clearance_thread_.TryRequest([&](ClearanceRequest* r) {
    r->seq = s->seq;
    r->layout = layout;
    r->scenario = s->scenario;
    r->time = s->time_s;
    r->q = s->q;
    r->centers.resize(s->obstacles.size());  // within the capacity but after an add
    r->radii.resize(s->obstacles.size());
    for (size_t b = 0; b < s->obstacles.size(); ++b) {
      r->centers[b] = s->obstacles[b].center;
      const double* radius = RadiusOf(s->obstacles[b].shape);
      r->radii[b] = radius ? *radius : 0;  // 0: its kind has none (World::SetRadius skips it)
    }
  });
}

void PlannerWorker::FillDiagnostics(Snapshot* s) const {
  const Simulation& sim = *sim_;
  const RobotModel& robot = sim.robot();
  s->tendon_strain.clear();
  for (int seg = 0; seg < robot.num_segments(); ++seg) {
    const double L = robot.segments[seg].normal_length;
    const double zeta = StrainLimit(robot, s->params, seg);
    for (int j = 0; j < 3; ++j) {
      s->tendon_strain.push_back((s->q[TendonIndex(seg, j)] - L) / (zeta * L));
    }
  }
  const PlannerOutput& out = sim.planner_output();
  s->w = out.w;
  s->v_att = out.v_att;
  s->tip_error = (s->tip - s->target).norm();
  s->reach = JudgeReach(sim);
  s->tip_condition = out.tip_condition;
  s->tip_damping = out.tip_damping;
  s->active_repulsions = out.active_repulsions;
  s->slowdown_scale = out.slowdown_scale;
  s->local_minimum = out.local_minimum;
  s->escaping = out.escaping;
  s->local_minimum_events = sim.planner_memory().local_minimum_events;
  const RunMetrics& m = sim.metrics();
  s->run_min_clearance = m.min_clearance;
  s->collisions = m.collisions;
  s->max_strain = m.max_strain;
  s->limit_violations = m.limit_violations;
  s->estimate = SnapshotEstimate();
  if (const StateEstimator* e = sim.estimator()) {
    const EstimateReport r = e->report();
    s->estimate.mode = e->Name();
    s->estimate.innovation = r.innovation;
    s->estimate.sigma = r.sigma;
    s->estimate.disagreement = r.disagreement;
  }
}

void PlannerWorker::FillPlant(Snapshot* s) const {
  const Simulation& sim = *sim_;
  s->plant = sim.plant().Name();
  s->plant_devices = plant_.devices();
  if (!sim.plant().link_stats(&s->link)) s->link = LinkStats();
  s->plant_time_s = sim.plant().clock_s();
  s->drive_stale_limit_ms = sim.robot().drives.stale_limit * 1e3;
}

void PlannerWorker::FillStatus(Snapshot* s) const {
  s->holding = sim_->holding();
  s->hold = hold_;  // fixed buffers: a copy, no allocation
  std::memcpy(s->recording_failure, recording_failure_, sizeof s->recording_failure);
  std::snprintf(s->recording_path, sizeof s->recording_path, "%s", recorder_.path().c_str());
  s->paused = paused_;
  s->speed = speed_;
  if (s->events_seq != events_seq_ || s->events.size() != events_.size()) {
    s->events = events_;  // only when they changed: the strings keep their storage otherwise
    s->events_seq = events_seq_;
  }
  s->timing = stats_.Summary();
  s->timing.realtime = realtime_;
  s->timing.memory_locked = memory_locked_;
  s->timing.lock_misses = lock_misses_;
}

}  // namespace tendril::app
