#include "bus/lockstep_gate.h"

#include <spdlog/spdlog.h>

namespace hpp {

LockstepGate::LockstepGate(InputSignal& signal, std::chrono::milliseconds grace)
    : signal_(signal), grace_(grace) {}

std::optional<MissingInput> LockstepGate::Check(SimTime t) const {
  for (const ReaderBase* r : readers_) {
    if (auto m = r->FirstMissing(t)) return m;
  }
  return std::nullopt;
}

std::optional<MissingInput> LockstepGate::WaitForInputs(SimTime t) {
  std::uint64_t seen = signal_.count();
  auto missing = Check(t);
  if (!missing) return std::nullopt;
  ++blocking_waits_;
  const auto deadline = std::chrono::steady_clock::now() + grace_;
  while (missing) {
    if (std::chrono::steady_clock::now() >= deadline) {
      spdlog::error("lockstep: at tick {} gave up after {} ms waiting for {}", t.ToString(),
                    grace_.count(), missing->ToString());
      return missing;
    }
    seen = signal_.WaitChange(seen, deadline);
    missing = Check(t);
  }
  return std::nullopt;
}

}  // namespace hpp
