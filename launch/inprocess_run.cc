#include "launch/inprocess_run.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "asset_node/asset_node.h"
#include "bus/in_process_bus.h"
#include "bus/lockstep_gate.h"
#include "bus/stop_signal.h"
#include "grid_node/grid_node.h"
#include "hppc_node/hppc_node.h"
#include "host/topology.h"
#include "launch/node_stats.h"
#include "launch/run_summary.h"
#include "plant_node/plant_node.h"

namespace hpp {
namespace {

// Hands every sample to the recorder and to a second sink (the live view).
class TeeSink final : public RecordSink {
 public:
  TeeSink(RecordSink& a, RecordSink& b) : a_(a), b_(b) {}
  void Record(std::type_index type, const void* sample, std::int64_t wall_ns) override {
    a_.Record(type, sample, wall_ns);
    b_.Record(type, sample, wall_ns);
  }

 private:
  RecordSink& a_;
  RecordSink& b_;
};

}  // namespace

InProcessRunResult RunInProcess(const Scenario& sc, const std::string& out_dir,
                                const std::function<void(double)>& progress, RecordSink* tap) {
  const OperatingPoint start = InitialOperatingPoint(sc);
  const Topology topo(sc);
  InProcessBus bus(MakeBusConfig(sc));
  bus.SetRunEnd(sc.timing.duration);  // samples stamped at or after the end are rejected
  Recorder recorder(sc, bus);
  std::optional<TeeSink> tee;
  if (tap != nullptr) bus.SetRecordSink(&tee.emplace(recorder, *tap));  // before the nodes make their writers

  std::vector<std::unique_ptr<EmulatorNode>> nodes;
  const auto make = [&](std::uint32_t id) -> std::unique_ptr<EmulatorNode> {
    if (id == kGridNodeId) return std::make_unique<GridNode>(MakeGridNodeParams(sc, start), bus);
    if (id == kHppcNodeId) return std::make_unique<HppcNode>(MakeHppcNodeParams(sc, start), bus);
    if (id >= 1 && id <= kPlantCount) {
      return std::make_unique<PlantNode>(MakePlantNodeParams(sc, start, static_cast<PlantId>(id - 1)), bus);
    }
    return std::make_unique<AssetNode>(MakeAssetNodeParams(sc, start, id), bus);
  };
  nodes.push_back(make(kGridNodeId));
  nodes.push_back(make(kHppcNodeId));
  for (PlantId p : topo.plants) nodes.push_back(make(PlantEntityId(p)));
  for (const auto& a : sc.Assets()) nodes.push_back(make(a.id));

  // Gates check (without waiting: everything is delivered synchronously) that every node's
  // inputs follow the declared schedules; a violation is a logic error, not a silent default.
  std::vector<std::unique_ptr<LockstepGate>> gates;
  InProcessScheduler scheduler(sc.timing.base_step);
  const auto add = [&](EmulatorNode& n, SimTime from) {
    gates.push_back(std::make_unique<LockstepGate>(bus.signal(), std::chrono::milliseconds(0)));
    for (const ReaderBase* r : n.gated_inputs()) gates.back()->Watch(*r);
    scheduler.Add(n, gates.back().get(), from);
  };
  for (auto& n : nodes) add(*n, kZeroTime);

  // Process faults as the multi-process run has them (core/scenario/fault_schedule.h): a killed
  // node ticks no more from its kill time; at its restart time a new node object (fresh state,
  // fresh readers: it only ever sees samples written from then on) is built and ticks from its
  // rejoin tick.
  std::map<std::uint32_t, EmulatorNode*> live;
  for (auto& n : nodes) live[n->id()] = n.get();
  std::vector<std::unique_ptr<EmulatorNode>> reborn_nodes;  // killed objects stay too (their readers)
  const std::vector<ProcessAction>& actions = topo.faults.actions();
  std::size_t next_action = 0;

  InProcessRunResult result;
  const SimTime chunk = SimTime::FromWholeSeconds(10);
  for (SimTime t = kZeroTime; t < sc.timing.duration;) {
    SimTime next = std::min(t + chunk, sc.timing.duration);
    if (next_action < actions.size()) next = std::min(next, actions[next_action].at);
    result.node_ticks += scheduler.Run(next);
    if (StopRequested()) {  // Ctrl-C or SIGTERM: keep the record up to here
      result.stopped_by_signal = StopSignal();
      break;
    }
    while (next_action < actions.size() && actions[next_action].at <= next) {
      const ProcessAction& a = actions[next_action++];
      if (a.kind == ProcessAction::Kind::kKill) {
        scheduler.Remove(*live.at(a.node_id));
        live.erase(a.node_id);
        continue;
      }
      const ProcessOutage& o = topo.faults.outage_of(a);
      bus.SetFirstSeq(static_cast<std::uint64_t>(o.first_seq));
      auto reborn = make(a.node_id);
      bus.SetFirstSeq(0);
      reborn->PrepareRejoin(o.back_at());
      add(*reborn, o.back_at());
      live[a.node_id] = reborn.get();
      reborn_nodes.push_back(std::move(reborn));
    }
    t = next;
    if (progress) progress(t.seconds());
  }
  for (auto& [id, n] : live) n->Finish();
  result.manifest = recorder.Write(out_dir);
  result.summary = SummarizeRecord(sc, recorder, result.manifest);
  // One process, one bus: its statistics stand for every node (no real-time loop, no waits).
  NodeRunStats stats;
  stats.node = "inprocess";
  stats.mode = "inprocess";
  stats.ticks = result.node_ticks;
  stats.bus = bus.Stats();
  stats.stopped_by_signal = result.stopped_by_signal;
  const std::int64_t reached_ns = SimTime::FromSeconds(result.summary["sim_time_reached_s"].get<double>()).ns();
  const std::int64_t grid_ticks = (reached_ns + topo.grid_schedule.period.ns() - 1) / topo.grid_schedule.period.ns();
  AddToSummary(result.summary, SummarizeNodeStats({stats}, {}, grid_ticks));
  return result;
}

}  // namespace hpp
