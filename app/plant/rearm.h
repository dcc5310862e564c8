// Leaving HOLD, the one way the worker and `tendril run --rearm-after` do it
// (docs/ARCHITECTURE.md, Threads: re-arm): the plant first (a device plant re-arms only with
// healthy links, its drive thread fault-resets and re-enables the drives), then the planner. A
// request whose progress the caller polls between cycles: nothing here waits.
#pragma once

#include <string>

#include "core/loop/simulation.h"

namespace tendril::app {

class Rearm {
 public:
  enum class State {
    kIdle,     // nothing asked, or the last request is over
    kPending,  // the plant is still working on it
    kDone,     // the simulation left HOLD
    kRefused,  // the plant refused: message() says why; still held
    kNothing,  // not holding: nothing to re-arm
  };
  // Asks for a re-arm of `sim` (a request already pending goes on).
  void Request(Simulation* sim);
  bool pending() const { return pending_; }
  // Between cycles, while pending(): kPending until the plant is done, then kDone, kRefused or
  // kNothing once (and kIdle after that).
  State Poll(Simulation* sim);
  // The event's detail for the last kDone or kRefused.
  const std::string& message() const { return message_; }

 private:
  bool pending_ = false;
  bool plant_ = false;  // the plant was held and is re-arming
  std::string message_;
};

}  // namespace tendril::app
