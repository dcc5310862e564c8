#include "app/worker/planner_worker.h"

#include <cstdio>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#endif

#include <algorithm>
#include <cmath>

#include "core/loop/run_metrics.h"
#include "core/loop/simulated_plant.h"
#include "devices/prototype_plant.h"

namespace tendril::app {
namespace {

using Clock = LoopStats::Clock;

bool HasWork(const WorkerCommand& c) {
  return c.target || c.obstacles || c.params || c.paused || c.steps > 0 || c.reset || c.speed ||
         c.hold || c.rearm || c.load || c.plant;
}

}  // namespace

const char* TargetModeName(TargetMode mode) {
  switch (mode) {
    case TargetMode::kScenario:
      return "scenario";
    case TargetMode::kStatic:
      return "static";
    case TargetMode::kLine:
      return "line";
    case TargetMode::kCircle:
      return "circle";
    case TargetMode::kVelocity:
      return "gamepad";
  }
  return "?";
}

Vec3 TargetMotion::At(double t) const {
  switch (mode) {
    case TargetMode::kLine: {
      // Back and forth between position and end at `speed`.
      const Vec3 d = end - position;
      const double len = d.norm();
      if (len <= 0 || speed <= 0) return position;
      const double s = std::fmod(std::max(0.0, t) * speed, 2 * len);
      return position + (s <= len ? s : 2 * len - s) / len * d;
    }
    case TargetMode::kCircle: {
      if (radius <= 0) return position;
      // An orthonormal pair (e1, e2) spanning the plane normal to the axis.
      const Vec3 n = axis.norm() > 0 ? axis.normalized() : Vec3::UnitZ();
      const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      const Vec3 e1 = n.cross(helper).normalized();
      const Vec3 e2 = n.cross(e1);
      const double a = std::max(0.0, t) * speed / radius;
      return position + radius * (std::cos(a) * e1 + std::sin(a) * e2);
    }
    case TargetMode::kVelocity:
      return position + std::max(0.0, t) * velocity;
    case TargetMode::kScenario:
    case TargetMode::kStatic:
      break;
  }
  return position;
}

PlannerWorker::PlannerWorker(const Scenario& scenario, const WorkerOptions& options)
    : options_(options),
      sim_(std::make_unique<Simulation>(scenario)),
      initial_(scenario),
      paused_(options.paused),
      stats_(options.rate_hz) {
  events_.reserve(options_.max_events + 1);
  Publish();
}

PlannerWorker::~PlannerWorker() { Stop(); }

bool PlannerWorker::Start(std::string* error) {
  if (thread_.joinable()) return true;
  if (!sim_->Start(error)) return false;
  if (!options_.record_path.empty() && !recorder_.Open(options_.record_path, *sim_, error)) {
    return false;
  }
  Publish();
  stop_.store(false);
  thread_ = std::thread([this] { Run(); });
  return true;
}

void PlannerWorker::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (sim_) sim_->Stop();
  emulator_.reset();
  recorder_.Close();
}

uint64_t PlannerWorker::Submit(const std::function<void(WorkerCommand*)>& edit) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  edit(&pending_);
  return ++submitted_;
}

std::shared_ptr<const Snapshot> PlannerWorker::Latest() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return latest_;
}

