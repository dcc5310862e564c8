// What a whole-body test asks of a simulated run (wholebody_test, escape_kinds_test): the run's
// clearance, final error, local-minimum events, the heap allocations inside its cycles and
// whether the escape was ever active.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/alloc/alloc_counter.h"
#include "core/loop/simulation.h"
#include "core/world/scenario.h"

namespace tendril {

struct Outcome {
  double min_clearance = 1e9;  // body surface to obstacle surface, dense sampling [m]
  double final_error = 0;      // [m]
  long long local_minimum_events = 0;
  long long allocations = 0;  // heap allocations inside the simulated cycles
  bool escaped = false;       // the circulation was active at some point
};

// Runs `sc` to its end.
inline Outcome RunScenario(const Scenario& sc) {
  Simulation sim(sc);
  std::string error;
  EXPECT_TRUE(sim.Start(&error)) << error;
  Outcome o;
  const long long total = sim.TotalCycles();
  for (long long c = 0; c < total; ++c) {
    const long long before = ThreadAllocationCount();
    sim.Step();
    o.allocations += ThreadAllocationCount() - before;
    o.escaped = o.escaped || sim.planner_output().escaping;
  }
  o.min_clearance = sim.metrics().min_clearance;
  o.final_error = sim.metrics().final_tip_error;
  o.local_minimum_events = sim.planner_memory().local_minimum_events;
  return o;
}

}  // namespace tendril
