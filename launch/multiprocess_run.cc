#include "launch/multiprocess_run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <spdlog/spdlog.h>

#include "bus/stop_signal.h"
#include "core/scenario/fault_schedule.h"
#include "host/lifecycle_timeouts.h"
#include "host/record_shard.h"
#include "host/topology.h"
#include "launch/process_supervisor.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double WallSeconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// The last line of a node's log that says why it failed (an assertion, an error), for the
// failure report: the first failure should be named by its cause, not by a consequence.
std::string LastErrorLine(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, found;
  while (std::getline(in, line)) {
    if (line.find("Assertion") != std::string::npos || line.find("[error]") != std::string::npos ||
        line.find("terminate called") != std::string::npos) {
      found = line;
    }
  }
  if (found.size() > 300) found = found.substr(0, 300) + "...";
  return found;
}

// Highest stamp the grid has sent (its --progress-file), in seconds; `last` if unreadable.
double ReadProgress(const std::string& path, double last) {
  std::ifstream in(path);
  long long ns = -1;
  if (in >> ns && ns >= 0) return std::max(last, static_cast<double>(ns) * 1e-9);
  return last;
}

// The oldest record shard among `names` (by last write): in a stalled lockstep run the node that
// stopped sending first, i.e. the one every other waits for. Empty if none is readable.
std::string FirstToStopSending(const std::vector<std::string>& names, const std::map<std::string, std::string>& shard_of) {
  std::string first;
  fs::file_time_type oldest = fs::file_time_type::max();
  for (const auto& n : names) {
    std::error_code ec;
    const auto it = shard_of.find(n);
    if (it == shard_of.end()) continue;
    const auto t = fs::last_write_time(it->second, ec);
    if (!ec && t < oldest) {
      oldest = t;
      first = n;
    }
  }
  return first;
}

// Real time, supervision.restart: on_crash: the restart of a node that died unplanned at
// `died_at` (its `restarts_before`-th), restart_delay_s x restart_backoff^restarts_before later.
// `yaml` (the scenario with the crashes so far) gets the crash as a kill and the restart, and
// is written to logs/<node>.crash<n>.yaml for the new process, whose fault schedule then holds
// its rejoin tick; the other nodes need none in real time. nullopt, with the reason in
// f.effect, when the limit is reached or the restart cannot be scheduled (e.g. its rejoin tick
// lies at or after the run end).
struct CrashRestart {
  std::string name;
  std::string scenario_file;  // the scenario with the crash as a kill and the restart
  SimTime restart_at;
  ProcessOutage outage;
};
std::optional<CrashRestart> PlanCrashRestart(const Scenario& sc, std::string& yaml, const std::string& node,
                                             std::uint32_t node_id, SimTime died_at, int restarts_before,
                                             const std::string& logs, UnplannedFault& f) {
  std::string why_not;
  const std::optional<SimTime> at =
      sc.supervision.CrashRestartAt(died_at, restarts_before, sc.timing.base_step, sc.timing.duration, why_not);
  if (!at) {
    f.effect += "; not restarted: " + why_not;
    return std::nullopt;
  }
  const SimTime restart_at = *at;
  try {
    const std::string amended = AddRestartEvent(AddKillEvent(yaml, node, died_at), node, restart_at);
    const std::string file = logs + "/" + node + ".crash" + std::to_string(restarts_before + 1) + ".yaml";
    const Scenario with_restart =
        WriteAndLoadScenario(file,
                             "# The run's scenario with the unplanned death of '" + node + "' at " +
                                 died_at.ToString() + " as a kill and its restart (supervision.restart: on_crash)\n",
                             amended);
    const FaultSchedule faults(with_restart);
    const ProcessOutage* o = faults.RestartAt(node_id, restart_at);
    if (o == nullptr) throw std::runtime_error("no restart in the amended scenario");
    yaml = amended;
    f.dead_for_the_rest = false;
    f.restarted_at = restart_at;
    f.effect += "; restarts at " + restart_at.ToString() + ", rejoins at " + o->back_at().ToString() +
                " (supervision: on_crash)";
    return CrashRestart{node, file, restart_at, *o};
  } catch (const std::exception& e) {
    f.effect += std::string("; not restarted: ") + e.what();
    return std::nullopt;
  }
}

