#pragma once
// The process faults of a run (scenario `kill` / `restart`, issue #7) as one schedule in
// simulated time, derived from the scenario alone. The node processes (host/node_host.cc), the
// nodes' input expectations (host/topology.h), the launcher (launch/launch_main.cc), the
// in-process runner (launch/inprocess_run.cc) and the summary all read it, so they agree
// without talking and a lockstep run with faults gives the same record over DDS and in process.
//
//   A node killed at t_k produces nothing at its ticks >= t_k. Restarted at t_r > t_k, its new
//   process ignores inputs stamped < t_r and ticks again from t_join, the first tick of its own
//   period >= t_r + rejoin lag, where rejoin lag = the longest node period + one base step: at
//   t_join every producer has published at least once at or after t_r, so the restarted node
//   starts from fresh inputs only (which keeps lockstep runs deterministic). Every other node
//   waits at its first tick >= t_r until the new process has announced its rejoin.
//
// Pure: no bus, no DDS, no clock. The wall-clock bounds of the lifecycle over DDS are in
// host/lifecycle_timeouts.h.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scenario/scenario.h"
#include "core/time/sim_time.h"

namespace hpp {

// Tick period of a node by its lifecycle id: the HPPC's, a plant's (ids 1..3), the asset period
// for assets and the grid.
SimTime NodePeriodOf(const TimingSpec& timing, std::uint32_t node_id);

// Every node that has a lifecycle id (and can be killed): the present plants, the assets in id
// order, the HPPC. Not the grid (the time master) nor the recorder.
std::vector<std::uint32_t> LifecycleNodeIds(const Scenario& scenario);

// One outage of a node: from its kill to the first tick of its restarted process (or the end).
struct ProcessOutage {
  std::uint32_t node_id = 0;
  std::string node_name;
  SimTime killed_at;                  // first sim time without its ticks
  std::optional<SimTime> restart_at;  // its new process starts; unset: dead for the rest of the run
  std::optional<SimTime> join_at;     // first tick of the new process (may lie at or after the run end)
  // The new process's writers start at this sequence number: the index of join_at on the node's
  // tick grid (seq numbers continue where they would have been without the outage).
  std::int64_t first_seq = 0;
  // The launcher starts the new process once the run has reached this time, one asset period
  // before restart_at: it then joins a quiet run (every node at the restart barrier) instead of
  // one in full flow, which slowed the transport down to a crawl now and then (Fast DDS 2.9, SHM).
  std::optional<SimTime> launch_at;

  bool restarted() const { return restart_at.has_value(); }
  // First time the node ticks again (kMaxSimTime: never).
  SimTime back_at() const { return join_at.value_or(kMaxSimTime); }
  bool Covers(SimTime t) const { return t >= killed_at && t < back_at(); }
};

// What is done at a time: a kill stops the node's process, a restart starts a new one.
struct ProcessAction {
  enum class Kind { kKill, kRestart };
  SimTime at;
  Kind kind = Kind::kKill;
  std::uint32_t node_id = 0;
  std::string node_name;
  std::size_t outage = 0;  // index into FaultSchedule::outages(): the outage it opens or ends
};

// A list of process faults that cannot be scheduled. fault_index() is the fault's position in
// time order (the order the scenario reader checks them in), field() the event key it is about
// ("node" or "at_s"), detail() the reason without the position.
class FaultScheduleError : public std::invalid_argument {
 public:
  FaultScheduleError(std::size_t fault_index, std::string field, const std::string& detail);
  std::size_t fault_index() const { return index_; }
  const std::string& field() const { return field_; }
  const std::string& detail() const { return detail_; }

 private:
  std::size_t index_;
  std::string field_;
  std::string detail_;
};

class FaultSchedule {
 public:
  FaultSchedule() = default;  // a run without process faults
  // From a loaded scenario (its process faults were checked by the reader, see below).
  explicit FaultSchedule(const Scenario& scenario);
  // From a list of faults, sorted here by time (stably: equal times keep their order). Throws
  // FaultScheduleError for: a node not in `nodes` (when `nodes` is given), a time outside
  // [0, duration), a kill of a node that is dead, a restart of a node that is alive, a restart
  // not after its kill, and a kill before the rejoin tick of the node's previous restart.
  FaultSchedule(const TimingSpec& timing, std::vector<ProcessFault> faults,
                const std::vector<std::uint32_t>& nodes = {});

  // Longest node period + one base step (see the top of this file).
  static SimTime RejoinLag(const TimingSpec& timing);

  // Every kill and restart in time order.
  const std::vector<ProcessAction>& actions() const { return actions_; }
  // Every outage in kill order.
  const std::vector<ProcessOutage>& outages() const { return outages_; }
  const ProcessOutage& outage_of(const ProcessAction& a) const { return outages_.at(a.outage); }
  bool empty() const { return actions_.empty(); }
  bool has_restarts() const { return !restarts_.empty(); }

  // The restarted outages in restart order: the order in which every node passes the restart
  // barriers.
  std::vector<const ProcessOutage*> Restarts() const;
  // The outage that the restart of `node_id` at `restart_at` ends; nullptr if there is none.
  const ProcessOutage* RestartAt(std::uint32_t node_id, SimTime restart_at) const;
  // The node's outages in time order.
  std::vector<const ProcessOutage*> OutagesOf(std::uint32_t node_id) const;
  // No ticks of the node at t (killed and not yet back).
  bool DeadAt(std::uint32_t node_id, SimTime t) const;
  // Some node other than `self` is dead at t.
  bool OthersDeadAt(std::uint32_t self, SimTime t) const;
  // Killed and never restarted: the node never says DONE.
  bool KilledForGood(std::uint32_t node_id) const;

  // One life of a node's process: it ticks from `from` (0, or the rejoin tick of the restart
  // that started it) up to `until` (excluded): its next kill, or the end of the run. On the way
  // it waits at the restarts of the other nodes that lie in [from, until), in restart order.
  struct Life {
    SimTime from;
    SimTime until;
    bool ends_killed = false;  // `until` is a kill (before the end of the run)
    std::vector<const ProcessOutage*> barriers;
  };
  // `rejoin`: the outage whose restart started this process (nullptr for the first process).
  Life LifeOf(std::uint32_t node_id, const ProcessOutage* rejoin = nullptr) const;

 private:
  SimTime duration_ = kMaxSimTime;
  std::vector<ProcessAction> actions_;
  std::vector<ProcessOutage> outages_;
  std::vector<std::size_t> restarts_;  // outage indices in restart order
};

}  // namespace hpp
