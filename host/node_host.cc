#include "host/node_host.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <algorithm>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include "bus/bus_stats.h"
#include "bus/lifecycle.h"
#include "bus/lockstep_gate.h"
#include "bus/periodic_loop.h"
#include "bus/stop_signal.h"
#include "dds/dds_bus.h"
#include "dds/domain_id.h"
#include "host/lifecycle_timeouts.h"
#include "host/record_shard.h"
#include "host/rt_priority.h"
#include "host/topology.h"

namespace hpp {


namespace {

using std::chrono::milliseconds;

// --stats-out: the node's run statistics and its bus's (bus/bus_stats.h), merged by hpp_launch.
void WriteStatsFile(const std::string& path, const NodeRunStats& stats) {
  std::ofstream f(path);
  f << ToJson(stats).dump(1) << "\n";
  if (!f) spdlog::error("cannot write the statistics file {}", path);
}

// A node killed by the scenario stops at its kill time (lockstep and real time): RunHosted returns kKilled
// after every sample it wrote was acknowledged, RunNodeMain then deletes its endpoints and DDS
// participant (so its peers drop it at once: no ghost readers that would hold their writers'
// history until a lease ran out), touches --left-marker and waits for the launcher's SIGKILL.
constexpr int kKilled = 100;

int PlayDead(const std::string& name, const std::string& marker) {
  if (!marker.empty()) std::ofstream(marker) << "left DDS\n";
  spdlog::warn("{}: dead (scenario kill), left DDS: waiting for SIGKILL", name);
  const auto give_up = std::chrono::steady_clock::now() + kLifecycleTimeouts.killed_wait_for_sigkill;
  while (std::chrono::steady_clock::now() < give_up && !StopRequested()) std::this_thread::sleep_for(milliseconds(100));
  if (StopRequested()) return 128 + StopSignal();
  spdlog::error("{}: no SIGKILL within {} s of leaving", name,
                kLifecycleTimeouts.killed_wait_for_sigkill.count() / 1000);
  return 3;
}

// The node as RunLockstep ticks it: after every tick its samples go to the record shard.
// Also hands the shard writer, about once a wall second, the latency statistics of the node's
// inputs per link class (the live view's latency panel). They are taken on the ticking thread,
// which is the one that reads the inputs and so updates the histograms.
class ShardedTicks final : public LockstepNode {
 public:
  static constexpr auto kLinkStatsPeriod = std::chrono::seconds(1);
  ShardedTicks(LockstepNode& node, const Bus& bus, ShardWriter* shard) : node_(node), bus_(bus), shard_(shard) {}
  std::string name() const override { return node_.name(); }
  NodeSchedule schedule() const override { return node_.schedule(); }
  void Tick(SimTime t) override {
    node_.Tick(t);
    if (shard_ == nullptr) return;
    shard_->EndOfTick();
    if (!shard_->wants_link_stats()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_link_stats_) return;
    next_link_stats_ = now + kLinkStatsPeriod;
    shard_->SetLinkStats(ToJson(bus_.Stats()).at("links").dump());
  }