// The launcher's waits (leave, stop and end graces, freeze grace): host/lifecycle_timeouts.h.
const LifecycleTimeouts& kTimeouts = kLifecycleTimeouts;

// Above this many node processes, discovery goes through a Fast DDS discovery server
// (--discovery-server auto): with simple discovery every participant talks to every other one.
// Measured on 2 cores, 60 s of the 40-process reference plant: 40.6 CPU-s and 23.3 s wall with
// simple discovery, 35.0 CPU-s and 20.5 s with the server; the 13-process small plant keeps
// simple discovery (no extra process, no UDP port).
constexpr std::size_t kDiscoveryServerAbove = 20;

// Gap between node starts in a secured run. Started all at once (or 300 ms apart), the 13
// secured processes of the small plant on this loaded 2-core machine left one pair of
// participants unmatched for good in 6 of 8 runs (Fast DDS 2.9.1: a reader never matched
// within the 60 s discovery wait); 1 s apart, every run matched (see the README).
constexpr std::chrono::milliseconds kSecureStartGap{1000};

// The state of one run while the launcher supervises it; Run() is the supervision loop.
class MultiProcessRun {
 public:
  MultiProcessRun(const MultiProcessArgs& args, ProgressBar& progress)
      : a_(args), sc_(*args.scenario), topo_(sc_), progress_(progress), logs_(args.out_dir + "/logs"),
        shard_dir_(args.out_dir + "/record/shards"), progress_file_(logs_ + "/grid.progress"),
        lockstep_(sc_.timing.mode == TimeModeSpec::kLockstep),
        realtime_lead_sim_s_(lockstep_ ? 0.0
                                       : sc_.timing.speed * 1e-3 *
                                             static_cast<double>(kTimeouts.realtime_restart_lead.count())),
        crash_yaml_(sc_.resolved_yaml) {}

  MultiProcessOutcome Run();

 private:
  ProcessSpec Spec(const std::string& name, const std::string& exe, const std::vector<std::string>& extra) const;
  void BuildSpecs();
  void ScheduleProcessFaults();
  void StartNodes();
  void ExecuteProcessFaults();
  void StartAgain(const std::string& name, const std::string& life_scenario, SimTime restart_at, const ProcessOutage& o);
  void HandleExits();
  bool HandleUnplannedDeath(const ExitEvent& e, bool frozen);
  void WatchFreezes();
  void WatchEnd();

  const MultiProcessArgs& a_;
  const Scenario& sc_;
  const Topology topo_;
  ProgressBar& progress_;
  const std::string logs_, shard_dir_, progress_file_;
  const bool lockstep_;
  const double realtime_lead_sim_s_;  // real time: a restarted process starts this far ahead
  MultiProcessOutcome outcome_;
  ProcessSupervisor sup_;
  std::vector<ProcessSpec> specs_;
  std::vector<std::string> local_progress_;  // split, without the grid: the own nodes' progress files
  bool use_server_ = false;

