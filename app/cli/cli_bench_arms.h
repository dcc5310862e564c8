// `tendril bench --arms N [--seed S] [--preset arm|paper] [--json]`: the defaults benchmark
// (docs/CONVENTIONS.md, Scenario and robot files: presets): N random reachable static targets
// on random arms of each size of 1-5 segments of 50-250 mm, run with the preset's parameters.
#pragma once

#include <string>

namespace tendril::app {

struct ArmsBenchOptions {
  long long per_size = 0;  // N tasks per segment count
  long long seed = 1;      // S: task k of size n is ArmReachScenario(n, S * 1000000 + k)
  std::string preset = "arm";
  bool json = false;
};

// Runs the tasks and prints the table (or JSON); returns the exit code.
int ArmsBench(const ArmsBenchOptions& opt);

}  // namespace tendril::app