 private:
  LockstepNode& node_;
  const Bus& bus_;
  ShardWriter* shard_;
  std::chrono::steady_clock::time_point next_link_stats_{};
};

// The end of a process life at its scenario kill `stop` (both modes): what it sent is
// acknowledged (bounded), then the process leaves. Returns kKilled.
int StopAtKill(const EmulatorNode& node, Bus& bus, SimTime stop) {
  spdlog::warn("{}: dead from {} (scenario kill)", node.name(), stop.ToString());
  if (!bus.WaitForAcknowledgments(kLifecycleTimeouts.ack_wait)) {
    spdlog::warn("{}: not every sample was acknowledged before the kill", node.name());
  }
  return kKilled;
}

// One process life of the node in lockstep (FaultSchedule::LifeOf): from its first tick (a
// restarted process: its rejoin tick) to its next kill or the run end. At the first tick >= each
// restart time of another node it waits for that node's rejoin announcement and for discovery to
// be whole again, so the new process misses nothing stamped at or after its restart time.
// `exit` is set when RunHosted must return at once: kKilled at a scenario kill, 3 when a rejoin
// failed.
struct LifeResult {
  LockstepRunResult run;
  std::optional<int> exit;
};

LifeResult RunLockstepLife(LockstepNode& ticked, const EmulatorNode& node, Bus& bus, LifecycleMember& member,
                           LockstepGate& gate, const Topology& topo, const ProcessOutage* rejoin, SimTime end) {
  const LifecycleTimeouts& lt = kLifecycleTimeouts;
  const FaultSchedule::Life life = topo.faults.LifeOf(node.id(), rejoin);
  const SimTime stop = std::min(end, life.until);
  LifeResult out;
  LockstepRunResult& result = out.run;
  SimTime at = life.from;
  if (rejoin) {
    // Announce the rejoin until the inputs of the first tick arrive: that proves every peer
    // saw it and went on (the announcement does not rely on durability: peers discovered
    // after a write would miss it).
    const auto give_up = std::chrono::steady_clock::now() + lt.rejoin_wait;
    std::uint64_t seen = bus.signal().count();
    while (gate.Check(life.from)) {
      if (StopRequested()) {  // SIGINT/SIGTERM (e.g. the launcher's end watchdog): stop at once
        result.stopped = true;
        return out;
      }
      member.AnnounceRejoin(*rejoin->restart_at);
      if (std::chrono::steady_clock::now() >= give_up) {
        spdlog::error("{}: no inputs for the rejoin tick {} within {} s", node.name(), life.from.ToString(),
                      lt.rejoin_wait.count() / 1000);
        out.exit = 3;
        return out;
      }
      const auto next = std::chrono::steady_clock::now() + lt.rejoin_announce_interval;
      seen = bus.signal().WaitChange(seen, std::min(give_up, next));
    }
  }
  for (const ProcessOutage* other : life.barriers) {
    const SimTime restart_at = *other->restart_at;
    LockstepRunResult part = RunLockstepOnArrival(ticked, gate, restart_at, at);
    result.ticks += part.ticks;
    result.failure = part.failure;
    result.stopped = part.stopped;
    if (result.failure || result.stopped) break;
    at = restart_at;
    if (!member.WaitForRejoin(other->node_id, restart_at, lt.rejoin_wait)) {
      spdlog::error("{}: '{}' did not rejoin", node.name(), other->node_name);
      out.exit = 3;
      return out;
    }
    // The new process's endpoints must be matched before this node writes past the restart
    // time. Nodes that are dead right now never match, hence the bounded wait.
    const bool others_dead = topo.faults.OthersDeadAt(other->node_id, restart_at);
    if (!bus.WaitForMatched(others_dead ? lt.dead_peer_match_wait : lt.rejoin_match_wait) && !others_dead) {
      spdlog::error("{}: '{}' rejoined but its endpoints were not matched within {} s", node.name(), other->node_name,
                    lt.rejoin_match_wait.count() / 1000);
      out.exit = 3;
      return out;
    }
    spdlog::info("{}: '{}' rejoined (restart at {})", node.name(), other->node_name, restart_at.ToString());
  }
  if (!result.failure && !result.stopped) {
    LockstepRunResult part = RunLockstepOnArrival(ticked, gate, stop, at);
    result.ticks += part.ticks;
    result.failure = part.failure;
    result.stopped = part.stopped;
  }
  if (!result.stopped && !result.failure && stop < end) out.exit = StopAtKill(node, bus, stop);
  return out;
}

// How a process life's ticks ended: `rc` is the exit code so far (0: the run end reached);
// `leave_now`: return `rc` at once, without statistics or DONE (a scenario kill: kKilled; a
// failed rejoin or start: 3).
struct TickOutcome {
  int rc = 0;
  bool leave_now = false;
};

// Discovery and the start handshake: the run end from START (the master sends it), or the
// scenario's for a restarted lockstep process (START is long gone). `leave_now` when the run
// cannot start.
TickOutcome JoinRun(const Scenario& sc, Bus& bus, const EmulatorNode& node, LifecycleMember& member,
                    LifecycleMaster* master, const Topology& topo, const ProcessOutage* rejoin, SimTime& end) {
  const LifecycleTimeouts& lt = kLifecycleTimeouts;
  const std::size_t nodes = topo.node_ids.size();
  const milliseconds discovery_wait = lt.DiscoveryWait(nodes);
  // Peers dead right now never match (and in real time nothing waits for a restarted process,
  // while a peer that died unplanned, not in this scenario's schedule, never matches): wait a
  // bounded time for the rest; in lockstep the rejoin announcement then proves the data path.
  if (rejoin && (topo.faults.OthersDeadAt(node.id(), *rejoin->restart_at) || sc.timing.mode == TimeModeSpec::kRealTime)) {
    if (!bus.WaitForMatched(lt.dead_peer_match_wait)) {
      spdlog::warn("{}: rejoining with the endpoints of dead peers unmatched ({} s)", node.name(),
                   lt.dead_peer_match_wait.count() / 1000);
    }
  } else if (!bus.WaitForMatched(discovery_wait)) {
    if (StopRequested()) return {128 + StopSignal(), true};
    spdlog::error("{}: discovery incomplete after {} s (some peer processes are missing)", node.name(),
                  discovery_wait.count() / 1000);
    return {3, true};
  }
  end = sc.timing.duration;
  if (master != nullptr) {
    if (!master->WaitForReady(topo.node_ids, lt.ReadyWait(nodes))) return {3, true};
    master->Start(end);
  } else if (!rejoin || sc.timing.mode == TimeModeSpec::kRealTime) {
    // A restarted process in real time reads the START it missed (the lifecycle topic is
    // transient-local): the run end, and the wall time of tick 0 that its ticks keep pace with.
    if (!rejoin) member.AnnounceReady();
    const auto run_end = member.WaitForStart(lt.StartWait(nodes));
    if (!run_end) return {3, true};
    end = *run_end;
  }
  if (rejoin) {
    spdlog::info("{}: restarted at {}, rejoins at tick {}", node.name(), rejoin->restart_at->ToString(),
                 rejoin->back_at().ToString());
  }
  spdlog::info("{}: started, run end {}", node.name(), end.ToString());
  return {};
}

// Lockstep: the ticks of this process life (RunLockstepLife), into run_stats.
TickOutcome TickLockstep(const Scenario& sc, LockstepNode& ticked, const EmulatorNode& node, Bus& bus,
                         LifecycleMember& member, const Topology& topo, const ProcessOutage* rejoin, SimTime end,
                         NodeRunStats& run_stats) {
  LockstepGate gate(bus.signal(), milliseconds(static_cast<std::int64_t>(sc.timing.grace_s * 1000)));
  for (const ReaderBase* r : node.gated_inputs()) gate.Watch(*r);
  const auto wall0 = std::chrono::steady_clock::now();
  const LifeResult life = RunLockstepLife(ticked, node, bus, member, gate, topo, rejoin, end);
  if (life.exit) return {*life.exit, true};
  const LockstepRunResult& result = life.run;
  if (result.stopped) {
    run_stats.stopped_by_signal = StopSignal();
    spdlog::warn("{}: stopped by signal {} after {} ticks", node.name(), StopSignal(), result.ticks);
  }
  spdlog::info("{}: {} ticks in {:.3f} s wall, {} blocking waits", node.name(), result.ticks,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(), gate.blocking_waits());
  run_stats.mode = "lockstep";
  run_stats.ticks = result.ticks;
  run_stats.blocking_waits = gate.blocking_waits();
  if (result.stopped) return {128 + StopSignal()};
  if (result.failure) {
    spdlog::error("{}: stopped at a missing input: {}", node.name(), result.failure->ToString());
    return {3};
  }
  return {};
}

// Real time: this process life runs from its first tick (a restarted process: its rejoin tick,
// on the clock of the run's START) to its next scenario kill or the run end, into run_stats.
TickOutcome TickRealTime(const Scenario& sc, LockstepNode& ticked, const EmulatorNode& node, Bus& bus,
                         const LifecycleMember& member, const Topology& topo, const ProcessOutage* rejoin, SimTime end,
                         NodeRunStats& run_stats) {
  const FaultSchedule::Life life = topo.faults.LifeOf(node.id(), rejoin);
  const SimTime stop = std::min(end, life.until);
  auto origin = std::chrono::steady_clock::now();
  if (rejoin) {
    const std::int64_t since_start_ns = WallNowNs() - member.start_wall_ns().value_or(WallNowNs());
    origin -= std::chrono::nanoseconds(since_start_ns);
    const double late_s = 1e-9 * static_cast<double>(since_start_ns) * sc.timing.speed - life.from.seconds();
    if (late_s > 0) {
      spdlog::warn("{}: rejoin tick {} passed {:.3f} s (sim) before this process was ready: its ticks catch up",
                   node.name(), life.from.ToString(), late_s);
    }
  }
  const PeriodicLoop loop({node.schedule().period, sc.timing.speed});
  const PeriodicLoopStats stats = loop.Run(life.from, stop, origin, [&](SimTime t) {
    ticked.Tick(t);
    return !StopRequested();
  });
  if (!StopRequested() && stop < end) return {StopAtKill(node, bus, stop), true};
  spdlog::info("{}: real time: {} ticks, {} overruns, worst start lateness {:.3f} ms", node.name(), stats.ticks,
               stats.overruns, static_cast<double>(stats.max_start_late_ns) * 1e-6);
  run_stats.mode = "realtime";
  run_stats.ticks = stats.ticks;
  run_stats.overruns = stats.overruns;
  run_stats.max_start_late_ns = stats.max_start_late_ns;
  if (StopRequested()) {
    run_stats.stopped_by_signal = StopSignal();
    spdlog::warn("{}: stopped by signal {} after {} ticks", node.name(), StopSignal(), stats.ticks);
    return {128 + StopSignal()};
  }
  return {};
}

void WriteRunStats(const std::string& path, NodeRunStats& run_stats, const Bus& bus, const NodeMainSpec& spec) {
  run_stats.bus = bus.Stats();
  run_stats.kind = spec.executable;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    const auto secs = [](const timeval& tv) { return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec); };
    run_stats.cpu_s = secs(usage.ru_utime) + secs(usage.ru_stime);
    run_stats.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  }
  WriteStatsFile(path, run_stats);
}

