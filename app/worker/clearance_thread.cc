#include "app/worker/clearance_thread.h"

#include <cmath>
#include <limits>

#include "core/geometry/body_clearance.h"
#include "core/model/kinematics.h"
#include "core/world/world.h"

namespace tendril::app {

struct ClearanceThread::Own {
  ClearanceRequest work;     // the request being measured
  ClearanceResult measured;  // its result
  std::uint64_t layout = 0;  // the worker's layout `world` was built for
  std::unique_ptr<World> world;
  KinematicsWorkspace kin;
  std::unique_ptr<GeometryScratch> scratch = std::make_unique<GeometryScratch>();
  std::vector<BodyClearanceMemo> memo;  // per scene obstacle of `world`
};

ClearanceThread::ClearanceThread() = default;
ClearanceThread::~ClearanceThread() { Stop(); }

void ClearanceThread::Start() {
  if (thread_.joinable()) return;
  if (!own_) own_ = std::make_unique<Own>();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this] { Run(); });
}

void ClearanceThread::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = posted_ = false;
}

bool ClearanceThread::TryTakeResult(ClearanceResult* out) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !posted_) return false;
  out->seq = result_.seq;
  out->layout = result_.layout;
  out->clearance.swap(result_.clearance);
  out->direction.swap(result_.direction);
  posted_ = false;
  return true;
}

void ClearanceThread::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto last_start = std::chrono::steady_clock::now() - kMinInterval;
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    // At most kMinInterval apart: a displayed clearance needs no more, and an arm inside a
    // 21,000-triangle tube costs about 0.5 ms a measurement (10 % of a core at 250 Hz). The
    // wait takes the newest request when it ends.
    wake_.wait_until(lock, last_start + kMinInterval, [this] { return stop_; });
    if (stop_) return;
    last_start = std::chrono::steady_clock::now();
    Own& own = *own_;
    // Copied into the thread's own request: the vectors keep their capacity.
    own.work.seq = request_.seq;
    own.work.layout = request_.layout;
    own.work.scenario = request_.scenario;
    own.work.time = request_.time;
    own.work.q = request_.q;
    own.work.centers = request_.centers;
    own.work.radii = request_.radii;
    pending_ = false;
    busy_ = true;
    lock.unlock();
    Measure();
    lock.lock();
    busy_ = false;
    result_.seq = own.measured.seq;
    result_.layout = own.measured.layout;
    result_.clearance = own.measured.clearance;
    result_.direction = own.measured.direction;
    posted_ = true;
  }
}

void ClearanceThread::Measure() {
  Own& own = *own_;
  const ClearanceRequest& r = own.work;
  const int n = static_cast<int>(r.centers.size());
  own.measured.seq = r.seq;
  own.measured.layout = r.layout;
  own.measured.clearance.assign(n, std::nan(""));
  own.measured.direction.assign(n, Vec3::Zero());
  if (!r.scenario || static_cast<int>(r.scenario->obstacles.size()) != n) return;
  if (!own.world || own.layout != r.layout) {  // obstacles added, deleted or reshaped
    own.world = std::make_unique<World>(*r.scenario);
    own.layout = r.layout;
  }
  World& world = *own.world;
  for (int i = 0; i < n; ++i) {
    world.Move(i, r.centers[i], r.time);
    world.SetRadius(i, r.radii[i]);
  }
  world.Advance(r.time);
  const GeometryScene* scene = world.scene();
  if (!scene) return;
  const RobotModel& robot = r.scenario->robot;
  if (r.q.size() != robot.dof()) return;
  UpdateKinematics(robot, r.q, &own.kin);
  if (static_cast<int>(own.memo.size()) != scene->size()) own.memo.resize(scene->size());
  for (int id = 0; id < scene->size(); ++id) {
    const int b = world.SceneObstacle(id);
    GeometryHit pair;
    own.measured.clearance[b] = ExactBodyClearanceCoherent(
        robot, own.kin, *scene, id, own.scratch.get(), &own.memo[id], nullptr, &pair);
    // The pair's normal points from the obstacle toward the backbone, also in contact.
    if (std::isfinite(own.measured.clearance[b])) own.measured.direction[b] = -pair.normal;
  }
}

}  // namespace tendril::app
