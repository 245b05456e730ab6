#pragma once
// Running lockstep nodes (SPEC R-T2, R-P2).
//
// A LockstepNode is node logic with a tick schedule: at each tick t it Takes the inputs visible
// at t, computes, and writes its outputs stamped t (exactly one sample per (topic, key) it
// produces, which is what lets its receivers use the data as the barrier).
//
// RunLockstep: one node in its own process (over DDS); waits at the gate before every tick.
// InProcessScheduler: many nodes in one process over the in-process bus; advances time straight
// to the next tick at which any node is scheduled and ticks every node scheduled then. Thanks to
// the lookahead of one base step the order of the nodes within a tick does not matter.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bus/lockstep_gate.h"
#include "bus/node_schedule.h"

namespace hpp {

class LockstepNode {
 public:
  virtual ~LockstepNode() = default;
  virtual std::string name() const = 0;
  virtual NodeSchedule schedule() const = 0;
  virtual void Tick(SimTime t) = 0;
};

struct LockstepRunResult {
  std::int64_t ticks = 0;
  std::optional<MissingInput> failure;  // set when an input did not arrive within the grace
  bool stopped = false;                 // a stop was requested (bus/stop_signal.h) before a tick
};

// Ticks `node` at its scheduled ticks from <= t < end; stops at the first gate failure or when a
// stop is requested (checked before every tick and while the gate waits).
LockstepRunResult RunLockstep(LockstepNode& node, LockstepGate& gate, SimTime end, SimTime from = kZeroTime);

// The same ticks and results as RunLockstep, but a tick runs on the thread that delivers its last
// missing input (a DDS listener thread; the gate's InputSignal calls back, see InputSignal::Driver)
// instead of waking the caller's thread, which only watches: it returns when the run segment is
// done, a stop is requested (within 0.25 s), or no tick was possible for the gate's grace (the
// missing input logged as by WaitForInputs). Over DDS this halves the thread wake-ups of a node
// per tick. Node::Tick must therefore not depend on the calling thread. An exception thrown by
// Tick stops the ticks and is rethrown here.
LockstepRunResult RunLockstepOnArrival(LockstepNode& node, LockstepGate& gate, SimTime end, SimTime from = kZeroTime);

class InProcessScheduler {
 public:
  explicit InProcessScheduler(SimTime base_step);
  // The gate (optional) is waited on before each tick. Over the in-process bus nothing can be
  // missing unless a producer does not follow its declared schedule; over an asynchronous bus
  // (DDS in one thread, used by the tests) the wait covers the transport. A missing input after
  // the gate's grace throws std::logic_error.
  // The node's first tick is its first scheduled tick >= from (a restarted node, issue #7).
  void Add(LockstepNode& node, LockstepGate* gate = nullptr, SimTime from = kZeroTime);
  // The node ticks no more (a killed node); a no-op for a node that was never added.
  void Remove(const LockstepNode& node);
  // Runs all nodes for t < end, or until a stop is requested (bus/stop_signal.h: checked
  // before each tick round); returns the number of node ticks.
  std::int64_t Run(SimTime end);

 private:
  struct Entry {
    LockstepNode* node;
    LockstepGate* gate;
    NodeSchedule schedule;
    SimTime next;
  };
  SimTime base_step_;
  std::vector<Entry> entries_;
};

}  // namespace hpp