// The end of the run: every sample acknowledged (peers may lag behind), DONE to the master, and
// the master's wait for every node alive at the end. Returns `rc`, or the stop signal's code.
int LeaveRun(Bus& bus, const EmulatorNode& node, LifecycleMember& member, LifecycleMaster* master,
             const Topology& topo, int rc) {
  const LifecycleTimeouts& lt = kLifecycleTimeouts;
  if (StopRequested()) {
    // Stopped: nobody waits for this node's last samples or its DONE; leave at once, cleanly
    // (the caller deletes the participant, which removes its shared-memory files).
    return rc != 0 ? rc : 128 + StopSignal();
  }
  const auto ack0 = std::chrono::steady_clock::now();
  // KEEP_ALL writers keep unacknowledged samples only while this participant lives.
  const bool acked = bus.WaitForAcknowledgments(lt.ack_wait);
  spdlog::info("{}: acknowledgments {} after {:.3f} s", node.name(), acked ? "complete" : "incomplete",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - ack0).count());
  if (!acked) {
    spdlog::warn("{}: not every sample was acknowledged within {} s", node.name(), lt.ack_wait.count() / 1000);
  }
  if (StopRequested()) return rc != 0 ? rc : 128 + StopSignal();  // the launcher ended the wait
  member.AnnounceDone(rc == 0 ? "" : "failed");
  // The DONE sample must reach the master before this participant goes away.
  bus.WaitForAcknowledgments(lt.done_ack_wait);
  if (master != nullptr) {
    std::vector<std::uint32_t> alive;  // nodes killed for good never say DONE
    for (auto id : topo.node_ids) {
      if (!topo.faults.KilledForGood(id)) alive.push_back(id);
    }
    master->WaitForDone(alive, lt.done_wait);
  }
  return rc;
}