void PlannerWorker::Run() {
#if defined(__linux__)
  // Wake within microseconds of the deadline instead of the default 50 us slack.
  prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
  // Real-time scheduling when asked and allowed (root or CAP_SYS_NICE); the loop sleeps most
  // of each period, so it cannot starve the UI.
  if (options_.realtime_priority > 0) {
    sched_param sp{};
    sp.sched_priority = options_.realtime_priority;
    realtime_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    Event(realtime_ ? "realtime" : "realtime-unavailable",
          realtime_ ? "SCHED_FIFO priority " + std::to_string(sp.sched_priority)
                    : "SCHED_FIFO refused; running at normal priority");
  }
#endif
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  const auto publish_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / std::max(1.0, options_.publish_hz)));
  Clock::time_point next = Clock::now();
  Clock::time_point last_publish = next;
  WorkerCommand cmd;
  bool publish_due = false;
  while (!stop_.load(std::memory_order_acquire)) {
    next += period;
    std::this_thread::sleep_until(next);
    const Clock::time_point wake = Clock::now();
    const Clock::duration lateness = wake - next;
    if (lateness > 20 * period) next = wake;  // after a long stall, resume the schedule from now
    if (options_.overrun_hold_ms > 0 &&
        std::chrono::duration<double, std::milli>(lateness).count() > options_.overrun_hold_ms) {
      sim_->Hold("overrun",
                 "planner cycle woke " +
                     std::to_string(std::chrono::duration<double, std::milli>(lateness).count()) +
                     " ms late");
    }

    // The one sync point UI -> planner: swap the pending command out. try_lock: should the UI
    // be descheduled inside Submit, the planner runs this cycle without it and takes it next.
    bool changed = false;
    {
      std::unique_lock<std::mutex> lock(command_mutex_, std::try_to_lock);
      if (lock.owns_lock()) {
        std::swap(cmd, pending_);
        applied_command_ = submitted_;
      } else {
        ++lock_misses_;
      }
    }
    if (HasWork(cmd)) {
      changed = true;
      ApplyCommand(&cmd);
      cmd = WorkerCommand();
    }

    const Clock::time_point t0 = Clock::now();
    StepSimulation();
    const double cycle_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    stats_.Record(wake, lateness, cycle_us);

    if (changed || publish_due || wake - last_publish >= publish_period) {
      publish_due = !TryPublish();
      if (!publish_due) last_publish = wake;
    }
  }
}

void PlannerWorker::ApplyCommand(WorkerCommand* cmd) {
  if (cmd->load || cmd->reset) {
    // Restart: a new simulation from the initial state, with the world as loaded or as edited.
    Scenario next = cmd->load ? *cmd->load : sim_->world().ToScenario(sim_->scenario(), 0);
    if (cmd->load) {
      initial_ = *cmd->load;
      target_motion_ = TargetMotion();
    } else {
      next.initial_q = initial_.initial_q;
      next.planner = sim_->params();
    }
    sim_->Stop();
    sim_ = std::make_unique<Simulation>(next);
    emulator_.reset();  // a restart runs on the simulated plant
    plant_devices_.clear();
    std::string error;
    if (!sim_->Start(&error)) sim_->Hold("plant-start", error);
    target_motion_start_ = 0;
    step_credit_ = 0;
    faults_seen_ = 0;
    stats_.Reset();
    Event(cmd->load ? "load" : "reset", sim_->scenario().name);
    // The recording names the scenario the next cycles run under (a reset keeps the robot).
    if (cmd->load) {
      recorder_.WriteScenario(*sim_);
    } else {
      recorder_.Restarted(*sim_);
    }
  }
  if (cmd->params) {
    const std::string change = DescribeParamChanges(sim_->params(), *cmd->params);
    sim_->params() = *cmd->params;
    Event("param", change);
    recorder_.WriteParams(sim_->time(), sim_->params());
  }
  const bool world_edit = cmd->obstacles || cmd->target;
  if (world_edit && cmd->drag && !dragging_) {
    Event("drag", cmd->target ? "the operator drags the target" : "the operator drags an obstacle");
  }
  if (world_edit) dragging_ = cmd->drag;
  if (cmd->obstacles) ApplyObstacles(*cmd->obstacles, cmd->drag);
  if (cmd->target) ApplyTarget(*cmd->target, cmd->drag);
  if (cmd->paused && *cmd->paused != paused_) {
    paused_ = *cmd->paused;
    Event(paused_ ? "pause" : "resume", "");
  }
  pending_steps_ += cmd->steps;
  if (cmd->speed) speed_ = std::clamp(*cmd->speed, 0.05, 4.0);
  if (cmd->hold) sim_->Hold("operator-hold", "HOLD / e-stop pressed by the operator");
  if (cmd->plant) SwitchPlant(*cmd);
  if (cmd->rearm) {
    // The devices latch their own HOLD; they re-arm only when their links are healthy again.
    auto* device = dynamic_cast<devices::PrototypePlant*>(&sim_->plant());
    std::string why;
    if (device && device->held() && !device->Rearm(&why)) {
      Event("rearm", "refused by the devices: " + why);
    } else if (sim_->holding()) {
      sim_->Rearm();
      Event("rearm", "motion re-armed by the operator");
    }
  }
  scenario_copy_.reset();
}

