// The JSON summary of a run (DESIGN.md 5).
#pragma once

#include <functional>
#include <ostream>

#include "core/json_writer.h"
#include "core/simulation.h"

namespace tendril::app {

// Optional parts a plant adds (issue 7): its own `faults` array, and more fields at the end.
struct RunSummaryExtras {
  std::function<void(JsonWriter&)> faults;
  std::function<void(JsonWriter&)> fields;
};

void WriteRunSummary(std::ostream& os, const Simulation& sim,
                     const RunSummaryExtras* extras = nullptr);

}  // namespace tendril::app
