#pragma once
// One multi-process run of hpp_launch: a process per node (host/node_host.cc) under the process
// supervisor, supervised until every process has ended. What the launcher does while the run
// goes:
//   * process faults of the scenario (core/scenario/fault_schedule.h): a killed node stops by
//     itself at its kill time and leaves DDS, the launcher then sends SIGKILL; a restarted node's
//     new process is started at the outage's launch time (lockstep) or realtime_restart_lead
//     ahead of its restart time (real time), with --rejoin-at, --first-seq and a participant id
//     nobody holds;
//   * faults nobody scripted (launch/unplanned_faults.h): a node that dies of a signal, or stays
//     stopped (SIGSTOP) past the freeze grace in lockstep, ends a lockstep run for a replay; in
//     real time the run goes on, with supervision.restart: on_crash the node is restarted;
//   * watchdogs: Ctrl-C/SIGTERM stop every node; once the grid has finished its ticks every other
//     node gets end_grace to end (host/lifecycle_timeouts.h), then SIGTERM, then SIGKILL.
// The launcher is no DDS participant: the run's time comes from the grid's progress file.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.h"
#include "launch/node_selection.h"
#include "launch/progress.h"
#include "launch/unplanned_faults.h"

namespace hpp {

struct MultiProcessArgs {
  const Scenario* scenario = nullptr;
  std::string scenario_file;   // what every node process loads (the run folder's resolved scenario)
  std::string out_dir;         // the run folder
  std::string bin_dir;         // where the node executables are
  int domain = 0;
  std::string discovery_mode;  // --discovery-server: auto, on, off
  std::string keystore;        // --secure (empty: unsecured)
  int rt_priority = 0;         // SCHED_FIFO priority of the nodes (0: the normal scheduler)
  bool sched_batch = false;    // the nodes run SCHED_BATCH (--sched-batch; lockstep)
  LaunchPlacement placement;   // split runs (--nodes)
};

struct MultiProcessOutcome {
  bool ok = true;
  std::string failure;
  nlohmann::json processes = nlohmann::json::array();
  // Real time with supervision.restart: on_crash restarts: the scenario with every crash as a
  // kill and its restart (the record is checked against it); empty when there were none.
  std::string crash_yaml;
  std::vector<std::pair<std::string, std::string>> stats_files;  // (node, --stats-out path)
  nlohmann::json process_faults = nlohmann::json::array();       // what the launcher did
  std::vector<std::string> shutdown_aborts;                      // nodes that aborted after their run
  std::vector<UnplannedFault> unplanned;                         // launch/unplanned_faults.h
  bool replay = false;            // lockstep: run again with unplanned.back() as a scenario kill
  std::vector<std::string> stopped_after_end;  // finished their ticks but did not exit in time
};

// Starts the run's node processes and supervises them until they have all ended (or the run
// failed, or must be replayed).
MultiProcessOutcome RunMultiProcess(const MultiProcessArgs& args, ProgressBar& progress);

}  // namespace hpp