void PlannerWorker::ApplyObstacles(const std::vector<WorldObstacle>& set, bool drag) {
  // Each obstacle is where the operator sees it now: it moves on from there at its velocity,
  // or stays put while the operator holds it (a step of a drag).
  World& world = sim_->world();
  const double now = sim_->time();
  while (world.num_obstacles() > static_cast<int>(set.size())) {
    world.Remove(world.num_obstacles() - 1);
  }
  for (int i = 0; i < static_cast<int>(set.size()); ++i) {
    const WorldObstacle& o = set[i];
    if (i == world.num_obstacles()) {
      WorldObstacle added = o;
      added.time = now;
      added.dragged = false;
      world.Add(added);
    }
    world.SetDragged(i, false, now);
    world.Move(i, o.center, now);
    world.SetVelocity(i, o.velocity, now);
    world.SetDragged(i, drag && o.dragged, now);
    world.SetRadius(i, o.radius);
    world.SetMesh(i, o.mesh);
  }
  if (drag) return;
  std::string where;
  for (const WorldObstacle& o : set) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s(%.4f, %.4f, %.4f) r %.4f", where.empty() ? "" : "; ",
                  o.center.x(), o.center.y(), o.center.z(), o.radius);
    where += buf;
  }
  Event("obstacles", where.empty() ? "none" : where);
}

void PlannerWorker::ApplyTarget(const TargetMotion& motion, bool drag) {
  target_motion_ = motion;
  target_motion_start_ = sim_->time();
  // The scenario's own motion runs on the world's clock; the others are set every step.
  if (target_motion_.mode == TargetMode::kScenario) sim_->world().SetTarget(initial_.target);
  if (drag) return;
  const Vec3 p = target_motion_.mode == TargetMode::kScenario ? sim_->world().TargetAt(sim_->time())
                                                              : target_motion_.position;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s at (%.4f, %.4f, %.4f)", TargetModeName(target_motion_.mode),
                p.x(), p.y(), p.z());
  Event("target", buf);
}

void PlannerWorker::StepSimulation() {
  int n = 0;
  if (paused_) {
    if (pending_steps_ > 0) {
      n = 1;
      --pending_steps_;
    }
  } else {
    pending_steps_ = 0;
    step_credit_ += speed_;
    n = static_cast<int>(step_credit_);
    step_credit_ -= n;
  }
  for (int i = 0; i < n; ++i) {
    if (target_motion_.mode != TargetMode::kScenario) {
      sim_->world().SetTargetPosition(target_motion_.At(sim_->time() - target_motion_start_));
    }
    sim_->Step();
    recorder_.WriteCycle(*sim_);
  }
  // Faults the simulation raised (HOLD causes) become events.
  const std::vector<FaultEvent>& faults = sim_->faults();
  for (; faults_seen_ < faults.size(); ++faults_seen_) {
    events_.push_back(faults[faults_seen_]);
    if (static_cast<int>(events_.size()) > options_.max_events) events_.erase(events_.begin());
  }
}

