#pragma once
// Faults nobody scripted (issue #12): a node process that dies of a signal (kill -9, a segfault,
// an abort) or freezes (SIGSTOP) while a multi-process run goes.
//
// What the launcher does with them (launch/launch_main.cc):
//   * it finds where the node had got to: the first tick of the node's schedule after the
//     highest stamp in its record shard (every sent sample is in the shard, host/record_shard.h),
//     which is where a scenario `kill` of that node would have stopped it (DeathStamp);
//   * lockstep: every consumer is now blocked at that stamp. The launcher stops the run and runs
//     it again from the start with the fault written into the run folder's resolved scenario as
//     a `kill` event at that stamp (AddKillEvent), and with `supervision: {restart: on_crash}` a
//     `restart` event restart_delay_s later (AddRestartEvent; at most max_restarts per node). Lockstep is deterministic, so the new record
//     is the one the crashed run would have produced had the node been killed there, and
//     re-running the run folder's scenario.resolved.yaml reproduces it byte for byte. A frozen
//     node is killed (SIGKILL) once it has been stopped longer than the freeze grace, then
//     handled the same way;
//   * real time: the others keep running on the last values they have (assets keep their last
//     reference and their FFR/FCR, plants their last measurements), the fault is listed with its
//     detection time, and the record is checked against the scenario with the kill added.
// summary.json lists every such fault under "unplanned_faults"; hpp_launch exits 5 when the run
// completed but had one.
#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "bus/node_schedule.h"
#include "core/scenario/scenario.h"
#include "core/time/sim_time.h"

namespace hpp {

struct UnplannedFault {
  std::string node;
  std::string kind;          // "crash" (died of a signal) or "freeze" (stopped, SIGSTOP)
  std::string how;           // e.g. "killed by signal 9 (SIGKILL)", "stopped (state T) for 12.0 s"
  pid_t pid = 0;
  double detected_wall_s = 0.0;      // since the launcher started the nodes
  double sim_at_detection_s = 0.0;   // the grid's progress then
  std::optional<SimTime> died_at;    // first tick the node did not run (crash, or freeze ended by a kill)
  double frozen_for_s = 0.0;         // freeze: wall time stopped
  std::string effect;                // what the launcher did about it
  bool dead_for_the_rest = false;    // real time: the run went on without it from died_at
  std::optional<SimTime> restarted_at;  // supervision.restart: on_crash: the restart time given to it
};

nlohmann::json ToJson(const UnplannedFault& f);

// First tick of `schedule` after `highest_stamp_ns` (the highest stamp the node sent), or its
// first tick at or after `from` when it sent nothing.
SimTime DeathStamp(const NodeSchedule& schedule, std::optional<std::int64_t> highest_stamp_ns, SimTime from);

// The scenario YAML `yaml` with the event {at_s: at, kind: kill, node: <node in lower case>}
// appended to its events (created if absent). `node` is the process name (wt01, WPP, hppc).
// The caller loads the result to validate it.
std::string AddKillEvent(const std::string& yaml, const std::string& node, SimTime at);
// The same with a `restart` event (supervision.restart: on_crash).
std::string AddRestartEvent(const std::string& yaml, const std::string& node, SimTime at);

// Writes `yaml` under the comment lines `header` to `path` and loads it as a scenario (no
// overrides: the file is complete). Throws what the loader throws; the file stays either way.
Scenario WriteAndLoadScenario(const std::string& path, const std::string& header, const std::string& yaml);

// Scheduler state of a process from /proc/<pid>/stat ('R', 'S', 'D', 'T' stopped, 't' traced,
// 'Z' zombie, ...); 0 if it cannot be read.
char ProcessState(pid_t pid);

}  // namespace hpp
