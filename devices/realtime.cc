#include "devices/realtime.h"

#include <pthread.h>
#include <sched.h>

namespace tendril::devices {

bool RaiseThreadPriority(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

}  // namespace tendril::devices
