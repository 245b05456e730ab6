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
  for (std::size_t i = 0; i < absent.size(); ++i) {
    if (!(absent[i].to > absent[i].from) || (i > 0 && absent[i].from < absent[i - 1].to)) {
      throw std::invalid_argument("NodeSchedule: absence windows must be non-empty, sorted and disjoint (window " +
                                  std::to_string(i) + ")");
    }
  }
  if (offset < kZeroTime || (offset != kZeroTime && !offset.IsMultipleOf(base_step))) {
    throw std::invalid_argument("NodeSchedule: offset must be a non-negative multiple of the base step " +
                                base_step.ToString() + ", got " + offset.ToString());
  }
}

bool NodeSchedule::IsAbsent(SimTime t) const {
  for (const auto& w : absent) {
    if (t >= w.from && t < w.to) return true;
  }
  return false;
}

bool NodeSchedule::IsTick(SimTime t) const {
  if (t < offset || IsAbsent(t)) return false;
  return (t - offset).ns() % period.ns() == 0;
}

SimTime NodeSchedule::NextTickAtOrAfter(SimTime t) const {
  SimTime tick = offset;
  if (t > offset) {
    const std::int64_t k = (t - offset + period - SimTime::FromNanoseconds(1)).DivFloor(period);
    tick = offset + period * k;
  }
  for (const auto& w : absent) {  // windows are sorted: skip each one the tick falls into
    if (tick >= w.from && tick < w.to) {
      if (w.to >= kMaxSimTime) return kMaxSimTime;
      tick = NextTickAtOrAfter(w.to);
    }
  }
  return tick;
}

std::optional<SimTime> NodeSchedule::LastTickAtOrBefore(SimTime t) const {
  if (t < offset) return std::nullopt;
  SimTime tick = offset + period * (t - offset).DivFloor(period);
  for (auto w = absent.rbegin(); w != absent.rend(); ++w) {  // latest window first
    if (tick >= w->from && tick < w->to) {
      if (w->from <= offset) return std::nullopt;
      tick = offset + period * (w->from - offset - SimTime::FromNanoseconds(1)).DivFloor(period);
    }
  }
  return tick;
}

std::optional<NodeSchedule> NewestSeenTicks(const NodeSchedule& producer, const NodeSchedule& consumer,
                                            SimTime base_step, SimTime delay) {
  if (!consumer.period.IsMultipleOf(producer.period)) return std::nullopt;
  // Last producer tick <= the consumer's first tick - base_step - delay, then every consumer period.
  const SimTime latest = consumer.offset - base_step - delay;
  SimTime first = producer.offset + producer.period * (latest - producer.offset).DivFloor(producer.period);
  const std::int64_t wraps = (first - producer.offset).DivFloor(consumer.period);  // <= 0: move to >= offset
  first = first - consumer.period * wraps;
  NodeSchedule s;
  s.period = consumer.period;
  s.offset = first;
  s.absent = producer.absent;
  return s;
}

}  // namespace hpp
