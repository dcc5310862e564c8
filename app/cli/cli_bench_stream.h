// `tendril bench --stream`: the network interface on loopback (docs/INTERFACE.md, Numbers).
#pragma once

#include <string>

namespace tendril::app {

// Runs `scenario` in a planner worker at 1 kHz behind an interface server on 127.0.0.1 (a
// kernel-picked port pair) and measures, with a ZeroMQ client in this process: command send to
// the first snapshot of the cycle that applied it (p50, p99, max over 500 set_target requests
// 10 ms apart), the state publication interval's error against 4 ms (250 Hz, for `seconds`),
// and `seconds` of 1,000 requests per second (lost replies, busy replies, achieved rate).
// Prints a table, or JSON with `json`; returns the exit code.
int StreamBench(const std::string& scenario, double seconds, bool json);

}  // namespace tendril::app
