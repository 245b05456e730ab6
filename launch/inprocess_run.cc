#include "launch/inprocess_run.h"

#include <chrono>
#include <memory>
#include <vector>

#include "asset_node/asset_node.h"
#include "bus/in_process_bus.h"
#include "bus/lockstep_gate.h"
#include "grid_node/grid_node.h"
#include "hppc_node/hppc_node.h"
#include "host/topology.h"
#include "launch/node_stats.h"
#include "launch/run_summary.h"
#include "plant_node/plant_node.h"

namespace hpp {

InProcessRunResult RunInProcess(const Scenario& sc, const std::string& out_dir,
                                const std::function<void(double)>& progress) {
  const OperatingPoint start = InitialOperatingPoint(sc);
  const Topology topo(sc);
  InProcessBus bus(MakeBusConfig(sc));
  bus.SetRunEnd(sc.timing.duration);  // samples stamped at or after the end are rejected
  Recorder recorder(sc, bus);

  std::vector<std::unique_ptr<EmulatorNode>> nodes;
  nodes.push_back(std::make_unique<GridNode>(sc, start, bus));
  nodes.push_back(std::make_unique<HppcNode>(sc, start, bus));
  for (PlantId p : topo.plants) nodes.push_back(std::make_unique<PlantNode>(sc, start, p, bus));
  for (const auto& a : sc.Assets()) nodes.push_back(std::make_unique<AssetNode>(sc, start, a.id, bus));

  // Gates check (without waiting: everything is delivered synchronously) that every node's
  // inputs follow the declared schedules; a violation is a logic error, not a silent default.
  std::vector<std::unique_ptr<LockstepGate>> gates;
  InProcessScheduler scheduler(sc.timing.base_step);
  for (auto& n : nodes) {
    gates.push_back(std::make_unique<LockstepGate>(bus.signal(), std::chrono::milliseconds(0)));
    for (const ReaderBase* r : n->gated_inputs()) gates.back()->Watch(*r);
    scheduler.Add(*n, gates.back().get());
  }

  InProcessRunResult result;
  const SimTime chunk = SimTime::FromWholeSeconds(10);
  for (SimTime t = kZeroTime; t < sc.timing.duration;) {
    const SimTime next = std::min(t + chunk, sc.timing.duration);
    result.node_ticks += scheduler.Run(next);
    recorder.Drain();
    t = next;
    if (progress) progress(t.seconds());
  }
  for (auto& n : nodes) n->Finish();
  recorder.Drain();
  result.manifest = recorder.Write(out_dir);
  result.summary = ComputeSummary(sc, recorder, result.manifest);
  // One process, one bus: its statistics stand for every node (no real-time loop, no waits).
  NodeRunStats stats;
  stats.node = "inprocess";
  stats.mode = "inprocess";
  stats.ticks = result.node_ticks;
  stats.bus = bus.Stats();
  AddToSummary(result.summary, SummarizeNodeStats({stats}, {}));
  return result;
}

}  // namespace hpp
