#pragma once
// When a secured participant that waits for its endpoints to match before the run should delete
// itself and start discovery and every authentication handshake anew (DdsBus::WaitForMatched).
//
// Fast DDS 2.9.1 now and then leaves a pair of secured participants unmatched for good. Two
// signs are watched, both only while some endpoint still misses a peer:
//   - a handshake with a discovered secured peer has been in progress for `stuck_handshake_after`;
//   - no endpoint's match count has changed for `no_progress_after` (the handshake looked
//     finished, or the peer was never reported, yet the endpoints never matched);
//   - a peer asked for it (its side of a handshake with this participant is stuck).
// Each rebuild restarts both clocks; at most `max_rebuilds` per process life. DDS-free, so that
// the policy is tested without a transport.

#include <chrono>
#include <optional>

namespace hpp {

class DiscoveryRepair {
 public:
  using Clock = std::chrono::steady_clock;
  struct Params {
    Clock::duration stuck_handshake_after = std::chrono::seconds(10);
    Clock::duration no_progress_after = std::chrono::seconds(15);
    int max_rebuilds = 4;
    // Throws std::invalid_argument naming the field and the bad value.
    void Validate() const;
  };
  enum class Cause { kNone, kStuckHandshake, kNoProgress, kAskedByPeer };

  DiscoveryRepair(Params params, Clock::time_point now);

  // One poll of the wait. `matched`: the sum of the endpoints' match counts; `complete`: every
  // endpoint has its peers; `oldest_handshake`: how long the oldest unfinished handshake has run;
  // `asked_by_peer`: a peer whose handshake with this participant is stuck asked for a rebuild
  // since the last poll (the peer saw what this side cannot: see dds/dds_bus.cc). Returns why
  // the participant should be rebuilt now, or kNone; a rebuild is counted when Rebuilt() is
  // called. A complete wait and a spent budget never rebuild.
  Cause Poll(Clock::time_point now, long matched, bool complete, std::optional<Clock::duration> oldest_handshake,
             bool asked_by_peer = false);
  void Rebuilt(Clock::time_point now);

  int rebuilds() const { return rebuilds_; }
  // How long the match counts have not changed, at `now`.
  Clock::duration since_progress(Clock::time_point now) const { return now - progress_at_; }

 private:
  Params params_;
  int rebuilds_ = 0;
  long last_matched_ = 0;
  Clock::time_point progress_at_;
};

const char* ToString(DiscoveryRepair::Cause cause);

}  // namespace hpp
