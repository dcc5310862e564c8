// The reach benchmark's per-task records (docs/CONVENTIONS.md, Global guide: reach benchmark):
// one JSON line per task and mode, read back for a merge, and the table of a merge. Shared by
// `tendril bench --reach` and the Python module (docs/PYTHON.md), so a study run elsewhere writes
// the same lines byte for byte.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/loop/reach_run.h"

namespace tendril {

// One line of the per-task JSON.
struct ReachRecord {
  long long task = 0;  // k in 1..N
  std::string mode;    // ReachModeName
  bool reached = false, contact = false;
  double final_error_mm = 0;
  double time_to_reach_s = -1;  // < 0: never within the tolerance (JSON null)
  std::vector<double> plan_ms;  // wall-clock time of each global plan (not reproducible) [ms]
};

// The record of task k's run `outcome` in `mode`.
ReachRecord MakeReachRecord(long long k, ReachMode mode, const ReachOutcome& outcome);
// The scenario task k runs in `mode`: ReachTaskScenario with the mode's parameters.
Scenario ReachModeScenario(const Scenario& base, const ReachTask& task, ReachMode mode);
// Task k (1..N) of seed S: GenerateReachTask's task S * 1000000 + k from `base`'s start.
ReachTask ReachTaskOfSeed(const Scenario& base, long long seed, long long k);

// The record as one JSON line (with its newline).
void WriteReachRecord(std::ostream& os, const ReachRecord& r);
std::string ReachRecordLine(const ReachRecord& r);
// A line written by WriteReachRecord; false with *error naming the missing or bad field.
bool ParseReachRecord(const std::string& line, ReachRecord* r, std::string* error);
// The Markdown table `tendril bench --reach-merge` prints: one row per mode, in AllReachModes'
// order.
std::string ReachTable(const std::vector<ReachRecord>& records);

}  // namespace tendril
