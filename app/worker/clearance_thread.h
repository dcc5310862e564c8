// The snapshots' exact clearances to the scene obstacles, on a thread of their own
// (docs/ARCHITECTURE.md, Threads): the body's exact distance to a mesh around the arm costs
// hundreds of microseconds (Distances: coherence), too much for the 1 kHz cycle. At a
// publication the worker hands over the state of that snapshot (q, the obstacles' centres and
// radii, the live scenario for the robot and the obstacles' shapes); the thread keeps a World of
// its own in step with it (rebuilt when the worker's scene layout changes), measures every scene
// obstacle (ExactBodyClearanceCoherent, with its own memos) and posts the values with the
// snapshot's number. Both sides only try-lock: the worker never waits for a measurement.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/world/scenario.h"

namespace tendril::app {

// One snapshot's state, what a measurement is of.
struct ClearanceRequest {
  std::uint64_t seq = 0;                     // the snapshot's number
  std::uint64_t layout = 0;                  // the worker world's GeometryScene::layout()
  std::shared_ptr<const Scenario> scenario;  // the robot and the obstacles' shapes, in order
  double time = 0;                           // [s]
  VecQ q;
  std::vector<Vec3> centers;  // per world obstacle, at `time` [m]
  std::vector<double> radii;  // per world obstacle, of the kinds with one (RadiusOf) [m]
};

struct ClearanceResult {
  std::uint64_t seq = 0;     // the snapshot whose state was measured (0: none yet)
  std::uint64_t layout = 0;  // the worker's scene layout it was measured in
  // Per world obstacle: the exact clearance for the scene kinds (+infinity beyond
  // kClearanceFar), NaN for spheres (the worker measures those itself) [m].
  std::vector<double> clearance;
  // Per world obstacle: unit, world, from the body's nearest backbone point toward the
  // obstacle's nearest surface point (the closest pair's), zero where not measured.
  std::vector<Vec3> direction;
};

class ClearanceThread {
 public:
  ClearanceThread();
  ~ClearanceThread();  // stops the thread
  ClearanceThread(const ClearanceThread&) = delete;
  ClearanceThread& operator=(const ClearanceThread&) = delete;

  void Start();
  void Stop();  // joins; a measurement in progress finishes first
  // When the thread is idle and the lock is free: `fill` writes the next request in place (its
  // vectors keep their capacity) and true; otherwise false, nothing written.
  template <class Fill>
  bool TryRequest(const Fill& fill) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || pending_ || busy_) return false;
    fill(&request_);
    pending_ = true;
    lock.unlock();
    wake_.notify_one();
    return true;
  }
  // Swaps a posted result into *out (no allocation once both have grown); false when there is
  // none new or the lock is held.
  bool TryTakeResult(ClearanceResult* out);

 private:
  static constexpr std::chrono::milliseconds kMinInterval{16};  // about 60 Hz
  void Run();
  void Measure();  // work_ -> measured_, on the thread

  std::mutex mutex_;
  std::condition_variable wake_;
  ClearanceRequest request_;  // guarded by mutex_
  ClearanceResult result_;    // guarded by mutex_
  bool pending_ = false;      // request_ waits
  bool busy_ = false;         // a measurement is in progress
  bool posted_ = false;       // result_ is new
  bool stop_ = false;

  // The thread's own (no lock: only Run touches them).
  struct Own;
  std::unique_ptr<Own> own_;
  std::thread thread_;
};

}  // namespace tendril::app
