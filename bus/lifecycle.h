#pragma once
// Start/stop handshake of a lockstep run: two rounds per run, none per tick.
//
//   member (every node)                       master (grid_node or the launcher)
//   create endpoints, WaitForMatched
//   AnnounceReady() ------- READY(id) ------> WaitForReady({ids})
//   WaitForStart()  <------ START(run_end) --- Start(run_end)
//   ... ticks t < run_end ...
//   WaitForAcknowledgments, AnnounceDone() -> WaitForDone({ids})
//
// Two topics with QoS profile "hpp_lifecycle" (reliable, transient-local, KEEP_LAST 1 per key), so
// a late joiner still sees START and the master still sees READY: members write on
// kTopicLifecycleUp, which the master reads, and read kTopicLifecycleDown, which the master
// writes. A star, not a mesh: with one topic written and read by every node, N processes made
// N^2 endpoint matches (15,600 for the 125 processes of the 120-asset plant) for two messages
// each. Key = node id; the master uses its own id. DONE implies READY. A member's lifecycle
// endpoints ask for one match (the master) in Bus::WaitForMatched.
// Restarts (issue #7) need every node to see a restarted node's rejoin announcement: members
// built with hear_peers also read kTopicLifecycleUp (only in scenarios with restarts).

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "idl/hpp_msgs.h"

namespace hpp {

// The lifecycle's two topics (kind kTopicLifecycle).
inline constexpr const char* kTopicLifecycleUp = "hpp/lifecycle/up";      // members -> master
inline constexpr const char* kTopicLifecycleDown = "hpp/lifecycle/down";  // master -> members

class LifecycleMember {
 public:
  LifecycleMember(Bus& bus, std::uint32_t node_id, std::string node_name, bool hear_peers = false);
  void AnnounceReady();
  // The run end from START, or nullopt (logged) on timeout.
  std::optional<SimTime> WaitForStart(std::chrono::milliseconds timeout);
  // Wall clock (system clock, ns since the epoch) at which the master sent START; set with the
  // run end by WaitForStart. A restarted process in real time takes its tick slots from it.
  std::optional<std::int64_t> start_wall_ns() const { return start_wall_ns_; }
  void AnnounceDone(const std::string& text = "");
  // A restarted node's process, once its endpoints are matched: READY stamped `restart_at`
  // with text "rejoin" (issue #7).
  void AnnounceRejoin(SimTime restart_at);
  // Waits for the rejoin announcement of `node_id` for `restart_at`; false (logged) on timeout.
  bool WaitForRejoin(std::uint32_t node_id, SimTime restart_at, std::chrono::milliseconds timeout);

 private:
  void Send(msg::LifecycleKind kind, const std::string& text, SimTime stamp = kZeroTime);
  void Sort(const msg::Lifecycle& m);
  std::optional<SimTime> run_end_;
  std::optional<std::int64_t> start_wall_ns_;
  std::set<std::pair<std::uint32_t, std::int64_t>> rejoins_;  // (node, restart stamp) seen
  Bus& bus_;
  std::uint32_t id_;
  std::string name_;
  Writer<msg::Lifecycle> writer_;
  std::shared_ptr<Reader<msg::Lifecycle>> reader_;
  std::shared_ptr<Reader<msg::Lifecycle>> peers_;  // hear_peers only
  void Drain();
};

class LifecycleMaster {
 public:
  LifecycleMaster(Bus& bus, std::uint32_t master_id);
  // True when every id reported READY (or DONE); false (logged, names the missing) on timeout.
  bool WaitForReady(const std::vector<std::uint32_t>& ids, std::chrono::milliseconds timeout);
  void Start(SimTime run_end);
  bool WaitForDone(const std::vector<std::uint32_t>& ids, std::chrono::milliseconds timeout);

 private:
  bool WaitFor(const std::vector<std::uint32_t>& ids, bool done, std::chrono::milliseconds timeout);
  Bus& bus_;
  std::uint32_t id_;
  Writer<msg::Lifecycle> writer_;
  std::shared_ptr<Reader<msg::Lifecycle>> reader_;
  std::set<std::uint32_t> ready_, done_;
};

}  // namespace hpp
