#pragma once
// Lockstep input barrier of one node (SPEC R-T2). The data is the barrier: before its tick t a
// node waits until every expected producer's sample stamped at its last tick <= t - base_step has
// arrived (ReaderBase::FirstMissing). There is no grant/ack round per tick; a tick at which the
// node is not scheduled is never visited. A dead or slow producer ends the wait after a wall-clock
// grace with a logged error naming the missing (topic, key, stamp).

#include <chrono>
#include <optional>
#include <vector>

#include "bus/input_signal.h"
#include "bus/reader.h"

namespace hpp {

class LockstepGate {
 public:
  LockstepGate(InputSignal& signal, std::chrono::milliseconds grace);

  void Watch(const ReaderBase& reader) { readers_.push_back(&reader); }

  // Non-blocking: the first input due at t that has not arrived.
  std::optional<MissingInput> Check(SimTime t) const;
  std::size_t CountMissing(SimTime t) const;
  // Blocks until all inputs due at t have arrived (nullopt) or the grace ran out (the missing
  // input, also logged as an error). A stop request (bus/stop_signal.h) ends the wait within
  // a wall second, returning the input still missing without an error.
  std::optional<MissingInput> WaitForInputs(SimTime t);

  std::uint64_t blocking_waits() const { return blocking_waits_; }
  void CountBlockingWait() { ++blocking_waits_; }
  InputSignal& signal() { return signal_; }
  std::chrono::milliseconds grace() const { return grace_; }

 private:
  InputSignal& signal_;
  std::chrono::milliseconds grace_;
  std::vector<const ReaderBase*> readers_;
  std::uint64_t blocking_waits_ = 0;
};

}  // namespace hpp
