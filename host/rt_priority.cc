#include "host/rt_priority.h"

#include <sched.h>

#include <cerrno>
#include <cstring>

namespace hpp {
namespace {

// Switches the calling thread to `policy` at `priority`: "" on success, else errno's text.
std::string Switch(int policy, int priority, const char* what) {
  sched_param param{};
  param.sched_priority = priority;
  if (::sched_setscheduler(0, policy, &param) != 0) {
    const int err = errno;
    return std::string(what) + std::strerror(err) +
           (err == EPERM && policy == SCHED_FIFO ? " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at least the priority)"
                                                 : "");
  }
  return {};
}

}  // namespace

std::string SetRealTimePriority(int priority) {
  if (priority < 1 || priority > kMaxRtPriority) {
    return "priority must be in 1.." + std::to_string(kMaxRtPriority) + ", got " + std::to_string(priority);
  }
  return Switch(SCHED_FIFO, priority, "cannot switch to SCHED_FIFO: ");
}

std::string CheckRealTimePriority(int priority) {
  if (std::string err = SetRealTimePriority(priority); !err.empty()) return err;
  return Switch(SCHED_OTHER, 0, "cannot return to SCHED_OTHER: ");
}

std::string SetBatchScheduling() { return Switch(SCHED_BATCH, 0, "cannot switch to SCHED_BATCH: "); }

}  // namespace hpp
