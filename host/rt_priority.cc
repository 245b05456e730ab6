#include "host/rt_priority.h"

#include <sched.h>

#include <cerrno>
#include <cstring>

namespace hpp {

std::string SetRealTimePriority(int priority) {
  if (priority < 1 || priority > kMaxRtPriority) {
    return "priority must be in 1.." + std::to_string(kMaxRtPriority) + ", got " + std::to_string(priority);
  }
  sched_param param{};
  param.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    const int err = errno;
    return std::string("cannot switch to SCHED_FIFO: ") + std::strerror(err) +
           (err == EPERM ? " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at least the priority)" : "");
  }
  return {};
}

std::string CheckRealTimePriority(int priority) {
  std::string err = SetRealTimePriority(priority);
  if (!err.empty()) return err;
  sched_param normal{};
  normal.sched_priority = 0;
  if (::sched_setscheduler(0, SCHED_OTHER, &normal) != 0) {
    return std::string("cannot return to SCHED_OTHER: ") + std::strerror(errno);
  }
  return {};
}

std::string SetBatchScheduling() {
  sched_param param{};
  param.sched_priority = 0;
  if (::sched_setscheduler(0, SCHED_BATCH, &param) != 0) {
    return std::string("cannot switch to SCHED_BATCH: ") + std::strerror(errno);
  }
  return {};
}

}  // namespace hpp
