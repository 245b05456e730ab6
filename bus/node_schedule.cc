#include "bus/node_schedule.h"

#include <stdexcept>

namespace hpp {

void NodeSchedule::Validate(SimTime base_step) const {
  if (base_step <= kZeroTime) {
    throw std::invalid_argument("NodeSchedule: base_step must be > 0, got " + base_step.ToString());
  }
  if (period <= kZeroTime || !period.IsMultipleOf(base_step)) {
    throw std::invalid_argument("NodeSchedule: period must be a positive multiple of the base step " +
                                base_step.ToString() + ", got " + period.ToString());
  }
  if (offset < kZeroTime || (offset != kZeroTime && !offset.IsMultipleOf(base_step))) {
    throw std::invalid_argument("NodeSchedule: offset must be a non-negative multiple of the base step " +
                                base_step.ToString() + ", got " + offset.ToString());
  }
}

bool NodeSchedule::IsTick(SimTime t) const {
  if (t < offset) return false;
  return (t - offset).ns() % period.ns() == 0;
}

SimTime NodeSchedule::NextTickAtOrAfter(SimTime t) const {
  if (t <= offset) return offset;
  const std::int64_t k = (t - offset + period - SimTime::FromNanoseconds(1)).DivFloor(period);
  return offset + period * k;
}

std::optional<SimTime> NodeSchedule::LastTickAtOrBefore(SimTime t) const {
  if (t < offset) return std::nullopt;
  return offset + period * (t - offset).DivFloor(period);
}

}  // namespace hpp
