// hpp_launch: validates a scenario, starts every node of the HPP as its own process on a fresh
// DDS domain (or all of them in one process with --inprocess), supervises them, and writes the
// run folder: the resolved scenario, the record (CSV), summary.json, logs and PNG plots.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "bus/bus.h"
#include "core/scenario/scenario.h"
#include "dds/dds_bus.h"
#include "dds/domain_id.h"
#include "host/lifecycle_timeouts.h"
#include "host/topology.h"
#include "host/record_shard.h"
#include "launch/inprocess_run.h"
#include "launch/live_view.h"
#include "launch/recorder.h"
#include "launch/node_selection.h"
#include "launch/node_stats.h"
#include "launch/record_merge.h"
#include "launch/process_supervisor.h"
#include "launch/progress.h"
#include "launch/run_folder.h"
#include "launch/run_summary.h"
#include "launch/shm_cleanup.h"
#include "launch/study_runner.h"
#include "launch/unplanned_faults.h"
#include "security/keystore.h"
#include "host/rt_priority.h"

namespace fs = std::filesystem;

namespace {

double WallSeconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string DefaultOutDir(const std::string& name) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + name + "-" + stamp;
}

// Executables sit next to hpp_launch (build/bin).
std::string BinDir(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::path(argv0) : self).parent_path().string();
}

int RunPlots(const std::string& out_dir) {
  const std::string script = std::string(HPP_SOURCE_DIR) + "/launch/plot_run.py";
  if (!fs::exists("/usr/bin/python3") || !fs::exists(script)) {
    std::fprintf(stderr, "hpp_launch: plots skipped (/usr/bin/python3 or %s missing)\n", script.c_str());
    return 1;
  }
  const int rc = hpp::RunToEnd({"plots", {"/usr/bin/python3", script, out_dir}, {}, out_dir + "/logs/plots.log"});
  if (rc != 0) std::fprintf(stderr, "hpp_launch: plotting failed, see %s/logs/plots.log\n", out_dir.c_str());
  return rc;
}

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

