#include "app/worker/planner_worker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/worker/worker_loop.h"
#include "core/base/enum_table.h"
#include "core/base/overloaded.h"
#include "core/estimate/observer_estimator.h"

namespace tendril::app {
namespace {

using Clock = LoopStats::Clock;

// The simulation of `scenario`, planning on the scenario's estimator (`sim: {estimate: ...}`)
// as `tendril run` does (docs/USER_GUIDE.md, Homing and the backbone observer).
std::unique_ptr<Simulation> MakeSimulation(const Scenario& scenario) {
  auto sim = std::make_unique<Simulation>(scenario);
  sim->SetEstimator(MakeStateEstimator(scenario.sim.estimate, sim->robot()));
  return sim;
}

bool HasWork(const WorkerCommand& c) {
  return c.target || c.obstacles || c.params || c.paused || c.steps > 0 || c.reset || c.speed ||
         c.hold || c.rearm || c.load || c.plant || !c.record_to.empty();
}

// Whether `o` has the geometry (kind and shape) of the world's obstacle `w`, but for the radius
// and a sphere's drawing (edited in place: World::SetRadius, World::SetDrawMesh).
bool SameGeometry(const WorldObstacle& w, const WorldObstacle& o) {
  if (w.kind() != o.kind() || w.rpy != o.rpy) return false;
  return std::visit(
      Overloaded{[](const SphereShape&) { return true; },
                 [&o](const CapsuleShape& c) {
                   const CapsuleShape& d = std::get<CapsuleShape>(o.shape);
                   return c.a == d.a && c.b == d.b;
                 },
                 [&o](const BoxShape& box) { return box.size == std::get<BoxShape>(o.shape).size; },
                 [&o](const MeshShape& mesh) {
                   const MeshShape& other = std::get<MeshShape>(o.shape);
                   return mesh.triangles == other.triangles && mesh.scale == other.scale;
                 },
                 [&o](const PointSetShape& set) {
                   return set.points == std::get<PointSetShape>(o.shape).points;
                 }},
      w.shape);
}

}  // namespace

namespace {

struct TargetModeRow {
  TargetMode mode;
  const char* name;
};
constexpr int kTargetModes = static_cast<int>(TargetMode::kCount);
constexpr TargetModeRow kTargetModeRows[kTargetModes] = {{TargetMode::kScenario, "scenario"},
                                                         {TargetMode::kStatic, "static"},
                                                         {TargetMode::kLine, "line"},
                                                         {TargetMode::kCircle, "circle"},
                                                         {TargetMode::kVelocity, "gamepad"}};
static_assert(RowsInEnumOrder(kTargetModeRows, &TargetModeRow::mode),
              "kTargetModeRows: one row per TargetMode, in enum order");

struct TargetModeNameList {
  const char* names[kTargetModes];
  constexpr TargetModeNameList() : names() {
    for (int i = 0; i < kTargetModes; ++i) names[i] = kTargetModeRows[i].name;
  }
};
constexpr TargetModeNameList kTargetModeNames;

}  // namespace

const char* const* TargetModeNames() { return kTargetModeNames.names; }

const char* TargetModeName(TargetMode mode) {
  const int i = static_cast<int>(mode);
  return i >= 0 && i < kTargetModes ? kTargetModeRows[i].name : "?";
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
      return position + std::clamp(t, 0.0, duration) * velocity;
    case TargetMode::kScenario:
    case TargetMode::kStatic:
    case TargetMode::kCount:
      break;
  }
  return position;
}

PlannerWorker::PlannerWorker(const Scenario& scenario, const WorkerOptions& options)
    : options_(options),
      sim_(MakeSimulation(scenario)),
      initial_(scenario),
      paused_(options.paused),
      stats_(options.rate_hz) {
  sim_->set_external_guide(true);  // the guide thread plans (guide_thread.h)
  events_.reserve(options_.max_events + 1);
  Publish();
}

PlannerWorker::~PlannerWorker() { Stop(); }

bool PlannerWorker::Start(std::string* error) {
  if (thread_.joinable()) return true;
  if (!sim_->Start(error)) return false;
  if (!options_.record_path.empty()) {
    if (!recorder_.Open(options_.record_path, *sim_, error)) return false;
    // No file I/O on the cycle: the recorder's own thread writes (docs/ARCHITECTURE.md, Threads).
    recorder_.StartBackgroundWrites(options_.record_ring_bytes, options_.record_drain_s);
  }
  Publish();
  guide_thread_.Start();
  clearance_thread_.Start();
  stop_.store(false);
  thread_ = std::thread([this] { Run(); });
  return true;
}

