// The worker tests' wait for a snapshot (tests/app/worker_test.cc, worker_recording_test.cc).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

#include "app/worker/planner_worker.h"

namespace tendril::app {

// Polls the latest snapshot until `pred` holds or `timeout` passes; returns the last one seen.
inline std::shared_ptr<const Snapshot> WaitFor(
    const PlannerWorker& w, const std::function<bool(const Snapshot&)>& pred,
    std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::shared_ptr<const Snapshot> s = w.Latest();
  while (!pred(*s) && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    s = w.Latest();
  }
  return s;
}

}  // namespace tendril::app