void PlannerWorker::SwitchPlant(const WorkerCommand& cmd) {
  const std::string& to = *cmd.plant;
  const RobotModel& robot = sim_->robot();
  std::string error;
  std::unique_ptr<Plant> next;
  std::unique_ptr<emulator::PrototypeEmulator> emu;
  std::string devices;
  if (to == "sim") {
    next = std::make_unique<SimulatedPlant>(robot, sim_->reading().q);
  } else if (to == "emulator" || to == "prototype") {
    if (robot.num_segments() != 1) {
      Event("plant", "refused: robot '" + robot.name + "' has " +
                         std::to_string(robot.num_segments()) + " segments; the prototype has 1");
      return;
    }
    const VecQ& q = sim_->reading().q;
    devices::PrototypePlantOptions po;
    po.drives.home_lengths = q.segment<3>(TendonIndex(0, 0));
    RobotModel model = robot;
    if (to == "emulator") {
      emulator::PrototypeEmulatorOptions eo;
      eo.initial_tendons = po.drives.home_lengths;
      if (!sim_->obstacles().empty()) eo.obstacle = sim_->obstacles()[0].center;
      emu = std::make_unique<emulator::PrototypeEmulator>(robot, eo);
      if (!emu->Start(&error)) {
        Event("plant", "emulator failed to start: " + error);
        return;
      }
      po.tracker_path = emu->tracker_path();
      po.motors_path = emu->motors_path();
      // In-process emulators share the CPU with the planner and the UI.
      model.drives.reply_timeout = std::max(model.drives.reply_timeout, 0.05);
    } else {
      po.tracker_path = cmd.plant_tracker;
      po.motors_path = cmd.plant_motors;
      if (po.tracker_path.empty() || po.motors_path.empty()) {
        Event("plant", "refused: the prototype needs the tracker and motor devices");
        return;
      }
    }
    devices = po.tracker_path + ", " + po.motors_path;
    next = std::make_unique<devices::PrototypePlant>(model, po);
  } else {
    Event("plant", "refused: unknown plant '" + to + "'");
    return;
  }
  if (!sim_->SwitchPlant(std::move(next), &error)) {
    Event("plant", error);
    return;  // the old plant (and emulator) keep running
  }
  emulator_ = std::move(emu);  // the old emulator, if any, stops here
  plant_devices_ = devices;
  Event("plant",
        "switched to " + to + (devices.empty() ? "" : " (" + devices + ")") + "; re-arm to move");
}

void PlannerWorker::Event(const std::string& name, const std::string& detail) {
  events_.push_back({name, detail, sim_->time()});
  if (static_cast<int>(events_.size()) > options_.max_events) events_.erase(events_.begin());
  recorder_.WriteEvent(sim_->time(), name, detail);
}

std::shared_ptr<const Scenario> PlannerWorker::LiveScenario() const {
  if (!scenario_copy_) {
    // The world as edited, referenced to t = 0 as a file would have it, and the live parameters.
    Scenario live = sim_->world().ToScenario(sim_->scenario(), 0);
    live.planner = sim_->params();
    scenario_copy_ = std::make_shared<const Scenario>(std::move(live));
  }
  return scenario_copy_;
}

void PlannerWorker::Publish() {
  std::shared_ptr<const Snapshot> snap = MakeSnapshot(++publish_seq_);
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  latest_ = std::move(snap);
}