void PlannerWorker::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  guide_thread_.Stop();
  clearance_thread_.Stop();
  if (sim_) link_recorder_.Final(sim_->plant(), sim_->time(), &recorder_);
  if (sim_) sim_->Stop();
  plant_.Close();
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
  const RealtimeSetup rt = PrepareRealtimeThread(options_.realtime_priority, options_.lock_memory);
  realtime_ = rt.scheduled;
  memory_locked_ = rt.memory_locked;
  if (options_.realtime_priority > 0) {
    Event(realtime_ ? EventKind::kRealtime : EventKind::kRealtimeUnavailable,
          realtime_ ? "SCHED_FIFO priority " + std::to_string(options_.realtime_priority)
                    : "SCHED_FIFO refused; running at normal priority");
  }
  FixedRateClock clock(options_.rate_hz);
  const auto publish_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / std::max(1.0, options_.publish_hz)));
  Clock::time_point last_publish = Clock::now();
  WorkerCommand cmd;
  bool publish_due = false;
  while (!stop_.load(std::memory_order_acquire)) {
    const Clock::time_point wake = clock.SleepUntilNext();
    const Clock::duration lateness = clock.lateness();
    if (options_.overrun_hold_ms > 0 &&
        std::chrono::duration<double, std::milli>(lateness).count() > options_.overrun_hold_ms) {
      sim_->Hold(HoldCause::kOverrun,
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
    if (rearm_.pending()) {
      PollRearm();
      changed = changed || !rearm_.pending();
    }

    const Clock::time_point t0 = Clock::now();
    StepSimulation();
    const double cycle_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    stats_.Record(wake, lateness, cycle_us);
    GuideBetweenCycles();

    if (changed || publish_due || wake - last_publish >= publish_period) {
      publish_due = !TryPublish();
      if (!publish_due) last_publish = wake;
    }
    if (options_.after_cycle) options_.after_cycle();
  }
}

void PlannerWorker::ApplyCommand(WorkerCommand* cmd) {
  command_source_.swap(cmd->source);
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
    link_recorder_.Final(sim_->plant(), sim_->time(), &recorder_);
    sim_->Stop();
    sim_ = MakeSimulation(next);
    sim_->set_external_guide(true);
    ++guide_generation_;  // a plan for the old simulation is dropped when it arrives
    guide_next_request_s_ = 0;
    plant_.Close();  // a restart runs on the simulated plant
    std::string error;
    rearm_ = Rearm();  // a request for the old plant is dropped
    if (!sim_->Start(&error)) sim_->Hold(HoldCause::kPlantStart, error);
    target_motion_start_ = 0;
    step_credit_ = 0;
    faults_seen_ = 0;
    holds_seen_ = 0;
    stats_.Reset();
    Event(cmd->load ? EventKind::kLoad : EventKind::kReset, sim_->scenario().name);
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
    Event(EventKind::kParam, change);
    recorder_.WriteParams(sim_->time(), sim_->params());
  }
  const bool world_edit = cmd->obstacles || cmd->target;
  if (world_edit && cmd->drag && !dragging_) {
    Event(EventKind::kDrag,
          cmd->target ? "the operator drags the target" : "the operator drags an obstacle");
  }
  if (world_edit) dragging_ = cmd->drag;
  if (cmd->obstacles) ApplyObstacles(*cmd->obstacles, cmd->drag);
  if (cmd->target) ApplyTarget(*cmd->target, cmd->drag);
  if (cmd->paused && *cmd->paused != paused_) {
    paused_ = *cmd->paused;
    Event(paused_ ? EventKind::kPause : EventKind::kResume, "");
  }
  pending_steps_ += cmd->steps;
  if (cmd->speed) speed_ = std::clamp(*cmd->speed, 0.05, 4.0);
  if (cmd->hold) sim_->Hold(HoldCause::kOperatorHold, "HOLD / e-stop pressed by the operator");
  if (cmd->plant) {
    link_recorder_.Final(sim_->plant(), sim_->time(), &recorder_);  // the old plant's last counts
    rearm_ = Rearm();  // a request for the old plant is dropped
    Event(EventKind::kPlant, plant_.Switch(sim_.get(), *cmd));
  }
  if (cmd->rearm) {
    rearm_.Request(sim_.get());
    PollRearm();  // the simulated plant is done at once
  }
  scenario_copy_.reset();
  if (!cmd->record_to.empty()) RecordTo(cmd->record_to);  // after the edits: the world as now
  command_source_.clear();
}