// One node process over DDS: join the run, tick this process life, write the statistics, leave.
int RunHosted(const Scenario& sc, const NodeMainSpec& spec, Bus& bus, EmulatorNode& node, const std::string& stats_out,
              const Topology& topo, const ProcessOutage* rejoin, ShardWriter* shard) {
  ShardedTicks ticked(node, bus, shard);
  // Rejoin announcements travel member to member: only scenarios with restarts pay for it.
  LifecycleMember member(bus, node.id(), node.name(), topo.faults.has_restarts());
  std::optional<LifecycleMaster> master;
  if (spec.lifecycle_master) master.emplace(bus, node.id());
  LifecycleMaster* const m = master ? &*master : nullptr;

  SimTime end;
  if (const TickOutcome joined = JoinRun(sc, bus, node, member, m, topo, rejoin, end); joined.leave_now) return joined.rc;
  bus.SetRunEnd(end);  // lockstep readers reject samples stamped at or after the end
  NodeRunStats run_stats;
  run_stats.node = node.name();
  run_stats.id = node.id();
  run_stats.discovery_restarts = bus.discovery_restarts();
  const TickOutcome ticks = sc.timing.mode == TimeModeSpec::kLockstep
                                ? TickLockstep(sc, ticked, node, bus, member, topo, rejoin, end, run_stats)
                                : TickRealTime(sc, ticked, node, bus, member, topo, rejoin, end, run_stats);
  if (ticks.leave_now) return ticks.rc;
  node.Finish();
  if (!stats_out.empty()) WriteRunStats(stats_out, run_stats, bus, spec);
  return LeaveRun(bus, node, member, m, topo, ticks.rc);
}

}  // namespace

