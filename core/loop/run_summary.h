// The JSON summary of a run (docs/CONVENTIONS.md, Command line): what `tendril run` prints and
// what the Python module's Simulation.run() returns (docs/PYTHON.md).
#pragma once

#include <functional>
#include <ostream>

#include "core/base/json_writer.h"
#include "core/loop/simulation.h"

namespace tendril {

// Optional parts a plant adds: its own `faults` array, and more fields at the end.
struct RunSummaryExtras {
  std::function<void(JsonWriter&)> faults;
  std::function<void(JsonWriter&)> fields;
};

void WriteRunSummary(std::ostream& os, const Simulation& sim,
                     const RunSummaryExtras* extras = nullptr);

}  // namespace tendril