void PlannerWorker::ApplyObstacles(const std::vector<WorldObstacle>& set, bool drag) {
  // Each obstacle is where the operator sees it now: it moves on from there at its velocity,
  // or stays put while the operator holds it (a step of a drag).
  World& world = sim_->world();
  const double now = sim_->time();
  // By id (docs/ARCHITECTURE.md, The obstacle table): the world's obstacles the set lacks are
  // deleted, those it holds edited in place (replaced if their geometry changed), and the set's
  // new ones (no id, or an id already seen in the set) added at the end with ids of their own.
  for (int i = world.num_obstacles() - 1; i >= 0; --i) {
    const int id = world.obstacles()[i].id;
    if (std::none_of(set.begin(), set.end(), [id](const WorldObstacle& o) { return o.id == id; })) {
      world.Remove(i);
    }
  }
  std::vector<int> seen;
  for (const WorldObstacle& o : set) {
    const bool repeated = std::find(seen.begin(), seen.end(), o.id) != seen.end();
    int i = o.id >= 0 && !repeated ? world.IndexOf(o.id) : -1;
    WorldObstacle edited = o;
    edited.time = now;
    edited.dragged = false;
    if (i < 0) {
      if (repeated) edited.id = -1;
      i = world.Add(edited);
    } else if (!SameGeometry(world.obstacles()[i], o)) {
      world.Replace(i, edited);
    }
    seen.push_back(world.obstacles()[i].id);
    world.SetDragged(i, false, now);
    world.Move(i, o.center, now);
    world.SetVelocity(i, o.velocity, now);
    world.SetDragged(i, drag && o.dragged, now);
    if (const double* radius = RadiusOf(o.shape)) world.SetRadius(i, *radius);
    if (const auto* sphere = std::get_if<SphereShape>(&o.shape)) {
      world.SetDrawMesh(i, sphere->draw_mesh);
    }
  }
  if (drag) return;
  // Each obstacle by its id, kind and size, and where it is.
  std::string where;
  for (const WorldObstacle& o : world.obstacles()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s#%d ", where.empty() ? "" : "; ", o.id);
    where += buf + o.Describe();
    std::snprintf(buf, sizeof buf, " at (%.4f, %.4f, %.4f)", o.center.x(), o.center.y(),
                  o.center.z());
    where += buf;
  }
  Event(EventKind::kObstacles, where.empty() ? "none" : where);
}

void PlannerWorker::ApplyTarget(const TargetMotion& motion, bool drag) {
  // A motion without a (finite) start starts where the target is now: the network's twists
  // and their watchdog's stop continue the target without a jump (docs/INTERFACE.md, Watchdog).
  const Vec3 now = sim_->world().TargetAt(sim_->time());
  target_motion_ = motion;
  if (!target_motion_.position.allFinite()) target_motion_.position = now;
  target_motion_start_ = sim_->time();
  // The scenario's own motion runs on the world's clock; the others are set every step.
  if (target_motion_.mode == TargetMode::kScenario) sim_->world().SetTarget(initial_.target);
  if (drag) return;
  const Vec3 p = target_motion_.mode == TargetMode::kScenario ? sim_->world().TargetAt(sim_->time())
                                                              : target_motion_.position;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s at (%.4f, %.4f, %.4f)", TargetModeName(target_motion_.mode),
                p.x(), p.y(), p.z());
  Event(EventKind::kTarget, buf);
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
    link_recorder_.AfterCycle(sim_->plant(), sim_->time(), &recorder_);
  }
  // A failed recording is an event at once; the run goes on without it.
  if (!recording_failure_[0] && recorder_.failed()) {
    FormatRecordingFailure(recorder_.sink(), recorder_.cycles_written(), recording_failure_,
                           sizeof recording_failure_);
    Event(EventKind::kRecording, recording_failure_);
  }
  // Faults the simulation raised (HOLD causes) become events.
  const std::vector<LoggedEvent>& faults = sim_->faults();
  for (; faults_seen_ < faults.size(); ++faults_seen_) LogEvent(faults[faults_seen_]);
  UpdateHoldReason();
}

void PlannerWorker::UpdateHoldReason() {
  if (sim_->holding() && sim_->hold_count() != holds_seen_) {
    holds_seen_ = sim_->hold_count();
    hold_.Set(sim_->hold());
  }
  if (!sim_->holding() && hold_.cause != HoldCause::kNone) hold_.Clear();  // re-armed
}

void PlannerWorker::PollRearm() {
  const Rearm::State state = rearm_.Poll(sim_.get());
  if (state == Rearm::State::kDone || state == Rearm::State::kRefused) {
    Event(EventKind::kRearm, rearm_.message());
  }
  UpdateHoldReason();
}

void PlannerWorker::LogEvent(LoggedEvent event) {
  events_.push_back(std::move(event));
  ++events_seq_;
  if (static_cast<int>(events_.size()) > options_.max_events) events_.erase(events_.begin());
}

void PlannerWorker::Event(EventKind kind, const std::string& detail) {
  // A command from outside the window says so: "target: static at (...) [network]".
  const std::string text = command_source_.empty() ? detail : detail + " [" + command_source_ + "]";
  LogEvent({kind, HoldCause::kNone, text, sim_->time()});
  recorder_.WriteEvent(sim_->time(), kind, text);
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
  std::shared_ptr<const Snapshot> snap = MakeSnapshot(publish_seq_ + 1);
  if (!snap) return;
  ++publish_seq_;
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  latest_ = std::move(snap);
}

bool PlannerWorker::TryPublish() {
  // Built before taking the lock; should the UI hold it (descheduled inside Latest()), this
  // one is dropped and a fresh one goes out next cycle. The planner never waits for the UI.
  std::shared_ptr<const Snapshot> snap = MakeSnapshot(publish_seq_ + 1);
  if (!snap) return false;  // the readers hold every pooled snapshot: retried next cycle
  std::unique_lock<std::mutex> lock(snapshot_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {
    ++lock_misses_;
    return false;
  }
  ++publish_seq_;
  latest_ = std::move(snap);
  return true;
}

}  // namespace tendril::app
