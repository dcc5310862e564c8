// A test's blocking re-arm: the plant's request polled until it is done or refused (the worker
// polls between cycles instead; app/plant/rearm.h).
#pragma once

#include <chrono>
#include <string>
#include <thread>

#include "core/loop/plant.h"

namespace tendril {

inline bool RearmAndWait(Plant& plant, std::string* error) {
  plant.RequestRearm();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  RearmProgress p = plant.PollRearm(error);
  while (p == RearmProgress::kPending && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    p = plant.PollRearm(error);
  }
  return p == RearmProgress::kDone;
}

}  // namespace tendril
