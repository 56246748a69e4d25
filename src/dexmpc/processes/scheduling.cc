#include "dexmpc/processes/scheduling.h"

#include <sched.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace dexmpc {

bool UseRealTimePriority(int priority, const char* name) {
  if (priority <= 0) return false;
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) return true;
  std::fprintf(stderr, "%s: warning: no real-time priority (SCHED_FIFO %d: %s); its loop runs at normal priority\n",
               name, priority, std::strerror(errno));
  return false;
}

}  // namespace dexmpc
