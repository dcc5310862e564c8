// The JSON summary of a run (DESIGN.md 5).
#pragma once

#include <ostream>

#include "core/simulation.h"

namespace tendril::app {

void WriteRunSummary(std::ostream& os, const Simulation& sim);

}  // namespace tendril::app
