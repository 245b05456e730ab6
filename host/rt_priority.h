#pragma once
// --rt-priority (hpp_launch and every node): run the node processes under SCHED_FIFO, so that a
// busy machine (builds, other runs) cannot delay their ticks. Priorities 1..kMaxRtPriority (99
// is left to the kernel's own threads). The kernel's real-time throttling (sched_rt_runtime_us,
// 95 % of each second by default) still leaves the rest of the machine a share.

#include <string>

namespace hpp {

inline constexpr int kMaxRtPriority = 98;
// hpp_launch --rt-priority auto in real time: above every normal process, below the kernel's
// threaded interrupt handlers (priority 50), which must still run.
inline constexpr int kRealTimeAutoPriority = 20;

// Switches the calling thread, and every thread it starts afterwards, to SCHED_FIFO at
// `priority` (1..kMaxRtPriority). Returns "" on success, else the reason (EPERM: not root, no
// CAP_SYS_NICE, RLIMIT_RTPRIO too low).
std::string SetRealTimePriority(int priority);

// Whether this process may use SCHED_FIFO at `priority`: switches the calling thread and back to
// SCHED_OTHER. "" if it may, else the reason.
std::string CheckRealTimePriority(int priority);

}  // namespace hpp
