#include "devices/realtime.h"

#include <pthread.h>
#include <sched.h>

#if defined(__linux__)
#include <linux/capability.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#endif

#include <mutex>

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
#define TENDRIL_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
#define TENDRIL_SANITIZED 1
#endif
#endif

namespace tendril::devices {
namespace {

#if defined(__linux__)
#if !defined(TENDRIL_SANITIZED)
bool HasIpcLock() {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  return (data[CAP_IPC_LOCK / 32].effective & (1u << (CAP_IPC_LOCK % 32))) != 0;
}
#endif

bool TryLockMemory(std::string* why) {
#if defined(TENDRIL_SANITIZED)
  *why = "memory not locked: sanitizer build";
  return false;
#else
  rlimit limit{};
  const bool unlimited = getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY;
  if (!unlimited && !HasIpcLock()) {
    *why = "memory not locked: no CAP_IPC_LOCK and RLIMIT_MEMLOCK is " +
           std::to_string(limit.rlim_cur / 1024) + " KiB (ulimit -l unlimited allows it)";
    return false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    *why = std::string("memory not locked: mlockall: ") + std::strerror(errno);
    return false;
  }
  return true;
#endif
}
#endif

}  // namespace

PiMutex::PiMutex() {
  pthread_mutexattr_t attr;
  pthread_mutexattr_init(&attr);
  pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);  // where unsupported: a plain one
  pthread_mutex_init(&m_, &attr);
  pthread_mutexattr_destroy(&attr);
}

PiMutex::~PiMutex() { pthread_mutex_destroy(&m_); }

bool RaiseThreadPriority(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

LinkThreadSetup PrepareLinkThread() {
  LinkThreadSetup setup;
  TightenTimerSlack();
  setup.scheduled = RaiseThreadPriority(kLinkThreadPriority);
  std::string why;
  setup.memory_locked = LockProcessMemory(&why);
  return setup;
}

void UseDeviceScheduling() {
  if (RaiseThreadPriority(kEmulatedDevicePriority)) return;
  sched_param p{};
  p.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &p);
}

void TightenTimerSlack() {
#if defined(__linux__)
  prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
#endif
}

bool LockProcessMemory(std::string* why) {
  static std::once_flag once;
  static bool locked = false;
  static std::string reason;
#if defined(__linux__)
  std::call_once(once, [] { locked = TryLockMemory(&reason); });
#else
  std::call_once(once, [] { reason = "memory not locked: not Linux"; });
#endif
  if (!locked) *why = reason;
  return locked;
}

}  // namespace tendril::devices