bool PlannerWorker::TryPublish() {
  // Built before taking the lock; should the UI hold it (descheduled inside Latest()), this
  // one is dropped and a fresh one goes out next cycle. The planner never waits for the UI.
  std::shared_ptr<const Snapshot> snap = MakeSnapshot(publish_seq_ + 1);
  std::unique_lock<std::mutex> lock(snapshot_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {
    ++lock_misses_;
    return false;
  }
  ++publish_seq_;
  latest_ = std::move(snap);
  return true;
}

std::shared_ptr<const Snapshot> PlannerWorker::MakeSnapshot(uint64_t seq) const {
  auto s = std::make_shared<Snapshot>();
  const Simulation& sim = *sim_;
  const RobotModel& robot = sim.robot();
  const PlannerOutput& out = sim.planner_output();
  s->seq = seq;
  s->applied_command = applied_command_;
  s->time_s = sim.time();
  s->cycle = sim.cycle();
  s->scenario = LiveScenario();
  s->params = sim.params();

  // Kinematics of the state the planner saw this cycle.
  s->q = sim.reading().q;
  KinematicsWorkspace kin;
  UpdateKinematics(robot, s->q, &kin);
  s->tip = sim.reading().tip_measured ? sim.reading().tip
                                      : PointPosition(kin, kin.num_segments - 1, 1.0);
  s->target = target_motion_.mode == TargetMode::kScenario
                  ? sim.world().TargetAt(sim.time())
                  : target_motion_.At(sim.time() - target_motion_start_);
  s->target_motion = target_motion_;
  s->samples_per_segment = options_.samples_per_segment;
  SampleBackbone(kin, options_.samples_per_segment, &s->backbone);
  for (int i = 0; i < robot.num_segments(); ++i) s->segment_ends.push_back(PointFrame(kin, i, 1.0));
  s->psps.assign(out.psps.begin(), out.psps.begin() + out.num_psps);

  // The world at the snapshot's time (also while paused, when the simulation does not update
  // it), and the body's clearance to each obstacle (Fig. 6b). Obstacles the plant tracks itself
  // are where the planner last saw them.
  s->min_clearance = 1e9;
  const World& world = sim.world();
  const int tracked = sim.reading().num_tracked_obstacles;
  for (int b = 0; b < world.num_obstacles(); ++b) {
    WorldObstacle st = world.ObstacleAt(b, sim.time());
    if (b < tracked && b < static_cast<int>(sim.obstacles().size())) {
      st.center = sim.obstacles()[b].center;
    }
    s->obstacles.push_back(st);
    const double c = BodyObstacleDistance(robot, kin, st.PlanningSphere(sim.time())).surface;
    s->obstacle_clearance.push_back(c);
    s->min_clearance = std::min(s->min_clearance, c);
  }
  for (int seg = 0; seg < robot.num_segments(); ++seg) {
    const double L = robot.segments[seg].normal_length;
    const double zeta = StrainLimit(robot, s->params, seg);
    for (int j = 0; j < 3; ++j) {
      s->tendon_strain.push_back((s->q[TendonIndex(seg, j)] - L) / (zeta * L));
    }
  }

  s->w = out.w;
  s->v_att = out.v_att;
  s->tip_error = (s->tip - s->target).norm();
  s->tip_condition = out.tip_condition;
  s->tip_damping = out.tip_damping;
  s->active_repulsions = out.active_repulsions;
  s->plant = sim.plant().Name();
  s->plant_devices = plant_devices_;
  if (const auto* device = dynamic_cast<const devices::PrototypePlant*>(&sim.plant())) {
    const devices::LinkStats st = device->stats();
    s->tracker_frames = static_cast<long long>(st.tracker_frames);
    s->crc_errors = static_cast<long long>(st.crc_errors);
    s->motor_commands = static_cast<long long>(st.motor_commands);
    s->reconnects = static_cast<long long>(st.reconnects);
    s->drive_exchange_ms = st.drive_exchange_ms;
    s->drive_exchange_max_ms = st.drive_exchange_max_ms;
    s->tracker_age_ms = st.tracker_age_ms;
    s->plant_time_s = device->Now();
  }
  s->slowdown_scale = out.slowdown_scale;
  s->local_minimum = out.local_minimum;
  s->escaping = out.escaping;
  s->local_minimum_events = sim.planner_memory().local_minimum_events;
  const RunMetrics& m = sim.metrics();
  s->run_min_clearance = m.min_clearance;
  s->collisions = m.collisions;
  s->max_strain = m.max_strain;
  s->limit_violations = m.limit_violations;

  s->holding = sim.holding();
  s->paused = paused_;
  s->speed = speed_;
  s->events = events_;
  s->timing = stats_.Summary();
  s->timing.realtime = realtime_;
  s->timing.lock_misses = lock_misses_;
  return s;
}

}  // namespace tendril::app
