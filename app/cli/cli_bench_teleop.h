// `tendril bench --teleop N`: how long a SpaceMouse event takes to reach the planner
// (docs/TELEOP.md, Latency): from the event's send by a fake spacenavd, through libspnav, the
// teleop layer and the worker's command, to the first published state whose target moved.
#pragma once

namespace tendril::app {

// Sends `events` cap events (about 60 a second), prints the latency's median, p99 and maximum
// (a table, or JSON with `json`); returns the exit code (2 for a count outside 10..100000, 1 when
// the daemon or the planner cannot start or an event never arrives).
int TeleopLatencyBench(int events, bool json);

}  // namespace tendril::app
