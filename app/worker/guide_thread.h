// The worker's guide thread (docs/CONVENTIONS.md, Global guide: in the loop): with `guide:
// global` the worker's Simulation does not plan inside the 1 kHz loop (set_external_guide);
// between cycles the worker hands a request to this thread, which plans with PlanGuidePath on a
// time budget and posts the path; the worker re-checks it against the world of then and adopts
// it with SetGuidePath. Both sides only try-lock: the worker never waits for a plan.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/guide/global_guide.h"
#include "core/loop/guide_clearance.h"
#include "core/world/scenario.h"
#include "core/world/world.h"

namespace tendril::app {

// Wall time a worker plan may take [s] (goals, search and shortening).
inline constexpr double kWorkerGuideBudget = 0.25;

struct GuideRequest {
  std::shared_ptr<const Scenario> scenario;  // the robot
  PlannerParams params;                      // the live parameters
  VecQ start;
  Vec3 target = Vec3::Zero();
  World world;  // a copy as of the request, for MakeClearanceField
  std::uint64_t seed = 1;
  std::uint64_t generation = 0;  // the worker's simulation it was asked for
};

struct GuideResult {
  std::shared_ptr<const GuidePath> path;
  ObstaclePlaces world;  // where the obstacles were when it was planned
  std::uint64_t generation = 0;
};

class GuideThread {
 public:
  GuideThread() = default;
  ~GuideThread();  // stops the thread
  GuideThread(const GuideThread&) = delete;
  GuideThread& operator=(const GuideThread&) = delete;

  void Start();
  void Stop();  // joins; a plan in progress finishes first (bounded by its time budget)
  // Hands `*request` over when the thread is idle and the lock is free; false leaves it.
  bool TryRequest(std::unique_ptr<GuideRequest>* request);
  // Moves a posted result out; false when there is none or the lock is held.
  bool TryTakeResult(GuideResult* out);

 private:
  void Run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::unique_ptr<GuideRequest> request_;  // waiting or being planned
  std::unique_ptr<GuideResult> result_;    // posted, not yet taken
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace tendril::app
