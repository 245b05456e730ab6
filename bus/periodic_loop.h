#pragma once
// Real-time pacing (SPEC R-T3), written once for every node.
//
// Tick k (sim time t_k = k * period) is started at wall time  w_k = w_0 + t_k / speed_factor,
// by std::this_thread::sleep_until on the steady clock. A tick whose callback finishes after
// w_{k+1} is an overrun: it is counted, logged (throttled: at most once per wall second), and
// the loop goes on at once with the next tick (sim time never skips, the loop catches up).

#include <chrono>
#include <cstdint>
#include <functional>

#include "core/time/sim_time.h"

namespace hpp {

struct PeriodicLoopParams {
  SimTime period = kDefaultBaseStep;
  double speed_factor = 1.0;  // sim seconds per wall second

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

struct PeriodicLoopStats {
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;
  std::int64_t max_start_late_ns = 0;  // worst lateness of a tick start vs its slot
};

class PeriodicLoop {
 public:
  explicit PeriodicLoop(PeriodicLoopParams params);
  // Calls tick(t_k) for t_k < end; the callback returns false to stop early. w_0 is now.
  PeriodicLoopStats Run(SimTime end, const std::function<bool(SimTime)>& tick) const;
  // A loop that joins a running clock (a restarted process in real time): tick 0 was due at
  // `origin`, and the ticks t_k in [from, end) are run. Ticks whose slots have passed already run
  // at once, one after the other, and count as overruns (sim time never skips).
  PeriodicLoopStats Run(SimTime from, SimTime end, std::chrono::steady_clock::time_point origin,
                        const std::function<bool(SimTime)>& tick) const;

 private:
  PeriodicLoopParams params_;
};

}  // namespace hpp
