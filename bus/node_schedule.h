#pragma once
// Tick schedule of a lockstep node (SPEC R-T5): ticks at t_k = offset + k * period, k >= 0.
// Period and offset are whole multiples of the base step (checked by Validate).

#include <optional>
#include <string>

#include "core/time/sim_time.h"

namespace hpp {

struct NodeSchedule {
  SimTime period = kDefaultBaseStep;
  SimTime offset = kZeroTime;

  // Throws std::invalid_argument naming period/offset and the bad value.
  void Validate(SimTime base_step) const;

  bool IsTick(SimTime t) const;
  // First tick >= t.
  SimTime NextTickAtOrAfter(SimTime t) const;
  // Last tick <= t, or nullopt when t is before the first tick.
  std::optional<SimTime> LastTickAtOrBefore(SimTime t) const;
};

}  // namespace hpp
