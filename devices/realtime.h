// Best-effort real-time scheduling for the threads that talk to devices and for the planner
// worker: on a loaded machine a normal thread can wait tens of ms for a CPU, longer than a
// drive's reply timeout. Every loop that runs at this priority blocks (poll, sleep) between
// bursts of work.
#pragma once

#include <pthread.h>

#include <string>

namespace tendril::devices {

// SCHED_FIFO at `priority` (1..99) for the calling thread; false (and no change) when the
// process may not (no CAP_SYS_NICE, or a restrictive RLIMIT_RTPRIO).
bool RaiseThreadPriority(int priority);

// The device link threads' SCHED_FIFO priority: above the planner worker's (10, `tendril gui
// --realtime-priority`), so a planner cycle never delays the reading of a reply
// (docs/DEVICES.md, Decisions: Threads).
inline constexpr int kLinkThreadPriority = 20;
// The planner's SCHED_FIFO priority on a device plant (`tendril run`'s loop, the GUI's worker by
// default): below the links', above every normal thread, so that a loaded machine does not
// starve the commands (the drive link ramps to zero after 100 ms without one).
inline constexpr int kPlannerThreadPriority = 10;
// The network interface's thread (app/interface): below the planner, above the emulators and
// every normal thread, so that a command or a state publication does not wait behind a build or
// the GUI's drawing (docs/INTERFACE.md, Numbers). It blocks in poll between messages, and its
// requests are rate-limited.
inline constexpr int kInterfaceThreadPriority = 5;

struct LinkThreadSetup {
  bool scheduled = false;      // SCHED_FIFO at kLinkThreadPriority granted
  bool memory_locked = false;  // the process's memory is locked (LockProcessMemory)
};
// For a thread that talks to a device (drive and tracker links): 1 us timer slack, SCHED_FIFO
// at kLinkThreadPriority and the process's memory locked, each when permitted.
LinkThreadSetup PrepareLinkThread();

// The emulators' SCHED_FIFO priority: a real device answers on its own hardware whatever the
// host's load, so a thread that stands in for one runs above every normal thread (a build on the
// same cores must not make the "device" late), yet below the planner and the links, whose CPU it
// must never take (docs/DEVICES.md, Decisions: Threads).
inline constexpr int kEmulatedDevicePriority = 1;

// For threads that stand in for a device (the emulators): SCHED_FIFO at kEmulatedDevicePriority
// when permitted, SCHED_OTHER otherwise, also when the thread that created them had a higher
// real-time priority (a new thread inherits it).
void UseDeviceScheduling();

// Wakes the calling thread within about 1 us of its sleep deadlines instead of the default
// 50 us timer slack (Linux; elsewhere nothing).
void TightenTimerSlack();

// mlockall(MCL_CURRENT | MCL_FUTURE): no page fault on a real-time path for memory touched
// later. Done only where it cannot starve the process: with CAP_IPC_LOCK or an unlimited
// RLIMIT_MEMLOCK (with a finite limit and no capability, MCL_FUTURE would make later
// allocations beyond the limit fail), and not under a sanitizer (its shadow memory is
// terabytes). False with *why otherwise. Process-wide; the first call decides and later calls
// return its result.
bool LockProcessMemory(std::string* why);

// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for state a link thread shares with
// normal-priority threads (the planner's Read and Command, the UI's stats): a holder that is
// preempted inside its few microseconds is raised to the waiting link thread's priority instead
// of keeping it off its line for as long as a loaded machine takes to run the holder again (up
// to 100 ms seen on 2 cores at load 8; docs/DEVICES.md, Timing). BasicLockable, for
// std::lock_guard.
class PiMutex {
 public:
  PiMutex();
  ~PiMutex();
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;
  void lock() { pthread_mutex_lock(&m_); }
  void unlock() { pthread_mutex_unlock(&m_); }
  bool try_lock() { return pthread_mutex_trylock(&m_) == 0; }

 private:
  pthread_mutex_t m_;
};

}  // namespace tendril::devices