// Long by nature (about 120 lines): the node's command line, one statement per option, then the
// set-up in the order a node process needs it (scheduling class before any thread starts, stop
// signals, logging, scenario, bus, record shard, node, rejoin), then RunHosted.
int RunNodeMain(int argc, char** argv, const NodeMainSpec& spec) {
  CLI::App app{spec.description, spec.executable};
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::optional<int> domain;
  std::string partition;
  std::string log_level = "info";
  std::string stats_out;
  app.add_option("--scenario", scenario_path, "scenario YAML file (launch/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, kOverrideHelp);
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: env HPP_DOMAIN_ID, else 0)");
  app.add_option("--partition", partition, "DDS partition isolating this run from others on the domain");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  std::string left_marker;
  app.add_option("--left-marker", left_marker, "scenario kill: file written once this node has left DDS (set by hpp_launch)");
  std::optional<double> rejoin_at_s;
  std::uint64_t first_seq = 0;
  int participant_id = -1;
  app.add_option("--participant-id", participant_id, "RTPS participant id (restarted process; set by hpp_launch)")
      ->check(CLI::Range(0, 119));
  app.add_option("--rejoin-at", rejoin_at_s, "restarted process: the scenario restart time [s] (set by hpp_launch)");
  app.add_option("--first-seq", first_seq, "restarted process: first sequence number of its writers (set by hpp_launch)");
  std::string record_shard, progress_file, link_stats_file;
  app.add_option("--record-shard", record_shard, "write every sample this node sends to this record shard file "
                                                 "(merged into the run record by hpp_launch; host/record_shard.h)");
  app.add_option("--progress-file", progress_file, "with --record-shard: keep the highest stamp sent in this file "
                                                   "(the launcher's progress bar)");
  app.add_option("--link-stats", link_stats_file, "with --record-shard: keep the latency statistics of this node's "
                                                  "inputs per link class in this JSON file, renewed about every "
                                                  "wall second (the live view's latency panel)");
  app.add_option("--stats-out", stats_out, "write the run statistics (ticks, overruns, bus counters, latencies) "
                                          "as JSON to this file at the end");
  std::string keystore, identity;
  app.add_option("--secure", keystore, "DDS Security: keystore made by hpp_security init (dds/security_files.h)");
  std::string transport;
  app.add_option("--transport", transport, "DDS transports: shm, udp or both (default: the QoS profile's, both)")
      ->check(CLI::IsMember({"shm", "udp", "both"}));
  app.add_option("--identity", identity, "with --secure: this node's identity in the keystore (its node name)");
  int rt_priority = 0;
  CLI::Option* rt_option = app.add_option("--rt-priority", rt_priority, "run this process SCHED_FIFO at this priority (1..98; 0: the default "
                                               "scheduler); set before any thread starts, so DDS threads inherit it")
      ->check(CLI::Range(0, kMaxRtPriority));
  bool sched_batch = false;
  app.add_flag("--sched-batch", sched_batch, "run this process SCHED_BATCH: its wake-ups do not preempt the running "
                                             "task (hpp_launch sets it in lockstep; host/rt_priority.h)")
      ->excludes(rt_option);
  if (spec.add_options) spec.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (rt_priority > 0) {
    if (const std::string err = SetRealTimePriority(rt_priority); !err.empty()) {
      std::fprintf(stderr, "%s: --rt-priority %d: %s\n", spec.executable.c_str(), rt_priority, err.c_str());
      return 2;
    }
  }
  if (sched_batch) {
    if (const std::string err = SetBatchScheduling(); !err.empty()) {
      std::fprintf(stderr, "%s: --sched-batch: %s\n", spec.executable.c_str(), err.c_str());
      return 2;
    }
  }
  // SIGTERM (the launcher's stop, or the launcher's death via PR_SET_PDEATHSIG), SIGINT and
  // SIGHUP end the run at the next tick with the shard flushed and the statistics written.
  InstallStopSignalHandlers();
  // Logs go to files (hpp_launch redirects): line buffering keeps them live for `tail -f` and
  // complete when a node is killed.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [" + spec.executable + "] [%l] %v");
  if (rt_priority > 0) spdlog::info("scheduling: SCHED_FIFO priority {}", rt_priority);
  if (sched_batch) spdlog::info("scheduling: SCHED_BATCH");

  std::optional<Scenario> sc;
  std::unique_ptr<ShardWriter> shard;  // outlives the bus and the node's writers
  std::unique_ptr<DdsBus> bus;
  std::unique_ptr<EmulatorNode> node;
  std::optional<Topology> topology;
  const ProcessOutage* rejoin = nullptr;
  try {
    sc.emplace(LoadScenario(scenario_path, overrides));
    const OperatingPoint start = InitialOperatingPoint(*sc);
    DdsBusOptions opts;
    opts.domain_id = ResolveDomainId(domain);
    // The node's name where the launcher gave it (secured runs): what a peer's log names.
    opts.participant_name = identity.empty() ? spec.executable : spec.executable + " " + identity;
    if (!partition.empty()) opts.partitions.push_back(partition);
    opts.participant_id = participant_id;
    if (keystore.empty() != identity.empty()) throw std::invalid_argument("--secure and --identity go together");
    if (!keystore.empty()) opts.security = KeystoreIdentity(keystore, identity);
    if (!transport.empty()) opts.transport = ParseDdsTransport(transport);
    bus = std::make_unique<DdsBus>(MakeBusConfig(*sc), opts);
    if (!record_shard.empty()) {
      shard = std::make_unique<ShardWriter>(record_shard, progress_file, link_stats_file);
      bus->SetRecordSink(shard.get());
    }
    if (rejoin_at_s) {
      bus->IgnoreInputsBefore(SimTime::FromSeconds(*rejoin_at_s));
      bus->SetFirstSeq(first_seq);
    }
    node = spec.make_node(*sc, start, *bus);
    topology.emplace(*sc);
    if (rejoin_at_s) {
      rejoin = topology->faults.RestartAt(node->id(), SimTime::FromSeconds(*rejoin_at_s));
      if (rejoin == nullptr) {
        throw ConfigError("--rejoin-at " + std::to_string(*rejoin_at_s) + ": the scenario has no restart of '" +
                          node->name() + "' at that time");
      }
      node->PrepareRejoin(rejoin->back_at());
    }
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", spec.executable.c_str(), e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", spec.executable.c_str(), e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s: %s\n", spec.executable.c_str(), e.what());
    return 3;
  }
  int rc = RunHosted(*sc, spec, *bus, *node, stats_out, *topology, rejoin, shard.get());
  if (StopRequested() && rc != kKilled) rc = 128 + StopSignal();
  const std::string name = node->name();
  node.reset();  // endpoints before the bus
  if (shard) shard->Flush();
  if (rc == kKilled) {
    bus.reset();
    return PlayDead(name, left_marker);
  }
  return rc;
}

}  // namespace hpp
