// Best-effort real-time scheduling for the threads that talk to devices: on a loaded machine a
// normal thread can wait tens of ms for a CPU, longer than a drive's reply timeout. Every loop
// that runs at this priority blocks (poll, sleep) between bursts of work.
#pragma once

namespace tendril::devices {

// SCHED_FIFO at `priority` (1..99) for the calling thread; false (and no change) when the
// process may not (no CAP_SYS_NICE, or a restrictive RLIMIT_RTPRIO).
bool RaiseThreadPriority(int priority);

}  // namespace tendril::devices