  struct PendingFault {
    ProcessAction action;
    bool done = false;
  };
  std::vector<PendingFault> faults_;
  std::size_t expected_exits_ = 0;
  std::map<std::uint32_t, std::string> process_name_;
  std::map<std::string, std::uint32_t> node_id_of_;  // killable nodes (not the grid)
  std::map<std::string, ProcessSpec> sup_specs_;
  std::map<std::string, std::string> shard_of_;      // the shard of each node's current life
  std::map<std::string, Clock::time_point> reaped_kill_;  // name -> when its kill was reaped
  std::map<std::string, Clock::time_point> kill_due_;     // name -> when its kill time came
  std::map<std::string, Clock::time_point> frozen_since_;
  std::map<std::string, double> freeze_killed_;      // name -> seconds it was stopped before our SIGKILL
  std::set<std::string> dead_unplanned_;             // real time: died, the run goes on
  std::optional<Clock::time_point> grid_done_;       // the grid wrote its statistics
  std::map<std::string, Clock::time_point> ended_after_end_;  // SIGTERMed by the end watchdog
  std::vector<CrashRestart> crash_restarts_;         // real time, supervision.restart: on_crash
  std::map<std::string, int> crash_restarts_of_;
  std::string crash_yaml_;                           // real time: the scenario with the crashes so far
  bool any_unplanned_death_ = false;                 // real time: a dead peer never acknowledges
  std::size_t finished_ = 0;
  double sim_t_ = 0.0;
  Clock::time_point t0_;
};

ProcessSpec MultiProcessRun::Spec(const std::string& name, const std::string& exe,
                                  const std::vector<std::string>& extra) const {
  const std::string partition =
      a_.placement.partition.empty() ? "hpp-run-" + std::to_string(::getpid()) : a_.placement.partition;
  ProcessSpec s;
  s.name = name;
  s.argv = {a_.bin_dir + "/" + exe, "--scenario", a_.scenario_file, "--domain", std::to_string(a_.domain),
            "--partition", partition};
  if (a_.placement.transport != "both") s.argv.insert(s.argv.end(), {"--transport", a_.placement.transport});
  s.argv.insert(s.argv.end(), extra.begin(), extra.end());
  s.log_path = logs_ + "/" + name + ".log";
  return s;
}

