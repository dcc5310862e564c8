// Re-runs the planner on a recording: every cycle's recorded inputs (actuator state, measured
// tip, target, obstacles) with the parameters in effect and the planner's memory carried along
// as the run carried it (fresh at each part and reset), and compares what the planner gave then
// with what it gives now. On the machine and build that recorded it, every number matches to
// the bit: the recording is the run, and the run can be checked from it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/record/recording.h"
#include "core/world/scenario.h"

namespace tendril {

struct VerifyResult {
  long long cycles = 0;           // cycles re-planned
  long long mismatches = 0;       // cycles whose planner output differs from the recorded one
  long long first_mismatch = -1;  // its index in Recording::cycles, or -1
  std::string first_detail;       // what differs there
  double max_qdot_error = 0;      // largest |qdot now - qdot recorded| over non-HOLD cycles
  // A recording begun in the middle of a run (docs/CONVENTIONS.md, Recordings: failures): the
  // time of its first cycle, else -1. The planner's memory then (the local-minimum window, an
  // escape) is not in the file, so its cycles up to the first restart are re-planned from a fresh
  // memory; those that differ cannot be judged and are counted here instead of as mismatches.
  double started_at_s = -1;
  long long unverified = 0;
  long long first_unverified = -1;  // its index in Recording::cycles, or -1
  std::string unverified_detail;    // what differs there
};

// `parts[k]` is the loaded scenario of rec.scenarios[k] (LoadRecordedScenario).
VerifyResult VerifyRecording(const Recording& rec, const std::vector<Scenario>& parts);

}  // namespace tendril
