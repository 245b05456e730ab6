#include "host/node_host.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>

#include "bus/bus_stats.h"
#include "bus/lifecycle.h"
#include "bus/lockstep_gate.h"
#include "bus/periodic_loop.h"
#include "dds/dds_bus.h"
#include "dds/domain_id.h"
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

int RunHosted(const Scenario& sc, const NodeMainSpec& spec, Bus& bus, EmulatorNode& node,
              const std::string& stats_out) {
  const Topology topo(sc);
  LifecycleMember member(bus, node.id(), node.name());
  std::optional<LifecycleMaster> master;
  if (spec.lifecycle_master) master.emplace(bus, node.id());

  if (!bus.WaitForMatched(milliseconds(60'000))) {
    spdlog::error("{}: discovery incomplete after 60 s (some peer processes are missing)", node.name());
    return 3;
  }
  SimTime end = sc.timing.duration;
  if (master) {
    if (!master->WaitForReady(topo.node_ids, milliseconds(120'000))) return 3;
    master->Start(end);
  } else {
    member.AnnounceReady();
    const auto run_end = member.WaitForStart(milliseconds(180'000));
    if (!run_end) return 3;
    end = *run_end;
  }
  spdlog::info("{}: started, run end {}", node.name(), end.ToString());
  bus.SetRunEnd(end);  // lockstep readers reject samples stamped at or after the end
  NodeRunStats run_stats;
  run_stats.node = node.name();
  run_stats.id = node.id();

  int rc = 0;
  if (sc.timing.mode == TimeModeSpec::kLockstep) {
    LockstepGate gate(bus.signal(), milliseconds(static_cast<std::int64_t>(sc.timing.grace_s * 1000)));
    for (const ReaderBase* r : node.gated_inputs()) gate.Watch(*r);
    const auto wall0 = std::chrono::steady_clock::now();
    const LockstepRunResult result = RunLockstep(node, gate, end);
    spdlog::info("{}: {} ticks in {:.3f} s wall, {} blocking waits", node.name(), result.ticks,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(),
                 gate.blocking_waits());
    run_stats.mode = "lockstep";
    run_stats.ticks = result.ticks;
    run_stats.blocking_waits = gate.blocking_waits();
    if (result.failure) {
      spdlog::error("{}: stopped at a missing input: {}", node.name(), result.failure->ToString());
      rc = 3;
    }
  } else {
    const PeriodicLoop loop({node.schedule().period, sc.timing.speed});
    const PeriodicLoopStats stats = loop.Run(end, [&](SimTime t) {
      node.Tick(t);
      return true;
    });
    spdlog::info("{}: real time: {} ticks, {} overruns, worst start lateness {:.3f} ms", node.name(),
                 stats.ticks, stats.overruns, static_cast<double>(stats.max_start_late_ns) * 1e-6);
    run_stats.mode = "realtime";
    run_stats.ticks = stats.ticks;
    run_stats.overruns = stats.overruns;
    run_stats.max_start_late_ns = stats.max_start_late_ns;
  }
  node.Finish();
  if (!stats_out.empty()) {
    run_stats.bus = bus.Stats();
    WriteStatsFile(stats_out, run_stats);
  }
  const auto ack0 = std::chrono::steady_clock::now();
  // The recorder may lag behind the nodes: give it time to acknowledge everything (KEEP_ALL
  // writers keep unacknowledged samples only while this participant lives).
  const bool acked = bus.WaitForAcknowledgments(milliseconds(120'000));
  spdlog::info("{}: acknowledgments {} after {:.3f} s", node.name(), acked ? "complete" : "incomplete",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - ack0).count());
  if (!acked) {
    spdlog::warn("{}: not every sample was acknowledged within 120 s", node.name());
  }
  member.AnnounceDone(rc == 0 ? "" : "failed");
  // The DONE sample must reach the master before this participant goes away.
  bus.WaitForAcknowledgments(milliseconds(5'000));
  if (master) master->WaitForDone(topo.node_ids, milliseconds(180'000));
  return rc;
}

}  // namespace

int RunNodeMain(int argc, char** argv, const NodeMainSpec& spec) {
  CLI::App app{spec.description, spec.executable};
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::optional<int> domain;
  std::string partition;
  std::string log_level = "info";
  std::string stats_out;
  app.add_option("--scenario", scenario_path, "scenario YAML file (launch/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override a scenario value, key.path=value (repeatable)");
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: env HPP_DOMAIN_ID, else 0)");
  app.add_option("--partition", partition, "DDS partition isolating this run from others on the domain");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--stats-out", stats_out, "write the run statistics (ticks, overruns, bus counters, latencies) "
                                          "as JSON to this file at the end");
  if (spec.add_options) spec.add_options(app);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [" + spec.executable + "] [%l] %v");

  std::optional<Scenario> sc;
  std::unique_ptr<DdsBus> bus;
  std::unique_ptr<EmulatorNode> node;
  try {
    sc.emplace(LoadScenario(scenario_path, overrides));
    const OperatingPoint start = InitialOperatingPoint(*sc);
    DdsBusOptions opts;
    opts.domain_id = ResolveDomainId(domain);
    opts.participant_name = spec.executable;
    if (!partition.empty()) opts.partitions.push_back(partition);
    bus = std::make_unique<DdsBus>(MakeBusConfig(*sc), opts);
    node = spec.make_node(*sc, start, *bus);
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
  const int rc = RunHosted(*sc, spec, *bus, *node, stats_out);
  node.reset();  // endpoints before the bus
  return rc;
}

}  // namespace hpp
