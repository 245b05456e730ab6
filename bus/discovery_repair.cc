#include "bus/discovery_repair.h"

#include <stdexcept>
#include <string>

namespace hpp {

void DiscoveryRepair::Params::Validate() const {
  const auto ms = [](Clock::duration d) {
    return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(d).count()) + " ms";
  };
  if (stuck_handshake_after <= Clock::duration::zero()) {
    throw std::invalid_argument("DiscoveryRepair: stuck_handshake_after must be > 0, got " + ms(stuck_handshake_after));
  }
  if (no_progress_after <= Clock::duration::zero()) {
    throw std::invalid_argument("DiscoveryRepair: no_progress_after must be > 0, got " + ms(no_progress_after));
  }
  if (max_rebuilds < 0) {
    throw std::invalid_argument("DiscoveryRepair: max_rebuilds must be >= 0, got " + std::to_string(max_rebuilds));
  }
}

DiscoveryRepair::DiscoveryRepair(Params params, Clock::time_point now) : params_(params), progress_at_(now) {
  params_.Validate();
}

DiscoveryRepair::Cause DiscoveryRepair::Poll(Clock::time_point now, long matched, bool complete,
                                             std::optional<Clock::duration> oldest_handshake, bool asked_by_peer) {
  if (matched != last_matched_) {
    last_matched_ = matched;
    progress_at_ = now;
  }
  if (complete || rebuilds_ >= params_.max_rebuilds) return Cause::kNone;
  if (asked_by_peer) return Cause::kAskedByPeer;
  if (oldest_handshake && *oldest_handshake >= params_.stuck_handshake_after) return Cause::kStuckHandshake;
  if (now - progress_at_ >= params_.no_progress_after) return Cause::kNoProgress;
  return Cause::kNone;
}

void DiscoveryRepair::Rebuilt(Clock::time_point now) {
  ++rebuilds_;
  last_matched_ = 0;  // a new participant starts with no match
  progress_at_ = now;
}

const char* ToString(DiscoveryRepair::Cause cause) {
  switch (cause) {
    case DiscoveryRepair::Cause::kStuckHandshake: return "a security handshake has not finished";
    case DiscoveryRepair::Cause::kNoProgress: return "no endpoint has matched a new peer";
    case DiscoveryRepair::Cause::kAskedByPeer: return "a peer asked for a new participant";
    case DiscoveryRepair::Cause::kNone: break;
  }
  return "none";
}

}  // namespace hpp
