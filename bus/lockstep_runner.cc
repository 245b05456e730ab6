#include "bus/lockstep_runner.h"

#include <algorithm>
#include <stdexcept>

#include "bus/stop_signal.h"

namespace hpp {

LockstepRunResult RunLockstep(LockstepNode& node, LockstepGate& gate, SimTime end, SimTime from) {
  LockstepRunResult result;
  const NodeSchedule schedule = node.schedule();
  for (SimTime t = schedule.NextTickAtOrAfter(from); t < end; t += schedule.period) {
    if (StopRequested()) {
      result.stopped = true;
      return result;
    }
    if (auto missing = gate.WaitForInputs(t)) {
      if (StopRequested()) {
        result.stopped = true;
        return result;
      }
      result.failure = std::move(missing);
      return result;
    }
    node.Tick(t);
    ++result.ticks;
  }
  return result;
}

InProcessScheduler::InProcessScheduler(SimTime base_step) : base_step_(base_step) {}

void InProcessScheduler::Add(LockstepNode& node, LockstepGate* gate, SimTime from) {
  const NodeSchedule s = node.schedule();
  s.Validate(base_step_);
  entries_.push_back({&node, gate, s, s.NextTickAtOrAfter(from)});
}

void InProcessScheduler::Remove(const LockstepNode& node) {
  std::erase_if(entries_, [&](const Entry& e) { return e.node == &node; });
}

std::int64_t InProcessScheduler::Run(SimTime end) {
  std::int64_t ticks = 0;
  while (true) {
    SimTime t = end;
    for (const auto& e : entries_) t = std::min(t, e.next);
    if (t >= end || StopRequested()) break;
    for (auto& e : entries_) {
      if (e.next != t) continue;
      if (e.gate != nullptr) {
        if (auto missing = e.gate->WaitForInputs(t)) {
          throw std::logic_error("InProcessScheduler: node '" + e.node->name() + "' at tick " +
                                 t.ToString() + " misses " + missing->ToString());
        }
      }
      e.node->Tick(t);
      e.next = t + e.schedule.period;
      ++ticks;
    }
  }
  return ticks;
}

}  // namespace hpp