// Writes `yaml` (with the header lines `header`) as the run folder's resolved scenario and loads
// it; the file is replaced only once the loader accepted it. Throws what the loader throws.
hpp::Scenario ReplaceResolvedScenario(const std::string& path, const std::string& header, const std::string& yaml) {
  const std::string tmp = path + ".new";
  std::ofstream(tmp) << header << yaml << "\n";
  try {
    hpp::Scenario sc = hpp::LoadScenario(tmp, {});
    fs::rename(tmp, path);
    return sc;
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

// Real time, supervision.restart: on_crash: the restart of a node that died unplanned at
// `died_at` (its `restarts_before`-th), restart_delay_s x restart_backoff^restarts_before later.
// `yaml` (the scenario with the crashes so far) gets the crash as a kill and the restart, and
// is written to logs/<node>.crash<n>.yaml for the new process, whose fault schedule then holds
// its rejoin tick; the other nodes need none in real time. nullopt, with the reason in
// f.effect, when the limit is reached or the restart cannot be scheduled (e.g. its rejoin tick
// lies at or after the run end).
struct PlannedCrashRestart {
  std::string scenario_file;
  hpp::SimTime restart_at;
  hpp::ProcessOutage outage;
};
std::optional<PlannedCrashRestart> PlanCrashRestart(const hpp::Scenario& sc, std::string& yaml, const std::string& node,
                                                    std::uint32_t node_id, hpp::SimTime died_at, int restarts_before,
                                                    const std::string& logs, hpp::UnplannedFault& f) {
  const auto& sv = sc.supervision;
  if (restarts_before >= sv.max_restarts) {
    f.effect += "; not restarted: supervision.max_restarts (" + std::to_string(sv.max_restarts) + ") reached";
    return std::nullopt;
  }
  const hpp::SimTime restart_at = sv.RestartAt(died_at, restarts_before, sc.timing.base_step);
  try {
    const std::string amended = hpp::AddRestartEvent(hpp::AddKillEvent(yaml, node, died_at), node, restart_at);
    const std::string file = logs + "/" + node + ".crash" + std::to_string(restarts_before + 1) + ".yaml";
    std::ofstream(file) << "# The run's scenario with the unplanned death of '" << node << "' at " << died_at.ToString()
                        << " as a kill and its restart (supervision.restart: on_crash)\n"
                        << amended << "\n";
    const hpp::Scenario with_restart = hpp::LoadScenario(file, {});
    const hpp::FaultSchedule faults(with_restart);
    const hpp::ProcessOutage* o = faults.RestartAt(node_id, restart_at);
    if (o == nullptr) throw std::runtime_error("no restart in the amended scenario");
    yaml = amended;
    f.dead_for_the_rest = false;
    f.effect += "; restarts at " + restart_at.ToString() + ", rejoins at " + o->back_at().ToString() +
                " (supervision: on_crash)";
    return PlannedCrashRestart{file, restart_at, *o};
  } catch (const std::exception& e) {
    f.effect += std::string("; not restarted: ") + e.what();
    return std::nullopt;
  }
}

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
  std::vector<hpp::UnplannedFault> unplanned;                    // launch/unplanned_faults.h
  bool replay = false;            // lockstep: run again with unplanned.back() as a scenario kill
  std::vector<std::string> stopped_after_end;  // finished their ticks but did not exit in time
};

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

// The launcher's waits (leave, stop and end graces, freeze grace): host/lifecycle_timeouts.h.
const hpp::LifecycleTimeouts& kTimeouts = hpp::kLifecycleTimeouts;

// Lockstep: a node stopped (SIGSTOP) longer than this is treated as dead (SIGKILL, then as a
// crash). Half the input grace, so that the launcher acts before its peers give up waiting.
double FreezeGraceS(const hpp::Scenario& sc) { return std::min(kTimeouts.freeze_grace_max_s, 0.5 * sc.timing.grace_s); }

// Unplanned faults turned into lockstep replays, at most this many per run.
constexpr int kMaxReplays = 4;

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

MultiProcessOutcome RunMultiProcess(const hpp::Scenario& sc, const std::string& scenario_file,
                                    const std::string& out_dir, const std::string& bin_dir, int domain,
                                    const std::string& discovery_mode, const std::string& keystore,
                                    int rt_priority, const hpp::LaunchPlacement& placement,
                                    hpp::ProgressBar& progress) {
  using namespace std::chrono_literals;
  MultiProcessOutcome outcome;
  const std::string partition =
      placement.partition.empty() ? "hpp-run-" + std::to_string(::getpid()) : placement.partition;
  const std::string logs = out_dir + "/logs";
  fs::create_directories(logs);
  auto spec = [&](const std::string& name, const std::string& exe, std::vector<std::string> extra) {
    hpp::ProcessSpec s;
    s.name = name;
    s.argv = {bin_dir + "/" + exe, "--scenario", scenario_file, "--domain", std::to_string(domain), "--partition",
              partition};
    if (placement.transport != "both") s.argv.insert(s.argv.end(), {"--transport", placement.transport});
    s.argv.insert(s.argv.end(), extra.begin(), extra.end());
    s.log_path = logs + "/" + name + ".log";
    return s;
  };
  hpp::ProcessSupervisor sup;
  const hpp::Topology topo(sc);
  std::vector<hpp::ProcessSpec> specs;
  const std::string shard_dir = out_dir + "/record/shards";
  fs::create_directories(shard_dir);
  const std::string progress_file = logs + "/grid.progress";
  specs.push_back(spec("grid", "grid_node", {"--progress-file", progress_file}));
  specs.push_back(spec("hppc", "hppc_node", {}));
  for (hpp::PlantId p : topo.plants) specs.push_back(spec(hpp::PlantName(p), "plant_node", {"--plant", hpp::PlantName(p)}));
  for (const auto& a : sc.Assets()) {
    specs.push_back(spec(a.name, "asset_node", {"--id", std::to_string(a.id), "--kind", hpp::ToString(a.kind)}));
  }
  // A split run (--nodes) starts only its own nodes; without the grid, the run's time comes from
  // the progress files of its own nodes (launch/node_selection.h).
  std::vector<std::string> local_progress;
  if (placement.split) {
    std::erase_if(specs, [&](const hpp::ProcessSpec& s) { return !placement.Runs(s.name); });
    if (!placement.Runs("grid")) {
      for (auto& s : specs) {
        local_progress.push_back(logs + "/" + s.name + ".progress");
        s.argv.insert(s.argv.end(), {"--progress-file", local_progress.back()});
      }
    }
  }
  // A secured run uses simple discovery: the discovery server would need an identity of its own.
  // A split run uses a server only when given its address (one on loopback serves one host).
  const bool use_server = keystore.empty() && !placement.split &&
                          (discovery_mode == "on" || (discovery_mode == "auto" && specs.size() > kDiscoveryServerAbove));
  if (!placement.discovery_address.empty()) {
    spdlog::info("discovery server at {} (started elsewhere)", placement.discovery_address);
    for (auto& s : specs) s.env.emplace_back("ROS_DISCOVERY_SERVER", placement.discovery_address);
  }
  if (!keystore.empty()) {
    for (auto& s : specs) s.argv.insert(s.argv.end(), {"--secure", keystore, "--identity", s.name});
  }
  if (rt_priority > 0) {
    for (auto& s : specs) s.argv.insert(s.argv.end(), {"--rt-priority", std::to_string(rt_priority)});
  }
  if (use_server) {
    // One server on loopback; every node becomes its client (Fast DDS reads ROS_DISCOVERY_SERVER).
    const std::string address = "127.0.0.1:" + std::to_string(11811 + 10 * domain);
    hpp::ProcessSpec ds;
    ds.name = "discovery";
    ds.argv = {"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(11811 + 10 * domain)};
    ds.log_path = logs + "/discovery.log";
    sup.Start(ds);
    spdlog::info("discovery server at {} ({} node processes)", address, specs.size());
    for (auto& s : specs) s.env.emplace_back("ROS_DISCOVERY_SERVER", address);
  }
  for (auto& s : specs) {
    // Every node host writes its run statistics (launch/node_stats.h) and its record shard.
    outcome.stats_files.emplace_back(s.name, logs + "/" + s.name + ".stats.json");
    s.argv.insert(s.argv.end(), {"--stats-out", outcome.stats_files.back().second, "--record-shard",
                                 shard_dir + "/" + s.name + ".shard", "--link-stats",
                                 shard_dir + "/" + s.name + ".links.json"});
  }
  // The launcher is no DDS participant: progress comes from the grid's progress file.

  // Process faults (scenario kill / restart, issue #7; core/scenario/fault_schedule.h): the node
  // stops by itself at its kill time (host/node_host.cc); the launcher sends SIGKILL once the run
  // has reached that time and the node has left DDS, and starts the new process at the outage's
  // launch time, with --rejoin-at and --first-seq.
  std::map<std::uint32_t, std::string> process_name{{hpp::kHppcNodeId, "hppc"}};
  for (hpp::PlantId p : topo.plants) process_name[hpp::PlantEntityId(p)] = hpp::PlantName(p);
  for (const auto& a : sc.Assets()) process_name[a.id] = a.name;
  struct PendingFault {
    hpp::ProcessAction action;
    bool done = false;
  };
  std::vector<PendingFault> faults;
  for (const auto& a : topo.faults.actions()) {
    if (placement.Runs(process_name.at(a.node_id))) faults.push_back({a, false});  // split: our own nodes only
  }
  std::map<std::string, std::chrono::steady_clock::time_point> reaped_kill;  // name -> when its kill was reaped
  std::map<std::string, std::chrono::steady_clock::time_point> kill_due;     // name -> when its kill time came
  const bool lockstep = sc.timing.mode == hpp::TimeModeSpec::kLockstep;
  std::size_t expected_exits = specs.size();
  for (const auto& pf : faults) expected_exits += pf.action.kind == hpp::ProcessAction::Kind::kRestart ? 1 : 0;

  for (const auto& a : topo.faults.actions()) {
    if (a.kind != hpp::ProcessAction::Kind::kKill) continue;
    for (auto& s : specs) {
      if (s.name == process_name.at(a.node_id) &&
          std::find(s.argv.begin(), s.argv.end(), "--left-marker") == s.argv.end()) {
        s.argv.insert(s.argv.end(), {"--left-marker", logs + "/" + s.name + ".left"});
      }
    }
  }
  std::map<std::string, hpp::ProcessSpec> sup_specs;
  for (const auto& s : specs) sup_specs[s.name] = s;
  std::map<std::string, std::uint32_t> node_id_of;  // killable nodes (not the grid)
  for (const auto& [id, name] : process_name) node_id_of[name] = id;
  std::map<std::string, std::string> shard_of;      // the shard of each node's current life
  for (const auto& s : specs) shard_of[s.name] = shard_dir + "/" + s.name + ".shard";
  std::map<std::string, std::chrono::steady_clock::time_point> frozen_since;
  std::map<std::string, double> freeze_killed;      // name -> seconds it was stopped before our SIGKILL
  std::set<std::string> dead_unplanned;             // real time: died, the run goes on
  std::optional<std::chrono::steady_clock::time_point> grid_done;  // the grid wrote its statistics
  std::map<std::string, std::chrono::steady_clock::time_point> ended_after_end;  // SIGTERMed by the end watchdog
  for (const auto& s : specs) {
    sup.Start(s);
    // Secured: one node after the other, so that the authentication handshakes of a new
    // participant do not all run at once (see kSecureStartGap).
    // A stop request (Ctrl-C) ends the gaps: the rest start at once and are stopped with the others.
    for (auto waited = 0ms; !keystore.empty() && waited < kSecureStartGap && !hpp::StopRequested(); waited += 50ms) {
      std::this_thread::sleep_for(50ms);
    }
  }
  // The new process of a restarted node: a shard of its own, the restart time, where its writers'
  // seq numbers go on, and an RTPS participant id nobody holds (the new process must not reuse
  // the ports of the one it replaces). `life_scenario`: the scenario with the restart (real-time
  // crash restarts), empty for the run's own.
  const auto start_again = [&](const std::string& name, const std::string& life_scenario, hpp::SimTime restart_at,
                               const hpp::ProcessOutage& o) {
    hpp::ProcessSpec again = sup_specs.at(name);
    for (std::size_t i = 0; i + 1 < again.argv.size(); ++i) {
      if (again.argv[i] == "--record-shard") {
        again.argv[i + 1] = shard_dir + "/" + name + ".restart" + std::to_string(outcome.process_faults.size()) + ".shard";
        shard_of[name] = again.argv[i + 1];
      }
      if (again.argv[i] == "--scenario" && !life_scenario.empty()) again.argv[i + 1] = life_scenario;
    }
    const int participant_id = hpp::LifecycleTimeouts::RestartParticipantId(outcome.process_faults.size());
    again.argv.insert(again.argv.end(), {"--rejoin-at", std::to_string(restart_at.seconds()), "--first-seq",
                                         std::to_string(o.first_seq), "--participant-id", std::to_string(participant_id)});
    const pid_t pid = sup.Start(again);
    outcome.process_faults.push_back({{"kind", "restart"}, {"node", name}, {"at_s", restart_at.seconds()},
                                      {"join_at_s", o.back_at().seconds()}, {"pid", pid}});
  };
  // Real time: a restarted process starts realtime_restart_lead (wall) ahead of its restart time.
  const double realtime_lead_sim_s =
      lockstep ? 0.0 : sc.timing.speed * 1e-3 * static_cast<double>(kTimeouts.realtime_restart_lead.count());
  struct CrashRestart {
    std::string name;
    std::string scenario_file;  // the scenario with the crash as a kill and the restart
    hpp::SimTime restart_at;
    hpp::ProcessOutage outage;
  };
  std::vector<CrashRestart> crash_restarts;  // real time, supervision.restart: on_crash
  std::map<std::string, int> crash_restarts_of;
  std::string crash_yaml = sc.resolved_yaml;  // real time: the scenario with the crashes so far
  bool any_unplanned_death = false;           // real time: a dead peer never acknowledges
  std::size_t finished = 0;
  double sim_t = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  while (finished < expected_exits) {
    for (auto& pf : faults) {
      if (pf.done) continue;
      const std::string& name = process_name.at(pf.action.node_id);
      if (dead_unplanned.count(name)) {  // real time: died before its scripted fault came
        pf.done = true;
        continue;
      }
      if (pf.action.kind == hpp::ProcessAction::Kind::kKill) {
        if (sim_t + 1e-9 < pf.action.at.seconds()) break;  // in time order: later faults wait too
        if (!kill_due.count(name)) kill_due[name] = std::chrono::steady_clock::now();
        const bool left = fs::exists(logs + "/" + name + ".left");
        if (!left && std::chrono::steady_clock::now() < kill_due[name] + kTimeouts.leave_wait) break;
        fs::remove(logs + "/" + name + ".left");
        const pid_t pid = sup.Pid(name);
        sup.Kill(name, SIGKILL);
        spdlog::warn("scenario kill: '{}' (pid {}) at sim {:.3f} s (kill time {:.3f} s)", name, pid, sim_t,
                     pf.action.at.seconds());
        outcome.process_faults.push_back({{"kind", "kill"}, {"node", name}, {"at_s", pf.action.at.seconds()},
                                          {"executed_at_sim_s", sim_t}, {"pid", pid}});
        pf.done = true;
        continue;
      }
      const auto reaped = reaped_kill.find(name);
      // Start the new process once the run waits for it at the restart time (lockstep:
      // ProcessOutage::launch_at), or in real time realtime_restart_lead ahead of it.
      const hpp::ProcessOutage& o = topo.faults.outage_of(pf.action);
      const double launch_at_s = lockstep ? o.launch_at->seconds() : pf.action.at.seconds() - realtime_lead_sim_s;
      if (reaped == reaped_kill.end() || sim_t + 1e-9 < launch_at_s) break;
      start_again(name, "", pf.action.at, o);
      spdlog::warn("scenario restart: '{}' restarts at {:.3f} s, rejoins at {:.3f} s", name, pf.action.at.seconds(),
                   o.back_at().seconds());
      reaped_kill.erase(reaped);
      pf.done = true;
    }
    // Real time, supervision.restart: on_crash: the new process of a node that died unplanned.
    for (auto it = crash_restarts.begin(); it != crash_restarts.end();) {
      if (sim_t + 1e-9 < it->restart_at.seconds() - realtime_lead_sim_s) {
        ++it;
        continue;
      }
      start_again(it->name, it->scenario_file, it->restart_at, it->outage);
      spdlog::warn("supervision on_crash: '{}' restarts at {:.3f} s, rejoins at {:.3f} s", it->name,
                   it->restart_at.seconds(), it->outage.back_at().seconds());
      dead_unplanned.erase(it->name);
      it = crash_restarts.erase(it);
    }
    if (hpp::StopRequested()) {
      outcome.ok = false;
      outcome.failure = "stopped by " + hpp::DescribeSignal(hpp::StopSignal()) + " at sim " + std::to_string(sim_t) + " s";
      break;
    }
    for (const auto& e : sup.Poll()) {
      if (e.name == "discovery") {  // never ends by itself while the run goes
        if (!e.requested) {
          outcome.ok = false;
          outcome.failure = "the discovery server ended with " + hpp::DescribeExit(e.exit_code, e.signal);
        }
        continue;
      }
      ++finished;
      const auto frozen = freeze_killed.find(e.name);
      if (e.requested && e.signal == SIGKILL && frozen == freeze_killed.end()) {  // a scenario kill
        reaped_kill[e.name] = std::chrono::steady_clock::now();
        continue;
      }
      const bool has_stats = fs::exists(logs + "/" + e.name + ".stats.json");
      if (e.requested && ended_after_end.count(e.name) && has_stats) continue;  // listed in stopped_after_end
      if (node_id_of.count(e.name) && e.signal != 0 && (frozen != freeze_killed.end() || !e.requested) &&
          !(e.signal == SIGABRT && has_stats)) {
        // Died of a signal nobody scripted (or frozen past the grace and killed by us).
        hpp::UnplannedFault f;
        f.node = e.name;
        f.pid = e.pid;
        f.detected_wall_s = WallSeconds(t0);
        f.sim_at_detection_s = sim_t;
        if (frozen != freeze_killed.end()) {
          f.kind = "freeze";
          f.frozen_for_s = frozen->second;
          f.how = "stopped (SIGSTOP) for " + std::to_string(frozen->second) + " s, then killed by the launcher";
        } else {
          f.kind = "crash";
          f.how = hpp::DescribeExit(e.exit_code, e.signal);
        }
        const std::uint32_t id = node_id_of.at(e.name);
        f.died_at = hpp::DeathStamp(topo.ScheduleOf(id), hpp::ShardHighestStamp(shard_of.at(e.name)), hpp::kZeroTime);
        if (*f.died_at >= sc.timing.duration) {
          f.effect = "none: the node had sent everything of its run";
        } else if (lockstep) {
          f.effect = "lockstep: every peer waits at " + f.died_at->ToString() + "; the run starts again with a kill of '" +
                     e.name + "' at that time (scenario.resolved.yaml)";
          outcome.replay = true;
        } else {
          f.effect = "real time: the run goes on without it from " + f.died_at->ToString();
          f.dead_for_the_rest = true;
          dead_unplanned.insert(e.name);
          any_unplanned_death = true;
          if (sc.supervision.restart == hpp::SupervisionSpec::Restart::kOnCrash) {
            if (auto r = PlanCrashRestart(sc, crash_yaml, e.name, id, *f.died_at, crash_restarts_of[e.name], logs, f)) {
              crash_restarts.push_back({e.name, r->scenario_file, r->restart_at, r->outage});
              ++crash_restarts_of[e.name];
              ++expected_exits;
            }
          }
        }
        spdlog::warn("unplanned fault: '{}' (pid {}) {} at sim {:.3f} s; {}", f.node, f.pid, f.how, sim_t, f.effect);
        outcome.unplanned.push_back(f);
        if (outcome.replay) break;
        continue;
      }
      // Fast DDS 2.9 sometimes aborts in participant deletion at the very end
      // (PDP.cpp:1140 check_remote_participant_liveliness, about 1 in 8 runs of 40 processes
      // here): a node that wrote its statistics had finished its ticks and its acknowledgments,
      // so its data is complete; the recorder's check decides about the record.
      if (e.signal == SIGABRT && fs::exists(logs + "/" + e.name + ".stats.json")) {
        spdlog::warn("node '{}' aborted while leaving DDS after finishing its run (Fast DDS shutdown assertion); "
                     "its data is complete, see {}/{}.log",
                     e.name, logs, e.name);
        outcome.shutdown_aborts.push_back(e.name);
        continue;
      }
      if (e.exit_code != 0 || e.signal != 0) {
        outcome.ok = false;
        const std::string why = LastErrorLine(logs + "/" + e.name + ".log");
        outcome.failure = "node '" + e.name + "' (pid " + std::to_string(e.pid) + ") ended with " +
                          hpp::DescribeExit(e.exit_code, e.signal) + (why.empty() ? "" : ": " + why) + "; see " +
                          logs + "/" + e.name + ".log";
        if (e.exit_code == 3) {  // gave up waiting: name the node the run waited for
          std::vector<std::string> others;
          for (const auto& n : sup.Running()) {
            if (n != "discovery") others.push_back(n);
          }
          others.push_back(e.name);
          const std::string first = FirstToStopSending(others, shard_of);
          if (!first.empty() && first != e.name) {
            outcome.failure += "; the first node to stop sending was '" + first + "'";
          }
        }
      }
    }
    if (!outcome.ok || outcome.replay) break;
    // Freeze watchdog: a node stopped by SIGSTOP (or a debugger) is a fault too.
    for (const auto& name : sup.Running()) {
      if (name == "discovery") continue;
      const char state = hpp::ProcessState(sup.Pid(name));
      const bool stopped = state == 'T' || state == 't';
      const auto since = frozen_since.find(name);
      if (stopped && since == frozen_since.end()) {
        frozen_since[name] = std::chrono::steady_clock::now();
        spdlog::warn("'{}' (pid {}) is stopped (state {}) at sim {:.3f} s", name, sup.Pid(name), state, sim_t);
      } else if (stopped && lockstep && node_id_of.count(name) && !freeze_killed.count(name) &&
                 WallSeconds(since->second) > FreezeGraceS(sc)) {
        freeze_killed[name] = WallSeconds(since->second);
        spdlog::warn("'{}' stopped for {:.1f} s (freeze grace {:.1f} s): killed, handled as a crash", name,
                     WallSeconds(since->second), FreezeGraceS(sc));
        sup.Kill(name, SIGKILL);
      } else if (!stopped && since != frozen_since.end()) {
        hpp::UnplannedFault f;
        f.node = name;
        f.kind = "freeze";
        f.pid = sup.Pid(name);
        f.frozen_for_s = WallSeconds(since->second);
        f.how = "stopped (SIGSTOP) for " + std::to_string(f.frozen_for_s) + " s, then resumed";
        f.detected_wall_s = std::chrono::duration<double>(since->second - t0).count();
        f.sim_at_detection_s = sim_t;
        f.effect = lockstep ? "none on the record: lockstep waited for it"
                            : "real time: its ticks during the freeze ran late, at once after it (see overruns)";
        spdlog::warn("unplanned fault: '{}' {}; {}", name, f.how, f.effect);
        outcome.unplanned.push_back(f);
        frozen_since.erase(since);
      }
    }
    // End watchdog: nobody may keep the run from ending (end_grace).
    if (!grid_done && fs::exists(logs + "/grid.stats.json")) grid_done = std::chrono::steady_clock::now();
    if (!grid_done && !local_progress.empty()) {  // split, without the grid: the first own node that ended
      for (const auto& s : specs) {
        if (fs::exists(logs + "/" + s.name + ".stats.json")) grid_done = std::chrono::steady_clock::now();
      }
    }
    // A peer that died never acknowledges: with one, the others need not wait long.
    const auto end_grace = any_unplanned_death ? kTimeouts.end_grace_after_death : kTimeouts.end_grace;
    if (grid_done && std::chrono::steady_clock::now() - *grid_done > end_grace) {
      for (const auto& name : sup.Running()) {
        if (name == "discovery") continue;
        const auto asked = ended_after_end.find(name);
        if (asked == ended_after_end.end()) {
          spdlog::warn("'{}' still running {:.0f} s after the grid finished its ticks: stopped", name,
                       std::chrono::duration<double>(end_grace).count());
          ended_after_end[name] = std::chrono::steady_clock::now();
          outcome.stopped_after_end.push_back(name);
          sup.Kill(name, SIGTERM);
        } else if (std::chrono::steady_clock::now() - asked->second > kTimeouts.stop_grace) {
          spdlog::error("'{}' ignored SIGTERM for {} s: killed", name, kTimeouts.stop_grace.count() / 1000);
          sup.Kill(name, SIGKILL);
        }
      }
    }
    sim_t = ReadProgress(progress_file, sim_t);
    for (const auto& f : local_progress) sim_t = ReadProgress(f, sim_t);
    progress.Update(sim_t, WallSeconds(t0));
    std::this_thread::sleep_for(100ms);
  }
  if (use_server) sup.Stop("discovery", std::chrono::milliseconds(2000));
  if (!outcome.ok || outcome.replay) {
    if (!outcome.ok) spdlog::error("{}", outcome.failure);
    // Every node stops at its next tick on SIGTERM (bus/stop_signal.h), flushes its shard,
    // writes its statistics and leaves DDS; the record is merged from what they wrote.
    sup.StopAll(kTimeouts.stop_grace);
  }
  for (const auto& r : sup.History()) {
    outcome.processes.push_back({{"name", r.name}, {"pid", r.pid}, {"exit_code", r.exit_code}, {"signal", r.signal},
                                 {"log", r.log_path}});
  }
  if (!crash_restarts_of.empty()) outcome.crash_yaml = crash_yaml;
  return outcome;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Launch a hybrid power plant emulation: every node as its own process over DDS (default) "
               "or all in one process (--inprocess); writes a run folder with record, summary and plots.",
               "hpp_launch"};
  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  bool inprocess = false, realtime = false, no_plots = false;
  std::optional<double> speed;
  std::optional<int> domain;
  app.add_option("scenario", scenario_path, "scenario YAML (launch/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "run folder (default runs/<name>-<time>)");
  app.add_flag("--inprocess", inprocess, "run every node in this process over the in-process bus (R-P2)");
  app.add_flag("--realtime", realtime, "pace on the wall clock (time.mode=realtime)");
  app.add_option("--speed", speed, "real-time speed factor (sim s per wall s), > 0 and <= 1000")
      ->check(CLI::Validator(
          [](const std::string& v) {
            double x = 0.0;
            if (!CLI::detail::lexical_cast(v, x) || !(x > 0.0 && x <= 1000.0)) {
              return "must be a number > 0 and <= 1000 (sim seconds per wall second), got '" + v + "'";
            }
            return std::string();
          },
          "SPEED"));
  app.add_option("--set", overrides, "override a scenario value, key.path=value (repeatable)");
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: a fresh one from the process id)");
  app.add_flag("--no-plots", no_plots, "do not draw the PNG plots");
  bool overwrite = false;
  app.add_flag("--overwrite", overwrite,
               "replace the earlier run or study in --out (without it such a folder is refused)");
  std::string discovery_mode = "auto";
  app.add_option("--discovery-server", discovery_mode,
                 "DDS discovery through a Fast DDS discovery server: on (started by the launcher on loopback), off, "
                 "auto (on above 20 node processes, off in a split run), or IPV4:PORT of a server started elsewhere "
                 "(fast-discovery-server -i 0 -l IPV4 -p PORT)")
      ->type_name("on|off|auto|IPV4:PORT");
  std::string run_id, node_selection, transport = "both";
  app.add_option("--run-id", run_id,
                 "join the run named ID: its DDS domain (FNV-1a of ID mod 233, unless --domain) and partition "
                 "(hpp-run-ID) come from the ID, so launchers on several hosts with the same scenario and ID form "
                 "one run");
  CLI::Option* nodes_opt = app.add_option("--nodes", node_selection,
                 "with --run-id: start only these nodes, comma separated names or globs (grid, hppc, WPP, SPP, ESS, "
                 "wt01, ...; e.g. 'grid,hppc' here, 'wpp,wt*' on another host)")
      ->type_name("SELECTION");
  app.add_option("--transport", transport,
                 "DDS transports of the nodes: shm (shared memory only, one host), udp (UDPv4 only), both "
                 "(shared memory between processes of a host, UDP to other hosts; the default)")
      ->check(CLI::IsMember({"shm", "udp", "both"}));
  std::string keystore;
  app.add_option("--secure", keystore,
                 "DDS Security: run every node with its identity from this keystore (made by hpp_security init "
                 "for the scenario); simple discovery, no discovery server")
      ->check(CLI::ExistingDirectory);
  std::string rt_priority_arg = "auto";
  app.add_option("--rt-priority", rt_priority_arg,
                 "run every node process SCHED_FIFO at this priority (1..98; needs root or CAP_SYS_NICE), so that "
                 "ticks and DDS threads preempt other work on a busy machine; 0: normal scheduling; auto (default): "
                 "20 in real time when allowed (else normal, with a warning), normal in lockstep")
      ->check(CLI::IsMember({"auto"}) | CLI::Range(0, hpp::kMaxRtPriority));
  std::vector<std::string> sweeps;
  int jobs = 1;
  bool resume = false;
  app.add_option("--sweep", sweeps,
                 "sweep a scenario value, key.path=v1,v2,... (repeatable: the product of all); the run folder "
                 "gets one case folder per combination, table.csv, table.md and report.md. A study file "
                 "(launch/studies/*.yaml) is a sweep written down")
      ->type_name("KEY=V1,V2,...");
  app.add_option("--jobs", jobs, "studies and sweeps: cases run at the same time")->check(CLI::Range(1, 16));
  app.add_flag("--resume", resume, "studies and sweeps: keep the cases of --out whose summary says complete");
  std::string study_base;
  app.add_option("--base", study_base, "studies: run on this scenario instead of the study's own (e.g. the small plant)")
      ->check(CLI::ExistingFile);
  std::string view_port;
  CLI::Option* view_opt =
      app.add_option("--view", view_port,
                     "serve a live view of the run on http://127.0.0.1:PORT/ (default " +
                         std::to_string(hpp::LiveView::kDefaultPort) + " or the next free port; 0: any free port)")
          ->expected(0, 1)
          ->type_name("[PORT]");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end with 0; every bad command line with 2 (README), whatever CLI11's
    // own code for the kind of error.
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_pattern("[%H:%M:%S.%e] [hpp_launch] [%l] %v");
  int view_port_num = hpp::LiveView::kDefaultPort;
  if (!view_port.empty()) {
    std::size_t used = 0;
    try {
      view_port_num = std::stoi(view_port, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != view_port.size() || view_port_num < 0 || view_port_num > 65535) {
      std::fprintf(stderr, "hpp_launch: --view: a port 0..65535 expected, got '%s'\n", view_port.c_str());
      return 2;
    }
  }

  // Studies and sweeps: every case is a child hpp_launch with the remaining options.
  try {
    const bool is_study = hpp::IsStudyFile(scenario_path);
    if (is_study || !sweeps.empty()) {
      if (!run_id.empty() || nodes_opt->count() > 0) {
        throw std::runtime_error("--run-id and --nodes name one run: not with a study or a sweep");
      }
      if (view_opt->count() > 0) {
        throw std::runtime_error("--view watches one run: open a case with hpp_view RUN/cases/<case> once it is done");
      }
      hpp::StudySpec study = is_study ? hpp::LoadStudy(scenario_path) : hpp::SweepStudy(scenario_path, sweeps);
      if (is_study) hpp::AddSweeps(study, sweeps);
      if (!study_base.empty()) study.scenario_path = study_base;
      study.sets.insert(study.sets.end(), overrides.begin(), overrides.end());
      hpp::StudyRunOptions o;
      o.out_dir = out_dir.empty() ? DefaultOutDir(study.name) : out_dir;
      o.launch_exe = BinDir(argv[0]) + "/hpp_launch";
      if (inprocess) o.case_args.push_back("--inprocess");
      if (realtime) o.case_args.push_back("--realtime");
      if (rt_priority_arg != "auto") o.case_args.insert(o.case_args.end(), {"--rt-priority", rt_priority_arg});
      if (speed) o.case_args.insert(o.case_args.end(), {"--speed", std::to_string(*speed)});
      if (!keystore.empty()) o.case_args.insert(o.case_args.end(), {"--secure", fs::absolute(keystore).string()});
      o.jobs = jobs;
      o.resume = resume;
      o.no_plots = no_plots;
      const hpp::RunFolder folder(o.out_dir, resume      ? hpp::RunFolder::Earlier::kKeep
                                             : overwrite ? hpp::RunFolder::Earlier::kRemove
                                                         : hpp::RunFolder::Earlier::kRefuse);
      hpp::InstallStopSignalHandlers();
      return hpp::RunStudy(study, o);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }

  if (realtime) overrides.push_back("time.mode=realtime");
  if (speed) overrides.push_back("time.speed=" + std::to_string(*speed));
  std::optional<hpp::Scenario> sc;
  int rt_priority = 0;           // resolved --rt-priority
  std::string rt_priority_note;  // why auto stayed on the normal scheduler
  hpp::LaunchPlacement placement;  // split runs: launch/node_selection.h
  try {
    sc.emplace(hpp::LoadScenario(scenario_path, overrides));
    if (inprocess && sc->timing.mode == hpp::TimeModeSpec::kRealTime) {
      throw hpp::ConfigError("--inprocess runs in lockstep only (drop --realtime / time.mode)");
    }
    if (domain) hpp::ResolveDomainId(domain);
    if (rt_priority_arg == "auto") {
      if (!inprocess && sc->timing.mode == hpp::TimeModeSpec::kRealTime) {
        if (const std::string err = hpp::CheckRealTimePriority(hpp::kRealTimeAutoPriority); err.empty()) {
          rt_priority = hpp::kRealTimeAutoPriority;
        } else {
          rt_priority_note = "real time on the normal scheduler: " + err;
          spdlog::warn("--rt-priority auto: {}", rt_priority_note);
        }
      }
    } else {
      rt_priority = std::stoi(rt_priority_arg);
      if (rt_priority > 0 && inprocess) throw hpp::ConfigError("--rt-priority applies to node processes: drop --inprocess");
      if (const std::string err = rt_priority > 0 ? hpp::CheckRealTimePriority(rt_priority) : ""; !err.empty()) {
        throw hpp::ConfigError("--rt-priority " + rt_priority_arg + ": " + err);
      }
    }
    if (!keystore.empty()) {
      if (inprocess) throw hpp::ConfigError("--secure secures DDS processes: drop --inprocess");
      if (discovery_mode == "on") throw hpp::ConfigError("--secure runs with simple discovery: drop --discovery-server on");
      keystore = fs::absolute(keystore).string();
      hpp::CheckKeystore(keystore, hpp::TopicGrants(*sc));
    }
    hpp::CheckDiscoveryServerArg(discovery_mode);
    const bool nodes_given = nodes_opt->count() > 0;
    if (inprocess && (!run_id.empty() || nodes_given || transport != "both" || hpp::IsDiscoveryAddress(discovery_mode))) {
      throw hpp::ConfigError("--inprocess runs every node in this process: --run-id, --nodes, --transport and a "
                             "discovery server address are for DDS runs");
    }
    if (nodes_given && run_id.empty()) {
      throw hpp::ConfigError("--nodes needs --run-id ID: the launchers of a split run find each other by the run id");
    }
    if (nodes_given) {
      if (view_opt->count() > 0) throw hpp::ConfigError("--view needs every node's record shard: not with --nodes");
      if (discovery_mode == "on") {
        throw hpp::ConfigError("--nodes with --discovery-server on: a server on this host's loopback serves no other "
                               "host; give IPV4:PORT of a server every host reaches, or off");
      }
    }
    if (transport == "shm" && (discovery_mode == "on" || hpp::IsDiscoveryAddress(discovery_mode))) {
      throw hpp::ConfigError("--transport shm: the discovery server speaks UDP; use --transport both or udp with it");
    }
    if (!keystore.empty() && hpp::IsDiscoveryAddress(discovery_mode)) {
      throw hpp::ConfigError("--secure runs with simple discovery: drop --discovery-server " + discovery_mode);
    }
    if (transport == "shm" && nodes_given) {
      throw hpp::ConfigError("--transport shm with --nodes: shared memory does not cross hosts; use udp or both");
    }
    if (!run_id.empty()) {
      const hpp::RunIdentity id = hpp::DeriveRunIdentity(run_id, domain);
      domain = id.domain_id;
      placement.partition = id.partition;
    }
    if (nodes_given) {
      const std::vector<std::string> all = hpp::LauncherNodeNames(*sc);
      placement.local = hpp::SelectNodes(node_selection, all);
      placement.split = placement.local.size() < all.size();
      for (const auto& n : all) {
        if (std::find(placement.local.begin(), placement.local.end(), n) == placement.local.end()) placement.remote.push_back(n);
      }
    }
    placement.transport = transport;
    if (hpp::IsDiscoveryAddress(discovery_mode)) placement.discovery_address = discovery_mode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }
  // The live view (launch/live_view.h): fed by the in-process bus or by the node record shards.
  std::optional<hpp::LiveState> view_state;
  std::optional<hpp::LiveView> view;
  if (view_opt->count() > 0) {
    try {
      view_state.emplace(*sc);
      view.emplace(*view_state, view_port_num, true, view_port.empty());
      std::printf("live view: %s\n", view->url().c_str());
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hpp_launch: %s\n", e.what());
      return 2;
    }
  }
  if (out_dir.empty()) out_dir = DefaultOutDir(sc->name);
  std::optional<hpp::RunFolder> folder;  // locked for the whole run
  try {
    folder.emplace(out_dir, overwrite ? hpp::RunFolder::Earlier::kRemove : hpp::RunFolder::Earlier::kRefuse);
    fs::create_directories(out_dir + "/logs");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }
  const std::string resolved_header =
      "# Resolved from " + scenario_path + " with " + std::to_string(overrides.size()) + " override(s)\n";
  const std::string resolved = out_dir + "/scenario.resolved.yaml";
  {
    std::ofstream f(resolved);
    f << resolved_header << sc->resolved_yaml << "\n";
  }
  hpp::InstallStopSignalHandlers();
  hpp::ProgressBar progress(sc->timing.duration.seconds(), std::cerr, hpp::ProgressBar::IsTerminal(2));
  const auto t0 = std::chrono::steady_clock::now();

  nlohmann::json summary;
  bool ok = true;
  std::string failure;
  if (inprocess) {
    try {
      const auto r = hpp::RunInProcess(*sc, out_dir, [&](double t) { progress.Update(t, WallSeconds(t0)); },
                                       view_state ? &*view_state : nullptr);
      summary = r.summary;
      summary["processes"] = nlohmann::json::array({{{"name", "hpp_launch --inprocess"}, {"pid", ::getpid()}}});
      if (r.stopped_by_signal != 0) {
        ok = false;
        failure = "stopped by " + hpp::DescribeSignal(r.stopped_by_signal) + " at sim " +
                  std::to_string(summary["sim_time_reached_s"].get<double>()) + " s";
      }
    } catch (const std::exception& e) {
      ok = false;
      failure = e.what();
    }
  } else {
    const int d = domain ? *domain : static_cast<int>(1 + ::getpid() % hpp::kMaxDomainId);
    if (view) view->TailShards(out_dir + "/record/shards");
    MultiProcessOutcome outcome = RunMultiProcess(*sc, resolved, out_dir, BinDir(argv[0]), d, discovery_mode, keystore,
                                                  rt_priority, placement, progress);
    std::vector<hpp::UnplannedFault> unplanned = outcome.unplanned;
    // Lockstep: an unplanned death becomes a scenario kill and the run starts again
    // (launch/unplanned_faults.h); the attempts' logs are kept under attempts/<n>/.
    int replays = 0;
    std::string replay_notes;
    std::map<std::string, int> restarts_of;  // supervision.restart: on_crash, per node
    // A split run cannot replay: the other hosts' launchers would not start again.
    if (outcome.replay && placement.split) {
      outcome.ok = false;
      outcome.failure = "unplanned fault of '" + outcome.unplanned.back().node +
                        "' in a split run (--nodes): a lockstep replay needs every node under one launcher";
      outcome.replay = false;
    }
    while (outcome.replay && replays < kMaxReplays && !hpp::StopRequested()) {
      ++replays;
      const hpp::UnplannedFault f = outcome.unplanned.back();
      const std::string keep = out_dir + "/attempts/" + std::to_string(replays);
      std::error_code ec;
      fs::create_directories(keep, ec);
      fs::rename(out_dir + "/logs", keep + "/logs", ec);
      fs::remove_all(out_dir + "/record", ec);
      try {
        std::string amended = hpp::AddKillEvent(sc->resolved_yaml, f.node, *f.died_at);
        replay_notes += "# The kill event of '" + f.node + "' at " + f.died_at->ToString() +
                        " is an unplanned fault of the run (" + f.how + "), replayed; see summary.json\n";
        const hpp::SimTime restart_at = sc->supervision.RestartAt(*f.died_at, restarts_of[f.node], sc->timing.base_step);
        if (sc->supervision.restart == hpp::SupervisionSpec::Restart::kOnCrash && restart_at < sc->timing.duration &&
            restarts_of[f.node] < sc->supervision.max_restarts) {
          ++restarts_of[f.node];
          amended = hpp::AddRestartEvent(amended, f.node, restart_at);
          replay_notes += "# The restart event of '" + f.node + "' at " + restart_at.ToString() +
                          " is supervision.restart: on_crash\n";
          unplanned.back().effect += "; restarted at " + restart_at.ToString() + " (supervision: on_crash)";
        }
        sc.emplace(ReplaceResolvedScenario(resolved, resolved_header + replay_notes, amended));
      } catch (const std::exception& e) {
        outcome.ok = false;
        outcome.failure = "unplanned fault of '" + f.node + "' (" + f.how + ") at " + f.died_at->ToString() +
                          " cannot be replayed as a scenario kill: " + e.what();
        break;
      }
      spdlog::warn("replay {}: running again with a kill of '{}' at {}", replays, f.node, f.died_at->ToString());
      if (view_state) view_state->AddMarker(f.died_at->seconds(), "unplanned: " + f.node + " died (" + f.how + "), replayed");
      outcome = RunMultiProcess(*sc, resolved, out_dir, BinDir(argv[0]), d, discovery_mode, keystore, rt_priority,
                                placement, progress);
      unplanned.insert(unplanned.end(), outcome.unplanned.begin(), outcome.unplanned.end());
    }
    if (outcome.replay && outcome.ok) {
      outcome.ok = false;
      outcome.failure = "more than " + std::to_string(kMaxReplays) + " unplanned faults: not replayed again";
    }
    if (sc->timing.mode == hpp::TimeModeSpec::kRealTime) {
      // Real time: the nodes that died stay dead; the record is checked against the scenario
      // with their kills (so their missing samples after the death are no loss of the record).
      std::string yaml = outcome.crash_yaml.empty() ? sc->resolved_yaml : outcome.crash_yaml, notes;
      for (const auto& f : unplanned) {
        if (f.dead_for_the_rest) {
          yaml = hpp::AddKillEvent(yaml, f.node, *f.died_at);
          notes += "# A kill event of '" + f.node + "' is an unplanned fault of the run (" + f.how + ")\n";
        } else if (f.died_at && f.effect.find("on_crash") != std::string::npos) {
          notes += "# The kill and restart events of '" + f.node + "' at " + f.died_at->ToString() +
                   " are an unplanned fault of the run (" + f.how + ") and supervision.restart: on_crash\n";
        }
      }
      if (!notes.empty()) {
        try {
          sc.emplace(ReplaceResolvedScenario(resolved, resolved_header + notes, yaml));
        } catch (const std::exception& e) {
          spdlog::error("record: cannot add the unplanned faults to the scenario: {}", e.what());
        }
      }
    }
    ok = outcome.ok;
    failure = outcome.failure;
    if (view) view->EndOfRun();  // its last read of the shards, before the merge removes them
    try {
      if (placement.split && !placement.Runs("grid")) {
        // The record is merged where the grid runs (hpp_merge): this host keeps its shards.
        summary = nlohmann::json::object();
      } else {
        const std::vector<std::string> elsewhere = hpp::NodesWithoutShard(placement.remote, {out_dir + "/record/shards"});
        summary = hpp::MergeRecordShards(*sc, out_dir);
        if (placement.split) summary["shards_elsewhere"] = elsewhere;
      }
    } catch (const std::exception& e) {
      summary = nlohmann::json::object();
      summary["record_error"] = e.what();
      spdlog::error("record: {}", e.what());
    }
    summary["processes"] = outcome.processes;
    summary["process_faults_executed"] = outcome.process_faults;
    summary["shutdown_aborts"] = outcome.shutdown_aborts;
    summary["unplanned_faults"] = nlohmann::json::array();
    for (const auto& f : unplanned) summary["unplanned_faults"].push_back(hpp::ToJson(f));
    summary["lockstep_replays"] = replays;
    summary["stopped_after_end"] = outcome.stopped_after_end;
    summary["domain_id"] = d;
    summary["transport"] = placement.transport;
    if (!run_id.empty()) {
      summary["run_id"] = run_id;
      summary["partition"] = placement.partition;
    }
    if (placement.split) summary["split"] = {{"nodes_here", placement.local}, {"nodes_elsewhere", placement.remote}};
    summary["secure"] = !keystore.empty();
    summary["rt_priority"] = rt_priority;
    if (!rt_priority_note.empty()) summary["rt_priority_note"] = rt_priority_note;
    hpp::AddToSummary(summary, hpp::MergeNodeStatsFiles(outcome.stats_files));
    // Killed processes leave their shared-memory files behind: remove every zombie now.
    const hpp::ShmCleanupResult shm =
        hpp::RemoveZombieShmFiles("/dev/shm", std::chrono::seconds(10), hpp::DomainPortRange(d));
    summary["shm_zombies_removed"] = {{"segments", shm.segments}, {"ports", shm.ports}};
    if (shm.segments + shm.ports > 0) {
      spdlog::info("removed {} zombie shared-memory segment(s) and {} port(s) of killed processes", shm.segments,
                   shm.ports);
    }
  }
  progress.Finish();
  const double wall_s = WallSeconds(t0);
  summary["mode"] = inprocess ? "inprocess" : (sc->timing.mode == hpp::TimeModeSpec::kLockstep ? "lockstep" : "realtime");
  summary["wall_time_s"] = wall_s;
  // Simulated time reached per wall second (a failed run reached less than the duration).
  if (!summary.contains("sim_time_reached_s")) summary["sim_time_reached_s"] = ok ? sc->timing.duration.seconds() : 0.0;
  const double reached_s = summary["sim_time_reached_s"].get<double>();
  summary["real_time_factor"] = reached_s / wall_s;
  if (!ok) {
    summary["complete"] = false;
    summary["failure"] = failure;
  }
  if (!summary.contains("complete")) summary["complete"] = false;
  hpp::WriteJson(out_dir + "/summary.json", summary);
  if (view) view->Finish(summary);
  if (!no_plots && !placement.split) RunPlots(out_dir);  // split: hpp_merge has the whole record

  const bool complete = summary["complete"].get<bool>();
  std::printf("run folder: %s\n", out_dir.c_str());
  if (summary.contains("nadir_hz")) {
    std::printf("nadir %.4f Hz, RoCoF %.3f Hz/s, rise time %s s, lost samples %s, wall %.1f s (RTF %.1fx)\n",
                summary["nadir_hz"].get<double>(), summary["rocof_max_hz_per_s"].get<double>(),
                summary["rise_time_s"].is_number() ? std::to_string(summary["rise_time_s"].get<double>()).c_str() : "n/a",
                summary.contains("lost_samples") ? summary["lost_samples"].dump().c_str() : "?", wall_s,
                reached_s / wall_s);
  }
  if (!ok) {
    std::fprintf(stderr, "hpp_launch: run %s: %s (record marked incomplete)\n",
                 hpp::StopRequested() ? "stopped" : "failed", failure.c_str());
    return hpp::StopRequested() ? 128 + hpp::StopSignal() : 3;
  }
  if (placement.split) {
    // This launcher answers for its own nodes; the record is complete only once hpp_merge has
    // the shards of every host.
    std::fprintf(stderr,
                 "hpp_launch: split run '%s': %zu node(s) here, %zu elsewhere; the record is merged on the grid's "
                 "host: copy the other hosts' run folders there and run hpp_merge %s OTHER_RUN_DIR...\n",
                 run_id.c_str(), placement.local.size(), placement.remote.size(),
                 placement.Runs("grid") ? out_dir.c_str() : "GRID_RUN_DIR");
  } else if (!complete) {
    std::fprintf(stderr, "hpp_launch: the record is incomplete (see summary.json 'record')\n");
    return 4;
  }
  if (summary.contains("unplanned_faults") && !summary["unplanned_faults"].empty()) {
    std::fprintf(stderr, "hpp_launch: the run completed with %zu unplanned fault(s) (summary.json 'unplanned_faults')\n",
                 summary["unplanned_faults"].size());
    return 5;
  }
  const std::uint64_t missed = summary.contains("missed_in_transport") ? summary["missed_in_transport"].value("total", 0ull) : 0ull;
  if (missed > 0) {
    std::fprintf(stderr, "hpp_launch: %llu sample(s) never reached a consumer (real time; summary.json "
                 "'missed_in_transport'); the record of what was sent is complete\n", static_cast<unsigned long long>(missed));
    return 4;
  }
  return 0;
}
