#pragma once
// What every node of the emulator (asset, plant, HPPC, grid) is to its host: a lockstep node
// with an id, the readers that gate its ticks, and the number of peers each endpoint must be
// matched with before the run starts (DDS discovery; ignored in process).

#include <cstdint>
#include <vector>

#include "bus/lockstep_runner.h"
#include "bus/reader.h"

namespace hpp {

class EmulatorNode : public LockstepNode {
 public:
  virtual std::uint32_t id() const = 0;
  // Readers whose expected producers gate each tick (R-T2).
  virtual std::vector<const ReaderBase*> gated_inputs() const = 0;
  // After the last tick (counters, final diagnostics). Default: nothing.
  virtual void Finish() {}
  // This object is a restarted node's new life (issue #7): its first tick is `join_at` and it
  // must start bumplessly from what it measures then. Default: nothing special.
  virtual void PrepareRejoin(SimTime join_at) { (void)join_at; }
};

// Latest visible sample of one key from a reader's Take() output (items are ordered by
// visibility, so the last match is the newest visible one). Returns nullptr if none.
template <class Items>
auto LatestOf(const Items& items, std::uint32_t key) -> decltype(&items.front().sample) {
  decltype(&items.front().sample) latest = nullptr;
  for (const auto& item : items) {
    if (item.sample.id() == key) latest = &item.sample;
  }
  return latest;
}

}  // namespace hpp
