#pragma once
// --rt-priority (hpp_launch and every node): run the node processes under SCHED_FIFO, so that a
// busy machine (builds, other runs) cannot delay their ticks. Priorities 1..kMaxRtPriority (99
// is left to the kernel's own threads). The kernel's real-time throttling (sched_rt_runtime_us,
// 95 % of each second by default) still leaves the rest of the machine a share.
// --sched-batch (every node in lockstep, unless hpp_launch --lockstep-scheduler normal): run the
// node processes under SCHED_BATCH. A waking SCHED_BATCH task never preempts the running one, so
// the grid writes its frequency to the 34 assets of the reference plant without being preempted by
// each asset it wakes (measured on SCHED_OTHER: about 7 involuntary switches of the grid's
// delivering thread per 20 ms tick), and every woken node runs its tick to its end. Same weight
// (nice) as SCHED_OTHER, no privilege needed.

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

// Switches the calling thread, and every thread it starts afterwards, to SCHED_BATCH. Returns ""
// on success, else the reason.
std::string SetBatchScheduling();

}  // namespace hpp