// The node processes of the run (a split run: this host's), with their arguments, and the
// discovery server when one is used.
void MultiProcessRun::BuildSpecs() {
  specs_.push_back(Spec("grid", "grid_node", {"--progress-file", progress_file_}));
  specs_.push_back(Spec("hppc", "hppc_node", {}));
  for (PlantId p : topo_.plants) specs_.push_back(Spec(PlantName(p), "plant_node", {"--plant", PlantName(p)}));
  for (const auto& asset : sc_.Assets()) {
    specs_.push_back(Spec(asset.name, "asset_node", {"--id", std::to_string(asset.id), "--kind", ToString(asset.kind)}));
  }
  // A split run (--nodes) starts only its own nodes; without the grid, the run's time comes from
  // the progress files of its own nodes (launch/node_selection.h).
  const LaunchPlacement& placement = a_.placement;
  if (placement.split) {
    std::erase_if(specs_, [&](const ProcessSpec& s) { return !placement.Runs(s.name); });
    if (!placement.Runs("grid")) {
      for (auto& s : specs_) {
        local_progress_.push_back(logs_ + "/" + s.name + ".progress");
        s.argv.insert(s.argv.end(), {"--progress-file", local_progress_.back()});
      }
    }
  }
  // A secured run uses simple discovery: the discovery server would need an identity of its own.
  // A split run uses a server only when given its address (one on loopback serves one host).
  use_server_ = a_.keystore.empty() && !placement.split &&
                (a_.discovery_mode == "on" || (a_.discovery_mode == "auto" && specs_.size() > kDiscoveryServerAbove));
  if (!placement.discovery_address.empty()) {
    spdlog::info("discovery server at {} (started elsewhere)", placement.discovery_address);
    for (auto& s : specs_) s.env.emplace_back("ROS_DISCOVERY_SERVER", placement.discovery_address);
  }
  if (!a_.keystore.empty()) {
    for (auto& s : specs_) s.argv.insert(s.argv.end(), {"--secure", a_.keystore, "--identity", s.name});
  }
  if (a_.rt_priority > 0) {
    for (auto& s : specs_) s.argv.insert(s.argv.end(), {"--rt-priority", std::to_string(a_.rt_priority)});
  }
  if (a_.sched_batch) {
    for (auto& s : specs_) s.argv.push_back("--sched-batch");
  }
  if (use_server_) {
    // One server on loopback; every node becomes its client (Fast DDS reads ROS_DISCOVERY_SERVER).
    const std::string port = std::to_string(11811 + 10 * a_.domain);
    ProcessSpec ds;
    ds.name = "discovery";
    ds.argv = {"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port};
    if (a_.rt_priority > 0) {
      // The server at the nodes' SCHED_FIFO priority: on the normal scheduler it gets only what
      // 125 node processes busy with discovery at that priority leave it. Once, the 120-asset
      // plant then took 142 s to reach START in real time (15 s with every node on the normal
      // scheduler); a 5 s real-time run of that plant took 11.4-12.1 s wall before, 9.0-9.3 after.
      ds.argv.insert(ds.argv.begin(), {"/usr/bin/chrt", "--fifo", std::to_string(a_.rt_priority)});
    }
    ds.log_path = logs_ + "/discovery.log";
    ds.stop_signal = SIGINT;  // its clean stop: on SIGTERM it leaves its files in /dev/shm
    sup_.Start(ds);
    spdlog::info("discovery server at 127.0.0.1:{} ({} node processes)", port, specs_.size());
    for (auto& s : specs_) s.env.emplace_back("ROS_DISCOVERY_SERVER", "127.0.0.1:" + port);
  }
  for (auto& s : specs_) {
    // Every node host writes its run statistics (launch/node_stats.h) and its record shard.
    outcome_.stats_files.emplace_back(s.name, logs_ + "/" + s.name + ".stats.json");
    s.argv.insert(s.argv.end(), {"--stats-out", outcome_.stats_files.back().second, "--record-shard",
                                 shard_dir_ + "/" + s.name + ".shard", "--link-stats",
                                 shard_dir_ + "/" + s.name + ".links.json"});
  }
}

// Process faults (scenario kill / restart, issue #7; core/scenario/fault_schedule.h): the node
// stops by itself at its kill time (host/node_host.cc); the launcher sends SIGKILL once the run
// has reached that time and the node has left DDS, and starts the new process at the outage's
// launch time, with --rejoin-at and --first-seq.
void MultiProcessRun::ScheduleProcessFaults() {
  process_name_[kHppcNodeId] = "hppc";
  for (PlantId p : topo_.plants) process_name_[PlantEntityId(p)] = PlantName(p);
  for (const auto& asset : sc_.Assets()) process_name_[asset.id] = asset.name;
  for (const auto& action : topo_.faults.actions()) {
    if (a_.placement.Runs(process_name_.at(action.node_id))) faults_.push_back({action, false});  // split: own nodes only
  }
  expected_exits_ = specs_.size();
  for (const auto& pf : faults_) expected_exits_ += pf.action.kind == ProcessAction::Kind::kRestart ? 1 : 0;
  for (const auto& action : topo_.faults.actions()) {
    if (action.kind != ProcessAction::Kind::kKill) continue;
    for (auto& s : specs_) {
      if (s.name == process_name_.at(action.node_id) &&
          std::find(s.argv.begin(), s.argv.end(), "--left-marker") == s.argv.end()) {
        s.argv.insert(s.argv.end(), {"--left-marker", logs_ + "/" + s.name + ".left"});
      }
    }
  }
  for (const auto& s : specs_) sup_specs_[s.name] = s;
  for (const auto& [id, name] : process_name_) node_id_of_[name] = id;
  for (const auto& s : specs_) shard_of_[s.name] = shard_dir_ + "/" + s.name + ".shard";
}

void MultiProcessRun::StartNodes() {
  for (const auto& s : specs_) {
    sup_.Start(s);
    // Secured: one node after the other, so that the authentication handshakes of a new
    // participant do not all run at once (see kSecureStartGap).
    // A stop request (Ctrl-C) ends the gaps: the rest start at once and are stopped with the others.
    for (auto waited = 0ms; !a_.keystore.empty() && waited < kSecureStartGap && !StopRequested(); waited += 50ms) {
      std::this_thread::sleep_for(50ms);
    }
  }
}

// The new process of a restarted node: a shard of its own, the restart time, where its writers'
// seq numbers go on, and an RTPS participant id nobody holds (the new process must not reuse
// the ports of the one it replaces). `life_scenario`: the scenario with the restart (real-time
// crash restarts), empty for the run's own.
void MultiProcessRun::StartAgain(const std::string& name, const std::string& life_scenario, SimTime restart_at,
                                 const ProcessOutage& o) {
  ProcessSpec again = sup_specs_.at(name);
  for (std::size_t i = 0; i + 1 < again.argv.size(); ++i) {
    if (again.argv[i] == "--record-shard") {
      again.argv[i + 1] = shard_dir_ + "/" + name + ".restart" + std::to_string(outcome_.process_faults.size()) + ".shard";
      shard_of_[name] = again.argv[i + 1];
    }
    if (again.argv[i] == "--scenario" && !life_scenario.empty()) again.argv[i + 1] = life_scenario;
  }
  const int participant_id = LifecycleTimeouts::RestartParticipantId(outcome_.process_faults.size());
  again.argv.insert(again.argv.end(), {"--rejoin-at", std::to_string(restart_at.seconds()), "--first-seq",
                                       std::to_string(o.first_seq), "--participant-id", std::to_string(participant_id)});
  const pid_t pid = sup_.Start(again);
  outcome_.process_faults.push_back({{"kind", "restart"}, {"node", name}, {"at_s", restart_at.seconds()},
                                     {"join_at_s", o.back_at().seconds()}, {"pid", pid}});
}

// The scenario's kills and restarts that are due, in time order, and the real-time restarts of
// nodes that died unplanned (supervision.restart: on_crash).
void MultiProcessRun::ExecuteProcessFaults() {
  for (auto& pf : faults_) {
    if (pf.done) continue;
    const std::string& name = process_name_.at(pf.action.node_id);
    if (dead_unplanned_.count(name)) {  // real time: died before its scripted fault came
      pf.done = true;
      continue;
    }
    if (pf.action.kind == ProcessAction::Kind::kKill) {
      if (sim_t_ + 1e-9 < pf.action.at.seconds()) break;  // in time order: later faults wait too
      if (!kill_due_.count(name)) kill_due_[name] = Clock::now();
      const bool left = fs::exists(logs_ + "/" + name + ".left");
      if (!left && Clock::now() < kill_due_[name] + kTimeouts.leave_wait) break;
      fs::remove(logs_ + "/" + name + ".left");
      const pid_t pid = sup_.Pid(name);
      sup_.Kill(name, SIGKILL);
      spdlog::warn("scenario kill: '{}' (pid {}) at sim {:.3f} s (kill time {:.3f} s)", name, pid, sim_t_,
                   pf.action.at.seconds());
      outcome_.process_faults.push_back({{"kind", "kill"}, {"node", name}, {"at_s", pf.action.at.seconds()},
                                         {"executed_at_sim_s", sim_t_}, {"pid", pid}});
      pf.done = true;
      continue;
    }
    const auto reaped = reaped_kill_.find(name);
    // Start the new process once the run waits for it at the restart time (lockstep:
    // ProcessOutage::launch_at), or in real time realtime_restart_lead ahead of it.
    const ProcessOutage& o = topo_.faults.outage_of(pf.action);
    const double launch_at_s = lockstep_ ? o.launch_at->seconds() : pf.action.at.seconds() - realtime_lead_sim_s_;
    if (reaped == reaped_kill_.end() || sim_t_ + 1e-9 < launch_at_s) break;
    StartAgain(name, "", pf.action.at, o);
    spdlog::warn("scenario restart: '{}' restarts at {:.3f} s, rejoins at {:.3f} s", name, pf.action.at.seconds(),
                 o.back_at().seconds());
    reaped_kill_.erase(reaped);
    pf.done = true;
  }
  for (auto it = crash_restarts_.begin(); it != crash_restarts_.end();) {
    if (sim_t_ + 1e-9 < it->restart_at.seconds() - realtime_lead_sim_s_) {
      ++it;
      continue;
    }
    StartAgain(it->name, it->scenario_file, it->restart_at, it->outage);
    spdlog::warn("supervision on_crash: '{}' restarts at {:.3f} s, rejoins at {:.3f} s", it->name,
                 it->restart_at.seconds(), it->outage.back_at().seconds());
    dead_unplanned_.erase(it->name);
    it = crash_restarts_.erase(it);
  }
}

// A node that died of a signal nobody scripted (or was frozen past the grace and killed by us).
// Returns true when the run must stop for a lockstep replay.
bool MultiProcessRun::HandleUnplannedDeath(const ExitEvent& e, bool frozen) {
  UnplannedFault f;
  f.node = e.name;
  f.pid = e.pid;
  f.detected_wall_s = WallSeconds(t0_);
  f.sim_at_detection_s = sim_t_;
  if (frozen) {
    f.kind = "freeze";
    f.frozen_for_s = freeze_killed_.at(e.name);
    f.how = "stopped (SIGSTOP) for " + std::to_string(f.frozen_for_s) + " s, then killed by the launcher";
  } else {
    f.kind = "crash";
    f.how = DescribeExit(e.exit_code, e.signal);
  }
  const std::uint32_t id = node_id_of_.at(e.name);
  f.died_at = DeathStamp(topo_.ScheduleOf(id), ShardHighestStamp(shard_of_.at(e.name)), kZeroTime);
  if (*f.died_at >= sc_.timing.duration) {
    f.effect = "none: the node had sent everything of its run";
  } else if (lockstep_) {
    f.effect = "lockstep: every peer waits at " + f.died_at->ToString() + "; the run starts again with a kill of '" +
               e.name + "' at that time (scenario.resolved.yaml)";
    outcome_.replay = true;
  } else {
    f.effect = "real time: the run goes on without it from " + f.died_at->ToString();
    f.dead_for_the_rest = true;
    dead_unplanned_.insert(e.name);
    any_unplanned_death_ = true;
    if (sc_.supervision.restart == SupervisionSpec::Restart::kOnCrash) {
      if (auto r = PlanCrashRestart(sc_, crash_yaml_, e.name, id, *f.died_at, crash_restarts_of_[e.name], logs_, f)) {
        crash_restarts_.push_back(std::move(*r));
        ++crash_restarts_of_[e.name];
        ++expected_exits_;
      }
    }
  }
  spdlog::warn("unplanned fault: '{}' (pid {}) {} at sim {:.3f} s; {}", f.node, f.pid, f.how, sim_t_, f.effect);
  outcome_.unplanned.push_back(f);
  return outcome_.replay;
}

// Every process that ended since the last look: a scenario kill, an unplanned death, a Fast DDS
// abort after a finished run, or a failure that ends the run (outcome_.ok = false).
void MultiProcessRun::HandleExits() {
  for (const auto& e : sup_.Poll()) {
    if (e.name == "discovery") {  // never ends by itself while the run goes
      if (!e.requested) {
        outcome_.ok = false;
        outcome_.failure = "the discovery server ended with " + DescribeExit(e.exit_code, e.signal);
      }
      continue;
    }
    ++finished_;
    const auto frozen = freeze_killed_.find(e.name);
    if (e.requested && e.signal == SIGKILL && frozen == freeze_killed_.end()) {  // a scenario kill
      reaped_kill_[e.name] = Clock::now();
      continue;
    }
    const bool has_stats = fs::exists(logs_ + "/" + e.name + ".stats.json");
    if (e.requested && ended_after_end_.count(e.name) && has_stats) continue;  // listed in stopped_after_end
    if (node_id_of_.count(e.name) && e.signal != 0 && (frozen != freeze_killed_.end() || !e.requested) &&
        !(e.signal == SIGABRT && has_stats)) {
      if (HandleUnplannedDeath(e, frozen != freeze_killed_.end())) break;
      continue;
    }
    // Fast DDS 2.9 sometimes aborts in participant deletion at the very end
    // (PDP.cpp:1140 check_remote_participant_liveliness, about 1 in 8 runs of 40 processes
    // here): a node that wrote its statistics had finished its ticks and its acknowledgments,
    // so its data is complete; the recorder's check decides about the record.
    if (e.signal == SIGABRT && has_stats) {
      spdlog::warn("node '{}' aborted while leaving DDS after finishing its run (Fast DDS shutdown assertion); "
                   "its data is complete, see {}/{}.log",
                   e.name, logs_, e.name);
      outcome_.shutdown_aborts.push_back(e.name);
      continue;
    }
    if (e.exit_code != 0 || e.signal != 0) {
      outcome_.ok = false;
      const std::string why = LastErrorLine(logs_ + "/" + e.name + ".log");
      outcome_.failure = "node '" + e.name + "' (pid " + std::to_string(e.pid) + ") ended with " +
                         DescribeExit(e.exit_code, e.signal) + (why.empty() ? "" : ": " + why) + "; see " + logs_ +
                         "/" + e.name + ".log";
      if (e.exit_code == 3) {  // gave up waiting: name the node the run waited for
        std::vector<std::string> others;
        for (const auto& n : sup_.Running()) {
          if (n != "discovery") others.push_back(n);
        }
        others.push_back(e.name);
        const std::string first = FirstToStopSending(others, shard_of_);
        if (!first.empty() && first != e.name) outcome_.failure += "; the first node to stop sending was '" + first + "'";
      }
    }
  }
}

// Freeze watchdog: a node stopped by SIGSTOP (or a debugger) is a fault too. In lockstep, one
// stopped longer than the freeze grace (min(freeze_grace_max_s, grace_s / 2), so that the
// launcher acts before its peers give up waiting) is killed and handled as a crash.
void MultiProcessRun::WatchFreezes() {
  const double grace_s = std::min(kTimeouts.freeze_grace_max_s, 0.5 * sc_.timing.grace_s);
  for (const auto& name : sup_.Running()) {
    if (name == "discovery") continue;
    const char state = ProcessState(sup_.Pid(name));
    const bool stopped = state == 'T' || state == 't';
    const auto since = frozen_since_.find(name);
    if (stopped && since == frozen_since_.end()) {
      frozen_since_[name] = Clock::now();
      spdlog::warn("'{}' (pid {}) is stopped (state {}) at sim {:.3f} s", name, sup_.Pid(name), state, sim_t_);
    } else if (stopped && lockstep_ && node_id_of_.count(name) && !freeze_killed_.count(name) &&
               WallSeconds(since->second) > grace_s) {
      freeze_killed_[name] = WallSeconds(since->second);
      spdlog::warn("'{}' stopped for {:.1f} s (freeze grace {:.1f} s): killed, handled as a crash", name,
                   WallSeconds(since->second), grace_s);
      sup_.Kill(name, SIGKILL);
    } else if (!stopped && since != frozen_since_.end()) {
      UnplannedFault f;
      f.node = name;
      f.kind = "freeze";
      f.pid = sup_.Pid(name);
      f.frozen_for_s = WallSeconds(since->second);
      f.how = "stopped (SIGSTOP) for " + std::to_string(f.frozen_for_s) + " s, then resumed";
      f.detected_wall_s = std::chrono::duration<double>(since->second - t0_).count();
      f.sim_at_detection_s = sim_t_;
      f.effect = lockstep_ ? "none on the record: lockstep waited for it"
                           : "real time: its ticks during the freeze ran late, at once after it (see overruns)";
      spdlog::warn("unplanned fault: '{}' {}; {}", name, f.how, f.effect);
      outcome_.unplanned.push_back(f);
      frozen_since_.erase(since);
    }
  }
}

// End watchdog: nobody may keep the run from ending (end_grace).
void MultiProcessRun::WatchEnd() {
  if (!grid_done_ && fs::exists(logs_ + "/grid.stats.json")) grid_done_ = Clock::now();
  if (!grid_done_ && !local_progress_.empty()) {  // split, without the grid: the first own node that ended
    for (const auto& s : specs_) {
      if (fs::exists(logs_ + "/" + s.name + ".stats.json")) grid_done_ = Clock::now();
    }
  }
  // A peer that died never acknowledges: with one, the others need not wait long.
  const auto end_grace = any_unplanned_death_ ? kTimeouts.end_grace_after_death : kTimeouts.end_grace;
  if (!grid_done_ || Clock::now() - *grid_done_ <= end_grace) return;
  for (const auto& name : sup_.Running()) {
    if (name == "discovery") continue;
    const auto asked = ended_after_end_.find(name);
    if (asked == ended_after_end_.end()) {
      spdlog::warn("'{}' still running {:.0f} s after the grid finished its ticks: stopped", name,
                   std::chrono::duration<double>(end_grace).count());
      ended_after_end_[name] = Clock::now();
      outcome_.stopped_after_end.push_back(name);
      sup_.Kill(name, SIGTERM);
    } else if (Clock::now() - asked->second > kTimeouts.stop_grace) {
      spdlog::error("'{}' ignored SIGTERM for {} s: killed", name, kTimeouts.stop_grace.count() / 1000);
      sup_.Kill(name, SIGKILL);
    }
  }
}

MultiProcessOutcome MultiProcessRun::Run() {
  fs::create_directories(logs_);
  fs::create_directories(shard_dir_);
  BuildSpecs();
  ScheduleProcessFaults();
  StartNodes();
  t0_ = Clock::now();
  while (finished_ < expected_exits_) {
    ExecuteProcessFaults();
    if (StopRequested()) {
      outcome_.ok = false;
      outcome_.failure = "stopped by " + DescribeSignal(StopSignal()) + " at sim " + std::to_string(sim_t_) + " s";
      break;
    }
    HandleExits();
    if (!outcome_.ok || outcome_.replay) break;
    WatchFreezes();
    WatchEnd();
    sim_t_ = ReadProgress(progress_file_, sim_t_);
    for (const auto& f : local_progress_) sim_t_ = ReadProgress(f, sim_t_);
    progress_.Update(sim_t_, WallSeconds(t0_));
    std::this_thread::sleep_for(100ms);
  }
  if (use_server_) sup_.Stop("discovery", std::chrono::milliseconds(2000));
  if (!outcome_.ok || outcome_.replay) {
    if (!outcome_.ok) spdlog::error("{}", outcome_.failure);
    // Every node stops at its next tick on SIGTERM (bus/stop_signal.h), flushes its shard,
    // writes its statistics and leaves DDS; the record is merged from what they wrote.
    sup_.StopAll(kTimeouts.stop_grace);
  }
  for (const auto& r : sup_.History()) {
    outcome_.processes.push_back({{"name", r.name}, {"pid", r.pid}, {"exit_code", r.exit_code}, {"signal", r.signal},
                                  {"log", r.log_path}});
  }
  if (!crash_restarts_of_.empty()) outcome_.crash_yaml = crash_yaml_;
  return std::move(outcome_);
}

}  // namespace

MultiProcessOutcome RunMultiProcess(const MultiProcessArgs& args, ProgressBar& progress) {
  return MultiProcessRun(args, progress).Run();
}

}  // namespace hpp
