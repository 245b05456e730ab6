#include "bus/lockstep_gate.h"

#include <spdlog/spdlog.h>

#include "bus/stop_signal.h"

namespace hpp {

LockstepGate::LockstepGate(InputSignal& signal, std::chrono::milliseconds grace)
    : signal_(signal), grace_(grace) {}

std::optional<MissingInput> LockstepGate::Check(SimTime t) const {
  for (const ReaderBase* r : readers_) {
    if (auto m = r->FirstMissing(t)) return m;
  }
  return std::nullopt;
}

std::size_t LockstepGate::CountMissing(SimTime t) const {
  std::size_t n = 0;
  for (const ReaderBase* r : readers_) n += r->CountMissing(t);
  return n;
}

std::optional<MissingInput> LockstepGate::WaitForInputs(SimTime t) {
  std::uint64_t seen = signal_.count();
  auto missing = Check(t);
  if (!missing) return std::nullopt;
  ++blocking_waits_;
  const auto deadline = std::chrono::steady_clock::now() + grace_;
  const auto start = std::chrono::steady_clock::now();
  bool reported = false;
  while (missing) {
    if (StopRequested()) return missing;  // the caller sees the stop (RunLockstep)
    if (!reported && std::chrono::steady_clock::now() - start >= std::chrono::seconds(5)) {
      spdlog::warn("lockstep: at tick {} still waiting after 5 s for {}", t.ToString(), missing->ToString());
      reported = true;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      spdlog::error("lockstep: at tick {} gave up after {} ms waiting for {}", t.ToString(),
                    grace_.count(), missing->ToString());
      return missing;
    }
    // Every missing sample bumps the signal at least once when it arrives: sleep until as many
    // arrivals as samples missing (counted after `seen` was read, so never too many).
    const std::size_t n = std::max<std::size_t>(1, CountMissing(t));
    signal_.WaitUntilCount(seen + n, std::min(deadline, std::chrono::steady_clock::now() + std::chrono::seconds(1)));
    seen = signal_.count();
    missing = Check(t);
  }
  return std::nullopt;
}

}  // namespace hpp
