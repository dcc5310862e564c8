// `tendril bench --wake-latency S`: how late this machine wakes the planner's loop when the
// loop does nothing (docs/ARCHITECTURE.md, Threads: the machine's share), for a host that is
// to run the prototype.
#pragma once

namespace tendril::app {

// Runs the worker's fixed-rate loop (1 kHz, SCHED_FIFO 10 and locked memory where permitted)
// with an empty cycle for `seconds` on a thread of its own, prints its period error and
// wake-up lateness (a table, or JSON with `json`); returns the exit code (2 for a duration
// outside 0.1..3600 s).
int WakeLatencyBench(double seconds, bool json);

}  // namespace tendril::app
