#pragma once
// Wall-clock bounds of a node process's life over DDS (start-up, scenario kills and restarts, end
// of run) and of the launcher's supervision of it, in one place. Every wait they bound ends early
// on success: they only decide how long a broken run takes to fail. The simulated-time side of
// kills and restarts is core/scenario/fault_schedule.h.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>

namespace hpp {

struct LifecycleTimeouts {
  using Ms = std::chrono::milliseconds;

  // ---- node processes (host/node_host.cc) ----

  // Discovery before the run: every endpoint matched with its peers. Start-up of N processes on
  // a small machine takes about N x 0.5 CPU-s (participant creation and discovery, measured on 2
  // cores), so the wait grows with the plant: 2 s per node, at least 60 s. The 120-asset plant's
  // 125 processes started in 46 to 115 s on the 2 cores shared with other users' builds (load
  // average 25-110), and the first node started waits longest; 1 s per node (124 s) ran out in 1
  // of 6 such runs.
  Ms discovery_wait_min{60'000};
  Ms discovery_wait_per_node{2'000};
  Ms DiscoveryWait(std::size_t node_count) const {
    return std::max(discovery_wait_min, discovery_wait_per_node * static_cast<std::int64_t>(node_count));
  }
  // The master's wait for every READY: two discovery waits, since the last node to start only
  // then begins its own discovery wait.
  Ms ReadyWait(std::size_t node_count) const { return 2 * DiscoveryWait(node_count); }
  // A member's wait for START: longer than the master's READY wait, so that in a failed start
  // the master gives up first and names the missing node.
  Ms StartWait(std::size_t node_count) const { return 3 * DiscoveryWait(node_count); }

  // Matching wait of a process while some peers are dead (between their kill and rejoin): their
  // endpoints never match, so this wait always runs out: it is the time the live peers'
  // endpoints get to match, kept short since every node of the run waits with it. The rejoin
  // announcement, not the match, then proves the data path.
  Ms dead_peer_match_wait{10'000};
  // After a peer rejoined (every other node alive): its new endpoints must be matched before this
  // node writes past the restart time. The discovery of one new participant, well under the
  // 60 s a whole plant gets at start-up (discovery_wait_min).
  Ms rejoin_match_wait{60'000};
  // A restarted process announces its rejoin until the inputs of its first tick arrive, and every
  // other node waits this long for that announcement at the restart barrier. It spans the new
  // process's start-up, its discovery (up to rejoin_match_wait) and the peers' own matching
  // wait after the announcement (another rejoin_match_wait), with a margin: 3 minutes (a
  // bound from these parts, not a measurement).
  Ms rejoin_wait{180'000};
  // How often a restarted process repeats its rejoin announcement while it waits: the
  // announcement does not rely on durability (peers discovered after a write would miss it).
  Ms rejoin_announce_interval{500};
  // Acknowledgment of every sample written, before a killed node leaves DDS and at the end of the
  // run: KEEP_ALL writers keep unacknowledged samples only while their participant lives, and
  // peers may lag behind. Raised to 120 s together with the fix of recorder stalls on
  // overflowing shared-memory queues (commit c8904d5), as a bound far above a healthy run's.
  Ms ack_wait{120'000};
  // Acknowledgment of the DONE sample before the participant goes away: a lost DONE stalled the
  // master's end of run by 60 s (commit 4c83968); 5 s bounds what a lost DONE can cost.
  Ms done_ack_wait{5'000};
  // The master's wait for DONE from every node alive at the end: longer than ack_wait, since a
  // node may still be acknowledging its samples when the master is done.
  Ms done_wait{180'000};
  // A node killed by the scenario has left DDS and waits for the launcher's SIGKILL; the launcher
  // sends it within leave_wait (60 s) of the kill time. If nobody does for this long the
  // launcher is gone: give up with an error (exit 3).
  Ms killed_wait_for_sigkill{300'000};

  // ---- the launcher (launch/launch_main.cc) ----

  // Scenario kill (lockstep and real time): the node stops at its kill time, acknowledges its samples (up to ack_wait,
  // normally far less) and leaves DDS, writing its --left-marker; the launcher sends SIGKILL
  // once the marker is there, or after this long in any case, so that a node stuck on the way
  // out cannot hold the run.
  Ms leave_wait{60'000};
  // Real time: a restarted process is started this long (wall clock) before its restart time,
  // but never before its old process was reaped, so that it has created its participant, been
  // matched and received inputs by its rejoin tick. In a 40 s real-time run of the small plant
  // the two new processes had matched and read START 0.15 and 0.23 s after they were started;
  // 5 s leaves room for a loaded machine and larger plants (not measured). A process that is
  // late anyway runs its missed ticks at once (overruns) and keeps its slots after that.
  Ms realtime_restart_lead{5'000};
  // A node asked to stop (SIGTERM) notices within a wall second (bus/stop_signal.h), then leaves
  // DDS; after this grace it gets SIGKILL.
  Ms stop_grace{10'000};
  // After the grid has finished its ticks, every node gets this long to end by itself; the ones
  // still there (typically waiting for acknowledgments from a peer that died) are stopped with
  // SIGTERM and listed, so that a run always ends in bounded time.
  Ms end_grace{15'000};
  // The same once a node died unplanned (real time): a dead peer never acknowledges, so the
  // others need not wait long.
  Ms end_grace_after_death{3'000};
  // Lockstep: a node stopped (SIGSTOP) longer than min(this, half the input grace time.grace_s)
  // is treated as dead (SIGKILL, then as a crash), so that the launcher acts before its peers
  // give up waiting for it.
  double freeze_grace_max_s = 10.0;

  // RTPS participant id of a restarted process: one nobody holds, so the new process does not
  // reuse the ports of the one it replaces. Automatic ids count up from 0; the launcher counts
  // down from 119, the highest id whose unicast ports (7400 + 250 d + 10 + 2 id and + 11) stay
  // in domain d's range of 250 ports, by one for every kill or restart it has executed.
  static constexpr int kTopParticipantId = 119;
  static constexpr int RestartParticipantId(std::size_t faults_executed_before) {
    return kTopParticipantId - static_cast<int>(faults_executed_before);
  }
};

inline constexpr LifecycleTimeouts kLifecycleTimeouts{};

}  // namespace hpp
