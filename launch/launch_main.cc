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
#include "launch/multiprocess_run.h"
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

// Writes `yaml` (with the header lines `header`) as the run folder's resolved scenario and loads
// it; the file is replaced only once the loader accepted it. Throws what the loader throws.
hpp::Scenario ReplaceResolvedScenario(const std::string& path, const std::string& header, const std::string& yaml) {
  const std::string tmp = path + ".new";
  try {
    hpp::Scenario sc = hpp::WriteAndLoadScenario(tmp, header, yaml);
    fs::rename(tmp, path);
    return sc;
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

// Unplanned faults turned into lockstep replays, at most this many per run.
constexpr int kMaxReplays = 4;

// The command line of hpp_launch, one field per option (ParseLaunchArgs).
struct LaunchArgs {
  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  bool inprocess = false, realtime = false, no_plots = false, overwrite = false, resume = false;
  std::optional<double> speed;
  std::optional<int> domain;
  std::string discovery_mode = "auto";
  std::string run_id, node_selection, transport = "both";
  std::string keystore;
  std::string rt_priority_arg = "auto";
  std::string lockstep_scheduler = "batch";
  std::vector<std::string> sweeps;
  int jobs = 1;
  std::string study_base;
  std::string view_port;
  int view_port_num = 0;
  bool nodes_given = false;  // --nodes
  bool view_given = false;   // --view
};

// What the command line resolves to for one run (ResolveRun).
struct RunSetup {
  std::optional<hpp::Scenario> sc;
  int rt_priority = 0;             // resolved --rt-priority
  std::string rt_priority_note;    // why auto stayed on the normal scheduler
  bool sched_batch = false;        // the nodes run SCHED_BATCH (lockstep, --lockstep-scheduler batch)
  hpp::LaunchPlacement placement;  // split runs: launch/node_selection.h
};

// What a run produced for summary.json and the exit code.
struct RunResult {
  nlohmann::json summary;
  bool ok = true;
  std::string failure;
};

// The command line of hpp_launch (README "Run"); exit code when parsing ends the program
// (--help: 0, a bad command line: 2), nullopt to go on. Long by nature: one statement per option.
std::optional<int> ParseLaunchArgs(int argc, char** argv, LaunchArgs& a) {
  CLI::App app{"Launch a hybrid power plant emulation: every node as its own process over DDS (default) "
               "or all in one process (--inprocess); writes a run folder with record, summary and plots.",
               "hpp_launch"};
  app.add_option("scenario", a.scenario_path, "scenario YAML (launch/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", a.out_dir, "run folder (default runs/<name>-<time>)");
  app.add_flag("--inprocess", a.inprocess, "run every node in this process over the in-process bus (R-P2)");
  app.add_flag("--realtime", a.realtime, "pace on the wall clock (time.mode=realtime)");
  app.add_option("--speed", a.speed, "real-time speed factor (sim s per wall s), > 0 and <= 1000")
      ->check(CLI::Validator(
          [](const std::string& v) {
            double x = 0.0;
            if (!CLI::detail::lexical_cast(v, x) || !(x > 0.0 && x <= 1000.0)) {
              return "must be a number > 0 and <= 1000 (sim seconds per wall second), got '" + v + "'";
            }
            return std::string();
          },
          "SPEED"));
  app.add_option("--set", a.overrides, hpp::kOverrideHelp);
  app.add_option("--domain", a.domain, "DDS domain id 0..232 (default: a fresh one from the process id)");
  app.add_flag("--no-plots", a.no_plots, "do not draw the PNG plots");
  app.add_flag("--overwrite", a.overwrite,
               "replace the earlier run or study in --out (without it such a folder is refused)");
  app.add_option("--discovery-server", a.discovery_mode,
                 "DDS discovery through a Fast DDS discovery server: on (started by the launcher on loopback), off, "
                 "auto (on above 20 node processes, off in a split run), or IPV4:PORT of a server started elsewhere "
                 "(fast-discovery-server -i 0 -l IPV4 -p PORT)")
      ->type_name("on|off|auto|IPV4:PORT");
  app.add_option("--run-id", a.run_id,
                 "join the run named ID: its DDS domain (FNV-1a of ID mod 233, unless --domain) and partition "
                 "(hpp-run-ID) come from the ID, so launchers on several hosts with the same scenario and ID form "
                 "one run");
  CLI::Option* nodes_opt = app.add_option("--nodes", a.node_selection,
                 "with --run-id: start only these nodes, comma separated names or globs (grid, hppc, WPP, SPP, ESS, "
                 "wt01, ...; e.g. 'grid,hppc' here, 'wpp,wt*' on another host)")
      ->type_name("SELECTION");
  app.add_option("--transport", a.transport,
                 "DDS transports of the nodes: shm (shared memory only, one host), udp (UDPv4 only), both "
                 "(shared memory between processes of a host, UDP to other hosts; the default)")
      ->check(CLI::IsMember({"shm", "udp", "both"}));
  app.add_option("--secure", a.keystore,
                 "DDS Security: run every node with its identity from this keystore (made by hpp_security init "
                 "for the scenario); simple discovery, no discovery server")
      ->check(CLI::ExistingDirectory);
  app.add_option("--rt-priority", a.rt_priority_arg,
                 "run every node process SCHED_FIFO at this priority (1..98; needs root or CAP_SYS_NICE), so that "
                 "ticks and DDS threads preempt other work on a busy machine; 0: normal scheduling; auto (default): "
                 "20 in real time when allowed (else normal, with a warning), normal in lockstep")
      ->check(CLI::IsMember({"auto"}) | CLI::Range(0, hpp::kMaxRtPriority));
  app.add_option("--lockstep-scheduler", a.lockstep_scheduler,
                 "lockstep: batch (default) runs every node process SCHED_BATCH, whose wake-ups do not preempt "
                 "the running task (faster: host/rt_priority.h); normal keeps the default scheduler. Not used in "
                 "real time, with --rt-priority N in lockstep (SCHED_FIFO) or with --secure")
      ->check(CLI::IsMember({"batch", "normal"}));
  app.add_option("--sweep", a.sweeps,
                 "sweep a scenario value, key.path=v1,v2,... (repeatable: the product of all); the run folder "
                 "gets one case folder per combination, table.csv, table.md and report.md. A study file "
                 "(launch/studies/*.yaml) is a sweep written down")
      ->type_name("KEY=V1,V2,...");
  app.add_option("--jobs", a.jobs, "studies and sweeps: cases run at the same time")->check(CLI::Range(1, 16));
  app.add_flag("--resume", a.resume, "studies and sweeps: keep the cases of --out whose summary says complete");
  app.add_option("--base", a.study_base, "studies: run on this scenario instead of the study's own (e.g. the small plant)")
      ->check(CLI::ExistingFile);
  CLI::Option* view_opt =
      app.add_option("--view", a.view_port,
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
  a.nodes_given = nodes_opt->count() > 0;
  a.view_given = view_opt->count() > 0;
  a.view_port_num = hpp::LiveView::kDefaultPort;
  if (!a.view_port.empty()) {
    std::size_t used = 0;
    try {
      a.view_port_num = std::stoi(a.view_port, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != a.view_port.size() || a.view_port_num < 0 || a.view_port_num > 65535) {
      std::fprintf(stderr, "hpp_launch: --view: a port 0..65535 expected, got '%s'\n", a.view_port.c_str());
      return 2;
    }
  }
  return std::nullopt;
}

// Studies and sweeps: every case is a child hpp_launch with the remaining options. nullopt when
// the command names one run.
std::optional<int> RunStudyOrSweep(const LaunchArgs& a, const std::string& bin_dir) {
  try {
    const bool is_study = hpp::IsStudyFile(a.scenario_path);
    if (is_study || !a.sweeps.empty()) {
      if (!a.run_id.empty() || a.nodes_given) {
        throw std::runtime_error("--run-id and --nodes name one run: not with a study or a sweep");
      }
      if (a.view_given) {
        throw std::runtime_error("--view watches one run: open a case with hpp_view RUN/cases/<case> once it is done");
      }
      hpp::StudySpec study = is_study ? hpp::LoadStudy(a.scenario_path) : hpp::SweepStudy(a.scenario_path, a.sweeps);
      if (is_study) hpp::AddSweeps(study, a.sweeps);
      if (!a.study_base.empty()) study.scenario_path = a.study_base;
      study.sets.insert(study.sets.end(), a.overrides.begin(), a.overrides.end());
      hpp::StudyRunOptions o;
      o.out_dir = a.out_dir.empty() ? DefaultOutDir(study.name) : a.out_dir;
      o.launch_exe = bin_dir + "/hpp_launch";
      if (a.inprocess) o.case_args.push_back("--inprocess");
      if (a.realtime) o.case_args.push_back("--realtime");
      if (a.rt_priority_arg != "auto") o.case_args.insert(o.case_args.end(), {"--rt-priority", a.rt_priority_arg});
      o.case_args.insert(o.case_args.end(), {"--lockstep-scheduler", a.lockstep_scheduler});
      if (a.speed) o.case_args.insert(o.case_args.end(), {"--speed", std::to_string(*a.speed)});
      if (!a.keystore.empty()) o.case_args.insert(o.case_args.end(), {"--secure", fs::absolute(a.keystore).string()});
      o.jobs = a.jobs;
      o.resume = a.resume;
      o.no_plots = a.no_plots;
      const hpp::RunFolder folder(o.out_dir, a.resume      ? hpp::RunFolder::Earlier::kKeep
                                             : a.overwrite ? hpp::RunFolder::Earlier::kRemove
                                                           : hpp::RunFolder::Earlier::kRefuse);
      hpp::InstallStopSignalHandlers();
      return hpp::RunStudy(study, o);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }
  return std::nullopt;
}

// The run's scenario (with --realtime/--speed as overrides) and every check of the command line
// against it; exit code 2 with a message on bad input, nullopt to go on.
std::optional<int> ResolveRun(LaunchArgs& a, RunSetup& r) {
  if (a.realtime) a.overrides.push_back("time.mode=realtime");
  if (a.speed) a.overrides.push_back("time.speed=" + std::to_string(*a.speed));
  try {
    r.sc.emplace(hpp::LoadScenario(a.scenario_path, a.overrides));
    if (a.inprocess && r.sc->timing.mode == hpp::TimeModeSpec::kRealTime) {
      throw hpp::ConfigError("--inprocess runs in lockstep only (drop --realtime / time.mode)");
    }
    if (a.domain) hpp::ResolveDomainId(a.domain);
    if (a.rt_priority_arg == "auto") {
      if (!a.inprocess && r.sc->timing.mode == hpp::TimeModeSpec::kRealTime) {
        if (const std::string err = hpp::CheckRealTimePriority(hpp::kRealTimeAutoPriority); err.empty()) {
          r.rt_priority = hpp::kRealTimeAutoPriority;
        } else {
          r.rt_priority_note = "real time on the normal scheduler: " + err;
          spdlog::warn("--rt-priority auto: {}", r.rt_priority_note);
        }
      }
    } else {
      r.rt_priority = std::stoi(a.rt_priority_arg);
      if (r.rt_priority > 0 && a.inprocess) throw hpp::ConfigError("--rt-priority applies to node processes: drop --inprocess");
      if (const std::string err = r.rt_priority > 0 ? hpp::CheckRealTimePriority(r.rt_priority) : ""; !err.empty()) {
        throw hpp::ConfigError("--rt-priority " + a.rt_priority_arg + ": " + err);
      }
    }
    // Secured runs keep the normal scheduler: their start's authentication handshakes needed
    // participant restarts more often on SCHED_BATCH (README "Stop 26").
    r.sched_batch = !a.inprocess && r.sc->timing.mode == hpp::TimeModeSpec::kLockstep && r.rt_priority == 0 &&
                    a.lockstep_scheduler == "batch" && a.keystore.empty();
    if (!a.keystore.empty()) {
      if (a.inprocess) throw hpp::ConfigError("--secure secures DDS processes: drop --inprocess");
      if (a.discovery_mode == "on") throw hpp::ConfigError("--secure runs with simple discovery: drop --discovery-server on");
      a.keystore = fs::absolute(a.keystore).string();
      hpp::CheckKeystore(a.keystore, hpp::TopicGrants(*r.sc));
    }
    hpp::CheckDiscoveryServerArg(a.discovery_mode);
    if (a.inprocess && (!a.run_id.empty() || a.nodes_given || a.transport != "both" || hpp::IsDiscoveryAddress(a.discovery_mode))) {
      throw hpp::ConfigError("--inprocess runs every node in this process: --run-id, --nodes, --transport and a "
                             "discovery server address are for DDS runs");
    }
    if (a.nodes_given && a.run_id.empty()) {
      throw hpp::ConfigError("--nodes needs --run-id ID: the launchers of a split run find each other by the run id");
    }
    if (a.nodes_given) {
      if (a.view_given) throw hpp::ConfigError("--view needs every node's record shard: not with --nodes");
      if (a.discovery_mode == "on") {
        throw hpp::ConfigError("--nodes with --discovery-server on: a server on this host's loopback serves no other "
                               "host; give IPV4:PORT of a server every host reaches, or off");
      }
    }
    if (a.transport == "shm" && (a.discovery_mode == "on" || hpp::IsDiscoveryAddress(a.discovery_mode))) {
      throw hpp::ConfigError("--transport shm: the discovery server speaks UDP; use --transport both or udp with it");
    }
    if (!a.keystore.empty() && hpp::IsDiscoveryAddress(a.discovery_mode)) {
      throw hpp::ConfigError("--secure runs with simple discovery: drop --discovery-server " + a.discovery_mode);
    }
    if (a.transport == "shm" && a.nodes_given) {
      throw hpp::ConfigError("--transport shm with --nodes: shared memory does not cross hosts; use udp or both");
    }
    if (!a.run_id.empty()) {
      const hpp::RunIdentity id = hpp::DeriveRunIdentity(a.run_id, a.domain);
      a.domain = id.domain_id;
      r.placement.partition = id.partition;
    }
    if (a.nodes_given) {
      const std::vector<std::string> all = hpp::LauncherNodeNames(*r.sc);
      r.placement.local = hpp::SelectNodes(a.node_selection, all);
      r.placement.split = r.placement.local.size() < all.size();
      for (const auto& n : all) {
        const auto& local = r.placement.local;
        if (std::find(local.begin(), local.end(), n) == local.end()) r.placement.remote.push_back(n);
      }
    }
    r.placement.transport = a.transport;
    if (hpp::IsDiscoveryAddress(a.discovery_mode)) r.placement.discovery_address = a.discovery_mode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }
  return std::nullopt;
}

// Lockstep: an unplanned death becomes a scenario kill and the run starts again
// (launch/unplanned_faults.h), at most kMaxReplays times; the attempts' logs are kept under
// attempts/<n>/. Every replay's faults are added to `unplanned`. Returns the number of replays.
int ReplayUnplannedFaults(hpp::MultiProcessArgs& run_args, hpp::MultiProcessOutcome& outcome,
                          std::vector<hpp::UnplannedFault>& unplanned, RunSetup& r, const std::string& resolved,
                          const std::string& resolved_header, hpp::ProgressBar& progress, hpp::LiveState* view_state) {
  const std::string& out_dir = run_args.out_dir;
  int replays = 0;
  std::string replay_notes;
  std::map<std::string, int> restarts_of;  // supervision.restart: on_crash, per node
  // A split run cannot replay: the other hosts' launchers would not start again.
  if (outcome.replay && r.placement.split) {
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
      std::string amended = hpp::AddKillEvent(r.sc->resolved_yaml, f.node, *f.died_at);
      replay_notes += "# The kill event of '" + f.node + "' at " + f.died_at->ToString() +
                      " is an unplanned fault of the run (" + f.how + "), replayed; see summary.json\n";
      std::string why_not;
      if (const auto restart_at = r.sc->supervision.CrashRestartAt(*f.died_at, restarts_of[f.node],
                                                                   r.sc->timing.base_step, r.sc->timing.duration,
                                                                   why_not)) {
        ++restarts_of[f.node];
        amended = hpp::AddRestartEvent(amended, f.node, *restart_at);
        replay_notes += "# The restart event of '" + f.node + "' at " + restart_at->ToString() +
                        " is supervision.restart: on_crash\n";
        unplanned.back().effect += "; restarted at " + restart_at->ToString() + " (supervision: on_crash)";
        unplanned.back().restarted_at = *restart_at;
      } else if (!why_not.empty()) {
        unplanned.back().effect += "; not restarted: " + why_not;
      }
      r.sc.emplace(ReplaceResolvedScenario(resolved, resolved_header + replay_notes, amended));
    } catch (const std::exception& e) {
      outcome.ok = false;
      outcome.failure = "unplanned fault of '" + f.node + "' (" + f.how + ") at " + f.died_at->ToString() +
                        " cannot be replayed as a scenario kill: " + e.what();
      break;
    }
    spdlog::warn("replay {}: running again with a kill of '{}' at {}", replays, f.node, f.died_at->ToString());
    if (view_state) view_state->AddMarker(f.died_at->seconds(), "unplanned: " + f.node + " died (" + f.how + "), replayed");
    run_args.scenario = &*r.sc;
    outcome = hpp::RunMultiProcess(run_args, progress);
    unplanned.insert(unplanned.end(), outcome.unplanned.begin(), outcome.unplanned.end());
  }
  if (outcome.replay && outcome.ok) {
    outcome.ok = false;
    outcome.failure = "more than " + std::to_string(kMaxReplays) + " unplanned faults: not replayed again";
  }
  return replays;
}

// Real time: the nodes that died stay dead (or came back with supervision.restart: on_crash);
// the record is checked against the scenario with their kills and restarts (so their missing
// samples after the death are no loss of the record), which becomes the resolved scenario.
void AddRealTimeFaultsToScenario(RunSetup& r, const hpp::MultiProcessOutcome& outcome,
                                 const std::vector<hpp::UnplannedFault>& unplanned, const std::string& resolved,
                                 const std::string& resolved_header) {
  std::string yaml = outcome.crash_yaml.empty() ? r.sc->resolved_yaml : outcome.crash_yaml, notes;
  for (const auto& f : unplanned) {
    if (f.dead_for_the_rest) {
      yaml = hpp::AddKillEvent(yaml, f.node, *f.died_at);
      notes += "# A kill event of '" + f.node + "' is an unplanned fault of the run (" + f.how + ")\n";
    } else if (f.died_at && f.restarted_at) {
      notes += "# The kill and restart events of '" + f.node + "' at " + f.died_at->ToString() +
               " are an unplanned fault of the run (" + f.how + ") and supervision.restart: on_crash\n";
    }
  }
  if (!notes.empty()) {
    try {
      r.sc.emplace(ReplaceResolvedScenario(resolved, resolved_header + notes, yaml));
    } catch (const std::exception& e) {
      spdlog::error("record: cannot add the unplanned faults to the scenario: {}", e.what());
    }
  }
}

// The facts of a run over DDS in summary.json: processes, faults, replays, transport, security.
void AddDdsRunToSummary(nlohmann::json& summary, const LaunchArgs& a, const RunSetup& r,
                        const hpp::MultiProcessOutcome& outcome, const std::vector<hpp::UnplannedFault>& unplanned,
                        int replays, int d) {
  summary["processes"] = outcome.processes;
  summary["process_faults_executed"] = outcome.process_faults;
  summary["shutdown_aborts"] = outcome.shutdown_aborts;
  summary["unplanned_faults"] = nlohmann::json::array();
  for (const auto& f : unplanned) summary["unplanned_faults"].push_back(hpp::ToJson(f));
  summary["lockstep_replays"] = replays;
  summary["stopped_after_end"] = outcome.stopped_after_end;
  summary["domain_id"] = d;
  summary["transport"] = r.placement.transport;
  if (!a.run_id.empty()) {
    summary["run_id"] = a.run_id;
    summary["partition"] = r.placement.partition;
  }
  if (r.placement.split) summary["split"] = {{"nodes_here", r.placement.local}, {"nodes_elsewhere", r.placement.remote}};
  summary["secure"] = !a.keystore.empty();
  summary["rt_priority"] = r.rt_priority;
  summary["scheduler"] = r.rt_priority > 0 ? "SCHED_FIFO " + std::to_string(r.rt_priority)
                         : r.sched_batch    ? std::string("SCHED_BATCH")
                                            : std::string("SCHED_OTHER");
  if (!r.rt_priority_note.empty()) summary["rt_priority_note"] = r.rt_priority_note;
  hpp::AddToSummary(summary, hpp::MergeNodeStatsFiles(outcome.stats_files));
  // Killed processes leave their shared-memory files behind: remove every zombie now. The
  // participants: every node process started (restarts included), the launcher's own and the
  // discovery server, with room to spare.
  const int participants = static_cast<int>(outcome.processes.size()) + 8;
  const hpp::ShmCleanupResult shm =
      hpp::RemoveZombieShmFiles("/dev/shm", std::chrono::seconds(10), hpp::RunPortRange(d, participants));
  summary["shm_zombies_removed"] = {{"segments", shm.segments}, {"ports", shm.ports}};
  if (shm.segments + shm.ports > 0) {
    spdlog::info("removed {} zombie shared-memory segment(s) and {} port(s) of killed processes", shm.segments,
                 shm.ports);
  }
}

// A run over DDS (launch/multiprocess_run.h), with its lockstep replays; then the record merged
// from the node shards, and the summary.
RunResult RunOverDds(const LaunchArgs& a, RunSetup& r, const std::string& resolved, const std::string& resolved_header,
                     const std::string& bin_dir, hpp::ProgressBar& progress, hpp::LiveState* view_state,
                     hpp::LiveView* view) {
  RunResult res;
  nlohmann::json& summary = res.summary;
  const int d = a.domain ? *a.domain : static_cast<int>(1 + ::getpid() % hpp::kMaxDomainId);
  if (view) view->TailShards(a.out_dir + "/record/shards");
  hpp::MultiProcessArgs run_args{&*r.sc, resolved, a.out_dir, bin_dir, d, a.discovery_mode, a.keystore, r.rt_priority,
                                 r.sched_batch, r.placement};
  hpp::MultiProcessOutcome outcome = hpp::RunMultiProcess(run_args, progress);
  std::vector<hpp::UnplannedFault> unplanned = outcome.unplanned;
  const int replays = ReplayUnplannedFaults(run_args, outcome, unplanned, r, resolved, resolved_header, progress, view_state);
  if (r.sc->timing.mode == hpp::TimeModeSpec::kRealTime) {
    AddRealTimeFaultsToScenario(r, outcome, unplanned, resolved, resolved_header);
  }
  res.ok = outcome.ok;
  res.failure = outcome.failure;
  if (view) view->EndOfRun();  // its last read of the shards, before the merge removes them
  try {
    if (r.placement.split && !r.placement.Runs("grid")) {
      // The record is merged where the grid runs (hpp_merge): this host keeps its shards.
      summary = nlohmann::json::object();
    } else {
      const std::vector<std::string> elsewhere = hpp::NodesWithoutShard(r.placement.remote, {a.out_dir + "/record/shards"});
      summary = hpp::MergeRecordShards(*r.sc, a.out_dir);
      if (r.placement.split) summary["shards_elsewhere"] = elsewhere;
    }
  } catch (const std::exception& e) {
    summary = nlohmann::json::object();
    summary["record_error"] = e.what();
    spdlog::error("record: {}", e.what());
  }
  AddDdsRunToSummary(summary, a, r, outcome, unplanned, replays, d);
  return res;
}

// summary.json, the live view's last state, the plots, the closing lines and the exit code
// (README "Exit codes").
int FinishRun(const LaunchArgs& a, const RunSetup& r, RunResult& res, double wall_s, hpp::LiveView* view) {
  nlohmann::json& summary = res.summary;
  const bool ok = res.ok;
  const std::string& failure = res.failure;
  summary["mode"] = a.inprocess ? "inprocess" : (r.sc->timing.mode == hpp::TimeModeSpec::kLockstep ? "lockstep" : "realtime");
  summary["wall_time_s"] = wall_s;
  // Simulated time reached per wall second (a failed run reached less than the duration).
  if (!summary.contains("sim_time_reached_s")) summary["sim_time_reached_s"] = ok ? r.sc->timing.duration.seconds() : 0.0;
  const double reached_s = summary["sim_time_reached_s"].get<double>();
  summary["real_time_factor"] = reached_s / wall_s;
  if (!ok) {
    summary["complete"] = false;
    summary["failure"] = failure;
  }
  if (!summary.contains("complete")) summary["complete"] = false;
  hpp::WriteJson(a.out_dir + "/summary.json", summary);
  if (view) view->Finish(summary);
  if (!a.no_plots && !r.placement.split) hpp::DrawRunPlots(a.out_dir, "hpp_launch");  // split: hpp_merge has the whole record

  const bool complete = summary["complete"].get<bool>();
  std::printf("run folder: %s\n", a.out_dir.c_str());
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
  if (r.placement.split) {
    // This launcher answers for its own nodes; the record is complete only once hpp_merge has
    // the shards of every host.
    std::fprintf(stderr,
                 "hpp_launch: split run '%s': %zu node(s) here, %zu elsewhere; the record is merged on the grid's "
                 "host: copy the other hosts' run folders there and run hpp_merge %s OTHER_RUN_DIR...\n",
                 a.run_id.c_str(), r.placement.local.size(), r.placement.remote.size(),
                 r.placement.Runs("grid") ? a.out_dir.c_str() : "GRID_RUN_DIR");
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

// One run (not a study): the live view, the run folder, the run in process or over DDS, then
// FinishRun.
int RunOnce(LaunchArgs& a, RunSetup& r, const std::string& bin_dir) {
  // The live view (launch/live_view.h): fed by the in-process bus or by the node record shards.
  std::optional<hpp::LiveState> view_state;
  std::optional<hpp::LiveView> view;
  if (a.view_given) {
    try {
      view_state.emplace(*r.sc);
      view.emplace(*view_state, a.view_port_num, true, a.view_port.empty());
      std::printf("live view: %s\n", view->url().c_str());
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hpp_launch: %s\n", e.what());
      return 2;
    }
  }
  if (a.out_dir.empty()) a.out_dir = DefaultOutDir(r.sc->name);
  std::optional<hpp::RunFolder> folder;  // locked for the whole run
  try {
    folder.emplace(a.out_dir, a.overwrite ? hpp::RunFolder::Earlier::kRemove : hpp::RunFolder::Earlier::kRefuse);
    fs::create_directories(a.out_dir + "/logs");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }
  const std::string resolved_header =
      "# Resolved from " + a.scenario_path + " with " + std::to_string(a.overrides.size()) + " override(s)\n";
  const std::string resolved = a.out_dir + "/scenario.resolved.yaml";
  {
    std::ofstream f(resolved);
    f << resolved_header << r.sc->resolved_yaml << "\n";
  }
  hpp::InstallStopSignalHandlers();
  hpp::ProgressBar progress(r.sc->timing.duration.seconds(), std::cerr, hpp::ProgressBar::IsTerminal(2));
  const auto t0 = std::chrono::steady_clock::now();

  RunResult res;
  if (a.inprocess) {
    try {
      const auto ip = hpp::RunInProcess(*r.sc, a.out_dir, [&](double t) { progress.Update(t, WallSeconds(t0)); },
                                       view_state ? &*view_state : nullptr);
      res.summary = ip.summary;
      res.summary["processes"] = nlohmann::json::array({{{"name", "hpp_launch --inprocess"}, {"pid", ::getpid()}}});
      if (ip.stopped_by_signal != 0) {
        res.ok = false;
        res.failure = "stopped by " + hpp::DescribeSignal(ip.stopped_by_signal) + " at sim " +
                      std::to_string(res.summary["sim_time_reached_s"].get<double>()) + " s";
      }
    } catch (const std::exception& e) {
      res.ok = false;
      res.failure = e.what();
    }
  } else {
    res = RunOverDds(a, r, resolved, resolved_header, bin_dir, progress, view_state ? &*view_state : nullptr,
                     view ? &*view : nullptr);
  }
  progress.Finish();
  return FinishRun(a, r, res, WallSeconds(t0), view ? &*view : nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  LaunchArgs a;
  if (const auto rc = ParseLaunchArgs(argc, argv, a)) return *rc;
  spdlog::set_pattern("[%H:%M:%S.%e] [hpp_launch] [%l] %v");
  const std::string bin_dir = BinDir(argv[0]);
  if (const auto rc = RunStudyOrSweep(a, bin_dir)) return *rc;
  RunSetup r;
  if (const auto rc = ResolveRun(a, r)) return *rc;
  return RunOnce(a, r, bin_dir);
}
