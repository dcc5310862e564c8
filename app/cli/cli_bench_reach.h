// `tendril bench --reach N`: the reach benchmark of the global guide (docs/CONVENTIONS.md,
// Global guide: reach benchmark), its shards and their merge.
#pragma once

#include <string>
#include <vector>

namespace tendril::app {

struct ReachBenchOptions {
  long long tasks = 0;    // N
  long long seed = 1;     // S
  std::string shard;      // "I/K" or ""
  std::string json_file;  // per-task JSON lines ("" : none; "-" : stdout instead of the table)
  std::vector<std::string> merge;  // shard files to merge instead of running
  long long task = 0;              // --task K: only task K of 1..N (0: every task of the shard)
  std::string mode;                // --mode NAME: only this mode ("": all)
  std::string save_scenario;       // --save-scenario FILE: task K's scenario in the mode
};

// Runs (or merges) and prints the table; returns the exit code.
int ReachBench(const ReachBenchOptions& opt);

}  // namespace tendril::app
